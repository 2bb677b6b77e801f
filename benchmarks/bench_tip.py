"""The tip law of Fig. 8 as R → 0: ε/ε_asym at Φ = −2 against R, three tip resolutions.

Run: `.venv/bin/python benchmarks/bench_tip.py [--quick]` (part of `make bench`).

Scene of Fig. 8 (fig:asymptotics): Neo-Hookean, θ_S = 120°, s = γ_s/(GH) = 1 (so R in
units of H is R in units of γ_s/G), n ∈ {0.25, 0.5, 0.75}. Φ is the reference polar
angle about the tip, material at −π ≤ Φ ≤ 0, X = R cos Φ: Φ = −2 lies at X < 0, the side
the contact line has passed (the memory integral of eq. (28) runs over X̃ > X: the wave
travels towards +X), where eq. (34) puts the maximum.

* Tip resolutions: the library's grading with 2 refinements ("default") and the final
  tip element at 1e-4, 1e-5, 1e-6, 1e-7 γ_s/G (`Resolution.tip_fraction`), a decade apart;
  and, at a 1e-5 tip, the ring resolution ladder of 1, 2, 3 refinements (elements per
  ring ×2 per level) — on a self-similar graded mesh the discrete ratio at R → 0 tends
  to a mesh-dependent constant A_h, set by the elements per ring, not by the tip size;
  and a 1e-7 tip at 3 and at 4 refinements. The angular profile at the smallest R carries two
  errors: the next term of the tip expansion, which decays like R^κ (at a 1e-5 tip, 3 and
  4 refinements gave the same 6.3 %), and the discretisation, set by the elements per
  ring: it needs the small tip and the fine rings together. At 4 refinements the angular
  cells take four times the default points per line (`angular_sampling`): the quadrature
  floor falls, and the cells' means (below) resolve the element-edge spikes as finely.
* Estimator: `softridge.tip.epsilon_polar` with a window of one ring ratio (2) in R:
  the point values oscillate log-periodically with the rings (kinks of the recovered
  metric at element edges; ±20 % at 1 refinement); the window mean is smooth. The point
  values are kept too (figure, JSON).
* Fit: ratio(R) = A (1 + c (R G/γ_s)^κ) by scipy.optimize.curve_fit on the window means
  from the smallest resolved R (window ≥ 4 tip elements) to 1e-2 γ_s/G. Uncertainty of A:
  the larger of the covariance σ (residual-scaled) and the spread of A over sub-windows
  (dropping up to 2 points at either end, or stopping at 3e-3 γ_s/G).
* Exponent: least-squares slope of ln ε (window means) over the innermost resolved decade.
* Angular profile: at the smallest R, 23 angles in (−π, 0) a cell π/24 apart, against
  sin Φ sin(nΦ): max over Φ of |ε/ε_asym − 1| (shape and amplitude) and of
  |ratio/mean ratio − 1| (the shape alone). Cell means (the R window and ANGLE_CELL in
  Φ): a ray crosses element edges, where the recovered metric has kinks and the discrete
  ε spikes like |X − X_edge|^{−n} (integrable; worst on the symmetry line Φ = −π/2, an
  edge on every line). A spike is as narrow as a line's samples, so a cell's midpoint
  rule takes CELL_POINTS (ln R, Φ) on lines it shares (`epsilon_polar`): with 8 × 8 points
  the cell means did not converge in the points per line, and with fewer points in ln R
  than four per shared depth line the midpoint rule aliases with the lines (the cell next
  to the surface moved by 2 % with their placement). The point values in Φ are kept too.
* Quadrature floor: `softridge.tip.fold_map_line_ratio`, the same line quadrature on the
  exact fold map.

Writes benchmarks/results/tip.json and benchmarks/results/tip_convergence.png.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
S, THETA, PHI = 1.0, 120.0, -2.0
NS = (0.25, 0.5, 0.75)
RING = 2.0  # the presets' ring ratio: the period of the discrete tip field in R
R_MAX = 1e-2  # γ_s/G
TARGETS = {"A": 0.02, "exponent": 0.03, "angular": 0.03}
ANGLE_CELL = math.pi / 24  # the angular profile's Φ spacing: cells that tile (−π, 0) but their ends
CELL_POINTS = (128, 256)  # a cell's points in ln R and in Φ: as dense as the element-edge spikes of ε


def resolutions(quick: bool):
    """[(label, Resolution, group)]: the tip sizes a decade apart, and the ring ladder."""
    from softridge.resolution import Resolution

    ref = 1 if quick else 2
    rows = [(f"tip {t:g}, {ref} ref.", Resolution(f"tip{t:g}r{ref}", 2, RING, 1.5, 16.0, ref, tip_fraction=t), "tip")
            for t in (1e-4, 1e-5, 1e-6, 1e-7)]
    if not quick:
        rows += [(f"tip 1e-05, {r} ref.", Resolution(f"tip1e-05r{r}", 2, RING, 1.5, 16.0, r, tip_fraction=1e-5),
                  "ladder") for r in (1, 3)]
        # the smallest R and the finer rings together: the angular profile's two errors
        rows.append(("tip 1e-07, 3 ref.", Resolution("tip1e-07r3", 2, RING, 1.5, 16.0, 3, tip_fraction=1e-7), "tip"))
        # and once more: the element-edge spikes shrink with the rings, so the angular cells
        # can take the lines' points twice as dense (a lower quadrature floor) without
        # resolving the spikes instead of averaging them
        rows.append(("tip 1e-07, 4 ref.", Resolution("tip1e-07r4", 2, RING, 1.5, 16.0, 4, tip_fraction=1e-7), "tip"))
    return rows


def angular_sampling(res):
    """The line sampling of the angular profile: the default one, four times its points at 4 refinements."""
    from softridge.dissipation import Sampling, get_sampling

    default = get_sampling("default")
    return Sampling(default.lines_per_octave, 4 * default.points) if res.refinements >= 4 else default


def fit_two_term(R, ratio):
    """A, c, κ of ratio = A (1 + c R^κ), with the covariance σ of A and its sub-window spread."""
    from scipy.optimize import curve_fit

    law = lambda r, A, c, k: A * (1.0 + c * r**k)  # noqa: E731

    def one(Rw, yw):
        p, cov = curve_fit(law, Rw, yw, p0=(1.0, -1.0, 0.5), bounds=([0.0, -np.inf, 0.02], [np.inf, np.inf, 3.0]),
                           maxfev=20000)
        return p, cov

    p, cov = one(R, ratio)
    sigma = float(np.sqrt(cov[0, 0])) if np.all(np.isfinite(cov)) else float("inf")
    subs = []
    for lo in range(3):
        for hi in range(3):
            if (lo, hi) == (0, 0) or R.size - lo - hi < 6:
                continue
            subs.append(one(R[lo:R.size - hi], ratio[lo:R.size - hi])[0][0])
    short = R <= 3e-3 * S
    if short.sum() >= 6:
        subs.append(one(R[short], ratio[short])[0][0])
    spread = float(np.max(np.abs(np.array(subs) - p[0]))) if subs else float("nan")
    return {"A": float(p[0]), "c": float(p[1]), "kappa": float(p[2]), "A_sigma_covariance": sigma,
            "A_spread_windows": spread, "A_uncertainty": max(sigma, spread), "window_A": [float(a) for a in subs],
            "rms_residual": float(np.sqrt(np.mean((law(R, *p) - ratio) ** 2)))}


def slope(R, eps):
    return float(np.polyfit(np.log(R), np.log(eps), 1)[0])


def run_one(label, res, ns, quick) -> dict:
    import softridge
    from softridge import asymptotics, tip

    t0 = time.perf_counter()
    try:
        sol = softridge.solve_ridge(S, THETA, resolution=res)
    except softridge.SolverError as err:
        d = err.diagnostics
        print(f"{label}: refused after {time.perf_counter() - t0:.0f} s: {str(err).splitlines()[0][:160]}", flush=True)
        return {"label": label, "refinements": res.refinements, "tip_fraction": res.tip_fraction, "failed": str(err),
                "load_reached": d.get("load_reached"), "level": d.get("level"),
                "residual_history": list(d.get("residual_history", ())), "solve_s": time.perf_counter() - t0,
                "n": {}}
    solve_s = time.perf_counter() - t0
    h = sol.mesh.min_tip_element_size()
    per_octave = 2 if quick else 3
    r_lo = 4.0 * h * math.sqrt(RING) * 1.0001  # the window's lower end at 4 tip elements
    R = np.geomspace(r_lo, R_MAX * S, max(6, round(per_octave * math.log2(R_MAX * S / r_lo)) + 1))
    per_window = 8
    row = {"label": label, "refinements": res.refinements, "tip_fraction": res.tip_fraction, "tip_element": h,
           "dofs": sol.dofs, "newton_iterations": sol.newton_iterations, "solve_s": solve_s,
           "ridge_height": sol.ridge_height, "tip_angle": sol.tip_angle, "R_over_ec": list(R / S), "n": {}}
    phis = np.linspace(-math.pi, 0.0, 25)[1:-1]
    for n in ns:
        t1 = time.perf_counter()
        avg = tip.epsilon_polar(sol, n, R, [PHI], window=RING, per_window=per_window)
        pts = tip.epsilon_polar(sol, n, R, [PHI])
        ratio, eps = avg.ratio[:, 0], avg.epsilon[:, 0]
        fit = fit_two_term(R / S, ratio)
        decade = R <= 10.0 * R[0] * 1.0001
        smp = angular_sampling(res)
        ang = tip.epsilon_polar(sol, n, R[:1], phis, smp, window=RING, per_window=CELL_POINTS[0],
                                angle_window=ANGLE_CELL, angle_points=CELL_POINTS[1])
        ang_points = tip.epsilon_polar(sol, n, R[:1], phis, smp, window=RING, per_window=per_window)
        shape = np.asarray(asymptotics.epsilon_angular(phis, n))
        k = int(np.argmax(shape))
        num = ang.epsilon[0] / ang.epsilon[0, k]
        exact = shape / shape[k]
        ar = ang.ratio[0]
        floor = np.array([tip.fold_map_line_ratio(R[:1], p, THETA, n, sol.mesh.width, smp)[0] for p in phis])
        quad = tip.fold_map_line_ratio(R[[0, -1]], PHI, THETA, n, sol.mesh.width)
        entry = {
            "ratio_window_mean": list(ratio), "ratio_pointwise": list(pts.ratio[:, 0]),
            "fit": fit,
            "exponent_inner_decade": slope(R[decade], eps[decade]),
            "exponent_inner_decade_pointwise": slope(R[decade], pts.epsilon[decade, 0]),
            "expected_exponent": -(1.0 + n),
            "angular": {"R_over_ec": float(R[0] / S), "Phi": list(phis), "profile": list(num), "exact": list(exact),
                        "ratio": list(ang.ratio[0]), "angle_cell": ANGLE_CELL, "cell_points": list(CELL_POINTS),
                        "points_per_line": smp.points,
                        "ratio_points_in_phi": list(ang_points.ratio[0]),
                        "ratio_deviation_max_points_in_phi": float(np.max(np.abs(ang_points.ratio[0] - 1.0))),
                        "fold_map_quadrature_ratio": list(floor),
                        "shape_deviation_max": float(np.max(np.abs(num - exact))),
                        "ratio_deviation_max": float(np.max(np.abs(ar - 1.0))),
                        "shape_ratio_deviation_max": float(np.max(np.abs(ar / np.mean(ar) - 1.0))),
                        "quadrature_floor_max": float(np.max(np.abs(floor - 1.0)))},
            "fold_map_quadrature_ratio": list(quad),
            "time_s": time.perf_counter() - t1,
        }
        row["n"][f"{n:g}"] = entry
        print(f"{label}: n = {n:g}  A = {fit['A']:.4f} ± {fit['A_uncertainty']:.4f} (κ = {fit['kappa']:.2f})  "
              f"inner-decade exponent {entry['exponent_inner_decade']:.4f} ({-(1 + n):g})  "
              f"angular |ratio-1| {entry['angular']['ratio_deviation_max']:.3f} "
              f"shape {entry['angular']['shape_ratio_deviation_max']:.3f}  "
              f"ratio at R_min {ratio[0]:.4f}  [{entry['time_s']:.0f} s]", flush=True)
    return row


def ladder_extrapolation(rows, n):
    """A_h at 1, 2, 3 refinements (tip 1e-5) → h → 0 by Richardson with the observed order."""
    by = {r["refinements"]: r["n"][f"{n:g}"]["fit"]["A"] for r in rows
          if r["tip_fraction"] == 1e-5 and f"{n:g}" in r["n"]}
    if not all(k in by for k in (1, 2, 3)):
        return None
    a1, a2, a3 = by[1], by[2], by[3]
    d1, d2 = a2 - a1, a3 - a2
    if d1 == 0 or d2 / d1 <= 0 or d2 / d1 >= 1:
        return {"A_h": [a1, a2, a3], "order": None, "A_0": a3, "uncertainty": abs(d2)}
    q = d2 / d1
    a0 = a3 + d2 * q / (1.0 - q)
    return {"A_h": [a1, a2, a3], "order": -math.log2(q), "A_0": a0, "uncertainty": abs(a0 - a3)}


def draw(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(NS) + 1, figsize=(4.0 * (len(NS) + 1), 3.6))
    law = lambda r, A, c, k: A * (1.0 + c * r**k)  # noqa: E731
    for j, n in enumerate(NS):
        ax = axes[j]
        for i, row in enumerate(rows):
            e = row["n"].get(f"{n:g}")
            if e is None:
                continue
            R = np.array(row["R_over_ec"])
            col = f"C{i}"
            ax.semilogx(R, e["ratio_pointwise"], ".", color=col, alpha=0.3, ms=3)
            f = e["fit"]
            ax.semilogx(R, e["ratio_window_mean"], "o", mfc="none", color=col,
                        label=f"{row['label']}: A = {f['A']:.3f} ± {f['A_uncertainty']:.3f}")
            rr = np.geomspace(R[0] / 10, R[-1], 100)
            ax.semilogx(rr, law(rr, f["A"], f["c"], f["kappa"]), "-", color=col, lw=0.8)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.axhspan(0.98, 1.02, color="0.9", zorder=0)
        ax.set_xlabel(r"$R\,G/\gamma_s$")
        ax.set_ylabel(r"$\epsilon/\epsilon_{\rm asym}$ at $\Phi=-2$")
        ax.set_title(f"n = {n:g}")
        ax.legend(fontsize=6)
    ax = axes[-1]
    for i, row in enumerate(rows):
        e = row["n"].get("0.5")
        if e is None:
            continue
        a = e["angular"]
        ax.plot(a["Phi"], a["profile"], "o--", ms=3, lw=0.6, color=f"C{i}",
                label=f"{row['label']}, R = {a['R_over_ec']:.1e}")
    ax.plot(a["Phi"], a["exact"], "k-", label="eq. (34)")
    ax.set_xlabel(r"$\Phi$")
    ax.set_ylabel(r"$\epsilon/\epsilon(\Phi_{\max})$, n = 0.5")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="1 refinement, 2 R per octave, no ring ladder")
    parser.add_argument("--out", default=str(HERE / "results"), help="where tip.json and the figure go")
    args = parser.parse_args(argv)
    import softridge

    softridge.enable_x64()
    t0 = time.perf_counter()
    # the ring ladder (1 and 3 refinements) for n = 0.5 only: it isolates A_h's mesh dependence
    rows = [run_one(label, res, NS if group == "tip" else (0.5,), args.quick)
            for label, res, group in resolutions(args.quick)]
    ladder = {f"{n:g}": ladder_extrapolation(rows, n) for n in NS}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = {"scene": {"s": S, "theta_s": THETA, "Phi": PHI, "model": "neo-hookean"}, "quick": args.quick,
              "targets": TARGETS, "estimator": "epsilon_polar, window = ring ratio 2 in R",
              "uncertainty": "max(curve_fit covariance sigma (residual-scaled), spread over sub-windows)",
              "rows": rows, "ring_ladder": ladder, "total_s": time.perf_counter() - t0, "machine": machine()}
    (out / "tip.json").write_text(json.dumps(result, indent=1))
    draw(rows, out / "tip_convergence.png")
    print(f"wrote {out / 'tip.json'} ({result['total_s']:.0f} s)")
    return result


if __name__ == "__main__":
    main()
