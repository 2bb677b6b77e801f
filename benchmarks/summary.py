"""Regenerate benchmarks/README.md and its plots from benchmarks/results/*.json.

Run: `.venv/bin/python benchmarks/summary.py` (the last step of `make bench`).
Every number in the summary is read from a results file written by a benchmark script.
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"


def _cell_points(tipd) -> str:
    """', m × q points in (ln R, Φ)' of the tip bench's angular cells, where its file records them."""
    for row in tipd["rows"]:
        for entry in row.get("n", {}).values():
            if "cell_points" in entry["angular"]:
                m, q = entry["angular"]["cell_points"]
                return f", {m} × {q} points in (ln R, Φ)"
    return ""


def _load(name):
    path = RESULTS / name
    return json.loads(path.read_text()) if path.exists() else None


def _plot_convergence(conv) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    for key, label in (("ridge_height_error", "relative error of $h_r$"), ("beta_error", r"relative error of $\beta$")):
        fig, ax = plt.subplots(figsize=(5.2, 3.6), constrained_layout=True)
        for scene in conv["scenes"]:
            pts = [r for r in scene["ladder"] if key in r]
            if not pts:
                continue
            t = [r["warm_s"] + (r["beta_time_s"] if key == "beta_error" else 0.0) for r in pts]
            line = ax.loglog(t, [r[key] for r in pts], "o-", label=scene["label"])[0]
            for r, ti in zip(pts, t, strict=True):
                ax.annotate(r["level"], (ti, r[key]), fontsize=6, color=line.get_color(),
                            xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("warm wall time [s]" + (" (solve + β)" if key == "beta_error" else ""))
        ax.set_ylabel(label + " (vs finest level)")
        ax.legend(frameon=False, fontsize=7)
        name = f"convergence_{'h_r' if key == 'ridge_height_error' else 'beta'}.png"
        fig.savefig(RESULTS / name, dpi=160)
        plt.close(fig)
        files.append(name)
    return files


PARTS = ("assembly", "factorization", "solve", "line_search", "residual")


def _scaling(conv) -> list[str]:
    """Log–log slope against DOFs of each part of a warm solve over the ladder, and the
    JIT compile time (cold first solve in a fresh process − warm solve)."""
    import numpy as np

    out = ["## Where the time goes, against DOFs (the ladder above)", "",
           "Warm seconds per part of the solve (all Newton steps of all levels), and the log–log slope of each "
           "against DOFs. Compile = cold (first solve in a fresh process) − warm: JIT compilation of the energy "
           "functions for each level's array shapes.", "",
           "| scene | level | DOFs | compile | " + " | ".join(PARTS) + " |", "|---" * (4 + len(PARTS)) + "|"]
    for sc in conv["scenes"]:
        ok = [r for r in sc["ladder"] if "failed" not in r]
        for r in ok:
            out.append(f"| {sc['label']} | {r['level']} | {r['dofs']} | {r['cold_s'] - r['warm_s']:.2f} | "
                       + " | ".join(f"{r['timings'][k]:.3f}" for k in PARTS) + " |")
        if len(ok) > 2:
            dofs = np.log([r["dofs"] for r in ok])
            slopes = [np.polyfit(dofs, np.log([max(r["timings"][k], 1e-6) for r in ok]), 1)[0] for k in PARTS]
            comp = np.polyfit(dofs, np.log([max(r["cold_s"] - r["warm_s"], 1e-3) for r in ok]), 1)[0]
            out.append(f"| {sc['label']} | slope vs DOFs | | {comp:.2f} | " + " | ".join(f"{x:.2f}" for x in slopes)
                       + " |")
    return out + [""]


def _sampling(scan) -> list[str]:
    rows = scan["rows"]
    points = sorted({r["points"] for r in rows})
    slope = scan.get("time_vs_lines_points_loglog_slope")
    out = [f"Cost of one β evaluation (n = {scan['n']}) against its sampling — the default method (exponential "
           "sum), O(L·P) for L lines of P points per half line"
           + (f"; time ∝ (L·P)^{slope:.2f}" if slope is not None else "")
           + ". Each cell: warm time, and |β − β(densest)|/β.", "",
           "| lines/octave (lines) | " + " | ".join(f"P = {p}" for p in points) + " |",
           "|---" * (1 + len(points)) + "|"]
    for m in sorted({r["lines_per_octave"] for r in rows}):
        cells = {r["points"]: r for r in rows if r["lines_per_octave"] == m}
        first = next(iter(cells.values()))
        out.append(f"| {m} ({first['lines']}) | " + " | ".join(
            f"{cells[p]['time_s'] * 1e3:.0f} ms, {cells[p]['difference_from_densest']:.1e}" for p in points) + " |")
    from softridge.dissipation import SAMPLINGS  # the presets as the code has them, not as remembered

    presets = ", ".join(f"{k} = ({v.lines_per_octave}, {v.points})" for k, v in SAMPLINGS.items())
    return out + ["", f"The presets (lines per octave, points per half line): {presets}.", ""]


def _stability_section(stab: dict, image: str) -> list:
    """The stability map's counts, figure, notes, refusals and slowest scenes."""
    c = stab["counts"]
    grid = stab.get("grid_size", len(stab["scenes"]))
    pending = grid - len(stab["scenes"])
    lines = [f"## Stability map ({stab['resolution']})", "",
             f"{len(stab['scenes'])} scenes at resolution {stab['resolution']}"
             + (f" ({pending} of the grid's {grid} not run yet)" if pending else "") + ": "
              f"{c['converged']} converged and passed their checks, {c['refused']} refused with a SolverError, "
              f"{c['invalid']} rejected as invalid input, {c['silent failure']} silent failures "
              "(`bench_stability.py`; checks: finite fields, tip angle within 0.5° (or a strain-locked "
              "Gent layer whose wedge opens beyond θ_S), β finite and positive).", "",
              f"![stability map]({image})", ""]
    noted = [r for r in stab["scenes"] if r.get("notes")]
    if noted:
        lines += ["Converged with a note: " + "; ".join(
            f"{r['model']} I_m = {r['I_m']:g}, {r['theta_s']:g}°, s = {r['s']:g}: {' '.join(r['notes'])}"
            for r in noted) + ".", ""]
    refused = [r for r in stab["scenes"] if r["status"] != "converged"]
    if refused:
        lines += ["| model | I_m | θ_S | s | status | version | message |", "|---|---|---|---|---|---|---|"]
        lines += [f"| {r['model']} | {r['I_m']} | {r['theta_s']} | {r['s']:g} | {r['status']} | "
                  f"{r.get('version', '')} | {r.get('error') or '; '.join(r.get('problems', []))} |"
                  for r in refused]
        lines.append("")
    slow = sorted((r for r in stab["scenes"] if r["status"] == "converged"), key=lambda r: -r["time_s"])[:10]
    if slow:
        lines += ["Slowest converged scenes (ridge and β for all n, seconds): " + "; ".join(
            f"{r['model']} {r['theta_s']}° s = {r['s']:g}" + (f" I_m = {r['I_m']:g}" if r["I_m"] else "")
            + f": {r['time_s']:.0f} (version {r.get('version', '≤ 0.2.0')})" for r in slow)
            + ". Rows of different versions ran on the machines of their day (a rerun of the refused "
            "scenes keeps the converged rows).", ""]
    over = [r for r in stab["scenes"] if r["status"] == "converged" and r["time_s"] > 60.0]
    lines += [f"Converged scenes over 60 s: {len(over)} of {sum(r['status'] == 'converged' for r in stab['scenes'])}.",
              ""]
    return lines


def _rel(errors, values) -> float:
    """The largest error estimate relative to its value (nested lists alike)."""
    def flat(x):
        return [y for z in x for y in flat(z)] if isinstance(x, list) else [x]

    return max(abs(e / v) for e, v in zip(flat(errors), flat(values), strict=True))


def _speed_goals() -> list[str]:
    """Issue 18's table from the files of this run: each timed result with its error."""
    rows = []
    cold, beta, sweep, grad = (_load(f) for f in ("cold.json", "beta.json", "sweep.json", "gradients.json"))
    if cold:
        for key, label, goal in (("filled cache", "not the first on the machine (compilation cache filled)", 2.5),
                                 ("empty cache", "the first process on a fresh machine (cache empty)", 5.0)):
            r = cold["summary"][key]
            rows.append(f"| `softridge ridge --s 1 --theta 120`, fresh process, {label} | {r['cli_median_s']:.2f} s | "
                        f"≤ {goal:g} s | h_r ± {r['error_estimate']:.1e} H |")
    nutils = _load("nutils.json")
    if nutils:
        r = next(x for x in nutils["resolutions"] if x["resolution"] == "default")
        rows.append(f"| the same command on a filled cache against Nutils {nutils['nutils_version']} at matched "
                    f"accuracy, fresh processes, alternating in one run | {r['ratio']:.3f} × Nutils "
                    f"({r['cli_median_s']:.2f} s / {r['nutils_process_s']:.1f} s) | ≤ 0.1 × Nutils | h_r of both "
                    f"equal to {r['h_r_rel_diff']:.0e}; its error {r['softridge_h_r_error_vs_finest']:.1e} |")
    if beta:
        for key, goal in (("1 n", 0.2), ("4 n", 0.4)):
            r = beta["beta_from_solution"][key]
            rows.append(f"| β, {key}, from a default solution, with its estimate | {r['median_s']:.3f} s | "
                        f"≤ {goal:g} s | largest estimate {_rel(r['error_estimate'], r['beta']):.1e} of β |")
    if sweep:
        r = sweep["runs"]["cold_2_workers"]
        rows.append(f"| {len(sweep['s'])} s × {len(sweep['n'])} n β(s) curve, {sweep['resolution']}, cold process, "
                    f"{r['workers']} workers | {r['process_wall_s']:.1f} s | ≤ 45 s | "
                    f"largest estimate {_rel(sweep['beta_error'], sweep['beta']):.1e} of β |")
    if grad:
        f = grad["fit"]
        rows.append(f"| fit of n and I_m to {f['points']} points from a far start, {grad['resolution']}, "
                    f"{f['workers']} threads | {f['wall_time_s']:.1f} s | ≤ 30 s | n ± {f['n_err']:.1e}, "
                    f"I_m ± {f['I_m_err']:.2g} (standard errors) |")
    figures = _load("figures.json")
    if figures:
        for name, r in figures["runs"].items():
            goal = figures["goals_s"]["quick" if name.startswith("quick") else "full"]
            workers = r.get("workers", 1)
            side = "" if workers == 1 else f", figures side by side on {workers} processes"
            rows.append(f"| `softridge figures{' --quick' if name.startswith('quick') else ''}`, fresh process, "
                        f"empty output folder, {name.split(', ', 1)[1]}{side} | {r['wall_s']:.1f} s | "
                        f"≤ {goal:g} s | each figure's own (its numbers in figures.json) |")
    if not rows:
        return []
    return ["## Speed goals (issue 18), from the files below", "",
            "Each row from its own benchmark's last run (the machine's speed drifts by up to 2× between hours "
            "and days: compare within one file).", "",
            "| what | measured | goal | error of the result |", "|---|---|---|---|", *rows, "",
            "The full `softridge figures` set (`bench_figures.py --full`, 5 to 10 minutes) and `make test` are "
            "timed outside `make bench` (CHANGELOG).", ""]


def main() -> str:
    lines = ["# Benchmarks", "",
             "Regenerated by `make bench` (each script writes `results/*.json`, then `summary.py` writes this "
             "page). Machine of each run is recorded in its JSON file.", ""]
    lines += _speed_goals()
    conv = _load("convergence.json")
    if conv:
        m = conv["machine"]
        lines += ["## Error against run time", "",
                  f"Machine: {m['cpu']}, {m['cores']} cores, jax {m['jax']}, scipy {m['scipy']}, "
                  f"factorisation {m['factorization']}. β at n = {conv['n']}. Errors relative to the finest "
                  "level (`extra`, 4 refinements); `coarse`, `default`, `fine` are the library presets.", "",
                  "| scene | level | DOFs | h_r | err h_r | β | err β | est. err β | cold [s] | warm [s] | β [s] |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for sc in conv["scenes"]:
            for r in sc["ladder"]:
                if "failed" in r:
                    lines.append(f"| {sc['label']} | {r['level']} | failed: {r['failed']} |||||||||")
                    continue
                e1 = f"{r['ridge_height_error']:.1e}" if "ridge_height_error" in r else "ref"
                e2 = f"{r['beta_error']:.1e}" if "beta_error" in r else "ref"
                lines.append(f"| {sc['label']} | {r['level']} | {r['dofs']} | {r['ridge_height']:.9g} | {e1} | "
                             f"{r['beta']:.7g} | {e2} | {r['beta_error_estimate'] / r['beta']:.1e} | "
                             f"{r['cold_s']:.1f} | {r['warm_s']:.2f} | {r['beta_time_s']:.2f} |")
            order = ", ".join(f"{k.replace('_error', '')}: {v:.2f}" for k, v in sc["observed_order"].items())
            if order:
                lines.append(f"| {sc['label']} | observed order (per halving of h) | {order} |||||||||")
        for sc in conv["scenes"]:
            lin = [f"{r['level']} {r['beta_error_vs_linear']:.1e}" for r in sc["ladder"] if "beta_error_vs_linear" in r]
            if lin:
                lines += ["", f"{sc['label']}: |β/β̂ − 1| against linear theory: " + ", ".join(lin)]
        lines += [""] + [f"![{f}](results/{f})" for f in _plot_convergence(conv)] + [""]
        lines += _scaling(conv)
    ridge = _load("ridge.json")
    if ridge:
        lines += ["## Static solve: where the time goes (warm medians)", "",
                  "| scene | resolution | DOFs | cold process [s] | warm [s] | Newton its | assembly | "
                  "factorisation | Krylov/solve | line search | factorisations |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in ridge["scenes"]:
            t = r["timings_s"]
            cold = f"{r['cold_process_s']:.1f}" if "cold_process_s" in r else ""
            lines.append(f"| {r['theta_s']}°, s = {r['s']:g} {r['model']} | {r['resolution']} | {r['dofs']} | "
                         f"{cold} | {r['warm_median_s']:.2f} | {r['newton_iterations']} | {t['assembly']:.2f} | "
                         f"{t['factorization']:.2f} | {t['solve']:.2f} | {t['line_search']:.2f} | "
                         f"{t['factorizations']} |")
        lines.append("")
    beta = _load("beta.json")
    if beta:
        w = beta["beta_with_estimate"]
        lines += ["## β from a solution", "",
                  f"θ_S = 120°, s = {beta['scene']['s']:g}, {beta['scene']['resolution']} "
                  f"({beta['scene']['dofs']} DOFs), with its error estimate (the solution's and the coarser "
                  "level's field on the default lines, and the solution on a coarser sampling). "
                  "`exact`: product integration of the (X̃ − X)^−n kernel, O(points²) per line; `expsum`: "
                  "the kernel as a sum of exponentials, O(points) per line; `one call`: every n in one pass "
                  "(what `softridge.beta` does). Difference: largest |β_expsum/β_exact − 1| (the exact "
                  "method's 2×2-Gauss far pairs carry ~1e-8).", "",
                  "| n | method | median [s] | β | error estimate | expsum vs exact |", "|---|---|---|---|---|---|"]
        for v in w.values():
            for method in ("exact", "expsum", "expsum one call"):
                x = v[method]
                err = [sum(parts) for parts in zip(*x["error_parts"].values(), strict=True)]
                diff = f"{max(v['relative_difference_expsum_exact']):.1e}" if method != "exact" else "ref"
                lines.append(f"| {', '.join(f'{n:g}' for n in v['n'])} | {method} | {x['median_s']:.3f} | "
                             f"{', '.join(f'{b:.7f}' for b in x['beta'])} | {', '.join(f'{e:.1e}' for e in err)} "
                             f"| {diff} |")
        c = beta["compile_s"]
        lines += ["", "First-call XLA compilation [s]: " + ", ".join(f"{k} {v:.1f}" for k, v in c.items())
                  + f". `softridge beta` cold in a fresh process {beta['cli_cold_s']:.1f} s.", ""]
        cost = beta["cost_vs_points"]
        lines += [f"Cost of one β against points per line (n = {cost['n']}, {cost['lines_per_octave']} lines "
                  "per octave):", "", "| points | exact [s] | expsum [s] | ratio | relative difference |",
                  "|---|---|---|---|---|"]
        lines += [f"| {r['points']} | {r['exact_s']:.3f} | {r['expsum_s']:.3f} | {r['ratio_expsum_to_exact']:.2f} | "
                  f"{r['relative_difference']:.1e} |" for r in cost["rows"]]
        lines += ["", "![beta_cost.png](results/beta_cost.png)", ""]
        if "sampling_scan" in beta:
            lines += _sampling(beta["sampling_scan"])
    cold = _load("cold.json")
    if cold:
        sc = cold["scene"]
        lines += ["## A cold solve, taken apart", "",
                  f"θ_S = {sc['theta_s']:g}°, s = {sc['s']:g}, {sc['resolution']}, each in a fresh process "
                  f"(medians of {cold['repeats']}); JAX's persistent compilation cache off, empty (the first "
                  "process on a machine) or filled by the process before (every later one). CLI: the wall time "
                  "of `softridge ridge --s 1 --theta 120` in the same cache state.", "",
                  "| cache | import [s] | XLA compilations | compile [s] | cache hits | solve [s] | CLI [s] |",
                  "|---|---|---|---|---|---|---|"]
        for state, x in cold["summary"].items():
            lines.append(f"| {state} | {x['import_s']:.2f} | {x['compiles']} | {x['compile_s']:.2f} | "
                         f"{x['cache_hits']} | {x['solve_s']:.2f} | {x['cli_median_s']:.2f} |")
        lines.append("")
    ls = _load("linsolve.json")
    if ls:
        sc = ls["scene"]
        lines += ["## Sparse factorisation of the Hessian", "",
                  f"θ_S = {sc['theta_s']:g}°, s = {sc['s']:g}, the Hessian at the equilibrium; best of 3. "
                  "`superlu (Factorization)` is the default, as `linsolve.Factorization` runs it (Ruiz-"
                  "equilibrated, symmetric mode: minimum degree on A + Aᵀ, diagonal pivots); `superlu (COLAMD)` "
                  "is how it ran before (partial pivoting). PARDISO rows need the optional "
                  "`softridge[pardiso]` (mtype −2, symmetric indefinite, is what `linsolve.Factorization` "
                  "uses with it; 11 is the nonsymmetric mode). Newton uses the "
                  "factorisation as the preconditioner of GMRES, so the solve time counts as often as "
                  "the iterations.", "",
                  "| resolution | DOFs | solver | factor [s] | solve [s] | ‖Ax − b‖/‖b‖ |", "|---|---|---|---|---|---|"]
        lines += [f"| {r['resolution']} | {r['dofs']} | {r['solver']} | {r['factor_s']:.3f} | {r['solve_s']:.3f} | "
                  f"{r['relative_residual']:.1e} |" for r in ls["rows"]]
        lines.append("")
    tipd = _load("tip.json")
    if tipd:
        sc, tg = tipd["scene"], tipd["targets"]
        lines += ["## The tip law as R → 0 (Fig. 8, eq. (34))", "",
                  f"θ_S = {sc['theta_s']:g}°, s = {sc['s']:g}, {sc['model']}, Φ = {sc['Phi']:g}: ε/ε_asym "
                  f"({tipd['estimator']}) against R from the smallest resolved R to 1e-2 γ_s/G, fitted by "
                  "A (1 + c R^κ); uncertainty of A: " + tipd["uncertainty"] + ". Targets: |A − 1| ≤ "
                  f"{tg['A']:g}, the innermost decade's exponent within {tg['exponent']:g} of −(1 + n), the "
                  f"angular profile at the smallest R within {tg['angular']:g} (means over 23 cells of π/24 in Φ "
                  f"and the R window{_cell_points(tipd)}: the point values spike where a ray crosses an element "
                  "edge); the line quadrature alone, on the exact fold map, is the floor.", "",
                  "| tip element [γ_s/G] | refinements | DOFs | n | A | exponent (expected) | angular deviation "
                  "| quadrature floor | points per line (angular) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for r in tipd["rows"]:
            if not r.get("n"):
                lines.append(f"| {r['tip_fraction']:g} | {r['refinements']} | — | — | refused: "
                             f"SolverError, load reached {r.get('load_reached', float('nan')):.3g} | | | | |")
                continue
            for n, x in r["n"].items():
                f = x["fit"]
                lines.append(f"| {r['tip_fraction']:g} | {r['refinements']} | {r['dofs']} | {n} | "
                             f"{f['A']:.3f} ± {f['A_uncertainty']:.3f} | {x['exponent_inner_decade']:.3f} "
                             f"({x['expected_exponent']:.2f}) | {x['angular']['ratio_deviation_max']:.3f} | "
                             f"{x['angular']['quadrature_floor_max']:.3f} | "
                             f"{x['angular'].get('points_per_line', '—')} |")
        for n, lad in tipd["ring_ladder"].items():
            if lad:
                lines += ["", f"n = {n}: the limit A over 1, 2, 3 ring refinements, "
                          + ", ".join(f"{a:.3f}" for a in lad["A_h"])
                          + f"; extrapolated A_0 = {lad['A_0']:.3f} ± {lad['uncertainty']:.3f} (observed order "
                          f"{lad['order']:.1f})."]
        lines += ["", "![tip_convergence.png](results/tip_convergence.png)", ""]
    cov = _load("tip_coverage.json")
    if cov:
        lines += ["## β's error estimate against a finer tip", "",
                  f"`bench_tip_coverage.py`: β at the {cov['resolution']} preset and with the tip alone "
                  f"{cov['tip_factor']}× finer (`tip_fraction`), default sampling; the move |Δβ|/β against the "
                  f"estimate's relative size, in % (**bold**: not covered). Covered: {cov['covered']} of "
                  f"{cov['cells']}.", "",
                  "| s | θ_S | " + " | ".join(f"n = {n}" for n in cov["n"]) + " |",
                  "|---|---|" + "---|" * len(cov["n"])]
        for r in cov["rows"]:
            cells = []
            for c in r["n"].values():
                text = f"{c['move_rel'] * 100:.2f} / {c['estimate_rel'] * 100:.2f}"
                cells.append(text if c["covered"] else f"**{text}**")
            gent = f", Gent I_m = {r['I_m']:g}" if r.get("I_m") else ""
            lines.append(f"| {r['s']:g} | {r['theta_s']:g}°{gent} | " + " | ".join(cells) + " |")
        lines.append("")
    grad = _load("gradients.json")
    if grad:
        lines += ["## Gradients", "", "| scene | β [s] | value and grad [s] | ratio |", "|---|---|---|---|"]
        for r in grad["gradients"]:
            gent = f", Gent I_m = {r['I_m']:g}" if r["I_m"] else ""
            lines.append(f"| {r['theta_s']}°, s = {r['s']:g}, n = {r['n']}{gent} | {r['time_value_s']:.2f} | "
                         f"{r['time_value_and_grad_s']:.2f} | {r['ratio']:.2f} |")
        f = grad["fit"]
        lines += ["", f"Fit of n and I_m to the {f['points']}-point synthetic set ({grad['resolution']} resolution): "
                  f"n = {f['n']:.4f} ± {f['n_err']:.4f}, I_m = {f['I_m']:.3f} ± {f['I_m_err']:.3f} (true 0.3, 10), "
                  + (f"started from the coarse mesh's fit ({f['start']['evaluations']} evaluations, "
                     f"{f['start']['wall_time_s']:.1f} s), then " if f.get("start") else "")
                  + f"{f['evaluations']} evaluations, {f['cold_solves']} cold + {f['warm_solves']} warm solves, "
                  f"{f['wall_time_s']:.1f} s"
                  + (f" on {f['workers']} threads ({f['wall_time_one_thread_s']:.0f} s on one, "
                     f"{f['wall_time_first_fit_one_thread_s']:.0f} s on one in the process's first fit, which "
                     f"compiles; estimates within {f['max_rel_difference_to_one_thread']:.0e} relative)"
                     if "workers" in f else "")
                  + (f"; at the resolution alone (no coarse start) {f['without_start']['evaluations']} evaluations, "
                     f"{f['without_start']['cold_solves']} cold + {f['without_start']['warm_solves']} warm solves, "
                     f"{f['without_start']['wall_time_s']:.1f} s, estimates within "
                     f"{f['without_start']['max_rel_difference']:.0e} relative" if "without_start" in f else "")
                  + ". Target ratio ≤ 1.5; the fit ≤ 30 s.", ""]
    lin = _load("linear.json")
    if lin:
        sr_, q = lin["softridge"], lin.get("scipy_quad", {})
        lines += ["## Linear theory", "", f"β̂ for {lin['case']['n_s']} values of s: softridge "
                  f"{sr_['warm_median_s'] * 1e3:.1f} ms warm (first call {sr_['first_call_s']:.2f} s)"
                  + (f"; scipy quad point by point {q['total_s']:.2f} s" if "total_s" in q else "")
                  + (f"; largest relative difference {lin['max_rel_disagreement']:.1e}"
                     if "max_rel_disagreement" in lin else "")
                  + ". Target ≤ 1 s.", ""]
    for suffix in ("", "_default", "_fine"):
        stab = _load(f"stability{suffix}.json")
        if stab:
            lines += _stability_section(stab, f"results/stability_map{suffix}.png")
    sw = _load("sweep.json")
    if sw:
        r = sw["runs"]
        lines += ["## Parameter sweep", "",
                  f"β(s) at θ_S = {sw['theta_s']:g}° for n ∈ {sw['n']}, {len(sw['s'])} values of s in "
                  f"[{sw['s'][0]:g}, {sw['s'][-1]:g}], resolution {sw['resolution']} (`bench_sweep.py`; each "
                  "run a fresh process, JIT compilation included).", "",
                  "| run | wall time (s) | static solves | from cache | warm starts | workers |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| {name.replace('_', ' ')} | {x['wall_s']:.1f} | {x['solved']} | {x['from_cache']} | "
                  f"{x['warm_starts']} | {x['workers']} |" for name, x in r.items()]
        busy = r["cold_1_worker"].get("cores_busy_in_process")
        lines += ["", f"2 workers: {sw['speedup_2_workers']:.2f}× the speed of one; "
                  f"cache {sw['cache_size_MB']:.1f} MB."
                  + (f" One sweeping process alone keeps {busy:.2f} cores busy (XLA's threads)." if busy else "")
                  + " Worker processes load their kernels from the per-user compilation cache (filled by earlier "
                  "softridge processes on the machine); a sweep in one process (workers=1) compiles its own, "
                  "so the ratio mixes the second core with the compilations saved.", ""]
    peer = _load("peer.json")
    if peer:
        lines += ["## A peer side by side: scikit-fem", "",
                  f"θ_S = 120°, s = 1, Neo-Hookean, on softridge's own meshes (`bench_peer.py`, scikit-fem "
                  f"{peer['skfem_version']}, `pip install softridge[peer]`). Both codes solve the same discrete "
                  "equations (residual and tangent agree dof by dof to 1e-15 on a random state), so matched "
                  "accuracy is the same mesh; h_r error against the finest level is softridge's from the ladder. "
                  "`skfem`: continuation on the final mesh; `skfem levels`: softridge's schedule (base-mesh "
                  "continuation, then one Newton solve per level); both plain Newton with a fresh SuperLU each "
                  "step. Ratios are scikit-fem time / softridge time.", "",
                  "| resolution | DOFs | h_r error | solver | h_r | rel. diff | Newton its | cold [s] | warm [s] | "
                  "ratio cold | ratio warm |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in peer["resolutions"]:
            for name in ("softridge", "skfem", "skfem_levels"):
                x = r.get(name)
                if not x:
                    continue
                rel = f"{x['h_r_rel_diff']:.1e}" if "h_r_rel_diff" in x else "—"
                ratios = (f"{x['ratio_cold']:.2f} | {x['ratio_warm']:.2f}" if "ratio_cold" in x else "— | —")
                lines.append(f"| {r['resolution']} | {r['dofs']} | {r['softridge_h_r_error_vs_finest']:.1e} | "
                             f"{name.replace('_', ' ')} | {x['ridge_height']:.12f} | {rel} | "
                             f"{x['newton_iterations']} | {x['cold_s']:.2f} | {x['warm_s']:.2f} | {ratios} |")
        lines.append("")
    nutils = _load("nutils.json")
    if nutils:
        lines += ["## A second peer: Nutils", "",
                  f"θ_S = 120°, s = 1, the isochoric Neo-Hookean of `softridge ridge` (`bench_nutils.py`, Nutils "
                  f"{nutils['nutils_version']}, `pip install softridge[peer]`): 𝒰 as one Nutils functional of a P2 "
                  "displacement and a P1 pressure on softridge's base mesh (`nutils.mesh.simplex`), softridge's "
                  "schedule (load continuation on the base mesh from the last equilibrium, Nutils' "
                  "LinesearchNewton; red refinement by `topo.refined`, the same meshes; the fields carried over by "
                  "an L2 projection onto the nested spaces; Newton at full load per level). Same equations on the "
                  "same meshes, so matched accuracy is the same resolution: h_r error against the finest level is "
                  "softridge's from the ladder. Fresh processes, medians of "
                  f"{nutils['repeats']} alternating runs: the Nutils process imports Nutils, reads the base mesh "
                  "and solves; the command line also writes its figure and files.", "",
                  "| resolution | DOFs | h_r (Nutils) | rel. diff to softridge | h_r error | Newton its (Nutils) | "
                  "Nutils process [s] | of it import / solve [s] | `softridge ridge` [s] | ratio |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for r in nutils["resolutions"]:
            cli = f"{r['cli_median_s']:.2f} | {r['ratio']:.3f}" if "ratio" in r else "— | —"
            lines.append(f"| {r['resolution']} | {r['dofs']} | {r['nutils_ridge_height']:.12f} | "
                         f"{r['h_r_rel_diff']:.1e} | {r['softridge_h_r_error_vs_finest']:.1e} | "
                         f"{r['nutils_newton_iterations']} | {r['nutils_process_s']:.2f} | "
                         f"{r['nutils_import_s']:.2f} / {r['nutils_solve_s']:.2f} | {cli} |")
        lines.append("")
    text = "\n".join(lines)
    (HERE / "README.md").write_text(text)
    return text


if __name__ == "__main__":
    print(main())
