"""Stability map: every scene of a grid either converges and passes its checks, or refuses
with a specific error — never a silent wrong number.

Run: `.venv/bin/python benchmarks/bench_stability.py [resolution] [--refused] [--s-min S]
[--s-max S]` (default "coarse"; ``--s-min``/``--s-max`` run only the scenes with s in that
range and keep every other row of the results file as it was). ``--refused`` keeps the
converged rows of the last results file (marked with the version that ran them), reruns
the others and runs the grid's scenes the file does not hold yet, cheapest first (the
file is written after every scene: an interrupted run resumes).
Grid (the box of issue 20): θ_S ∈ {179.9999 … 60}° × s ∈ {1e-3 … 1e4} Neo-Hookean, and
Gent I_m ∈ {1 … 100} × s ∈ {0.1 … 1e4} at θ_S = 150°, 120° and 82.8°; β for
n ∈ {0.01, 0.25, 0.5, 0.9, 0.99} from each converged ridge.
Checks per converged scene: finite h_r and fields, tip angle within 0.5° of θ_S (or, for a
Gent layer held at its extensibility limit, a wedge that opens beyond θ_S), β finite
and β > 0 (or |β| within its error estimate). Writes benchmarks/results/stability.json and
results/stability_map.png (resolution "coarse"), stability_<resolution>.json and
stability_map_<resolution>.png otherwise.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
THETAS = (179.9999, 179.9, 179.4, 150.0, 120.0, 100.0, 82.8, 75.0, 70.0, 65.0, 63.0, 60.0)
S_VALUES = (1e-3, 1e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1e3, 3e3, 1e4)
GENT_THETAS = (150.0, 120.0, 82.8)
GENT = [(I_m, s, theta) for theta in GENT_THETAS for I_m in (1.0, 2.0, 3.0, 10.0, 30.0, 100.0)
        for s in (0.1, 1.0, 10.0, 100.0, 1e3, 1e4)]
NS = (0.01, 0.25, 0.5, 0.9, 0.99)


def run_scene(s, theta, model, I_m, resolution) -> dict:
    import softridge

    row = {"s": s, "theta_s": theta, "model": model, "I_m": I_m}
    t0 = time.perf_counter()
    try:
        sol = softridge.solve_ridge(s, theta, model=model, I_m=I_m, resolution=resolution)
    except softridge.SolverError as err:
        return row | {"status": "refused", "error": str(err).splitlines()[0], "time_s": time.perf_counter() - t0,
                      "load_reached": err.diagnostics.get("load_reached")}
    except ValueError as err:
        return row | {"status": "invalid", "error": str(err), "time_s": time.perf_counter() - t0}
    row |= {"time_s": time.perf_counter() - t0, "ridge_height": sol.ridge_height, "error_estimate": sol.error_estimate,
            "tip_angle_error": sol.tip_angle - theta, "newton_iterations": sol.newton_iterations,
            "continuation_steps": len(sol.continuation_loads), "dofs": sol.dofs}
    problems = []
    if not (math.isfinite(sol.ridge_height) and np.all(np.isfinite(sol.displacement))):
        problems.append("non-finite solution")
    margin = softridge.ridge.strain_margin(sol) if sol.material.bounds_strain else None
    row["strain_margin"] = margin
    if abs(sol.tip_angle - theta) > 0.5:
        # Neumann's angle needs a bulk that cannot carry a point force. A Gent layer held at
        # its extensibility limit can (its stiffness diverges there): the wedge then opens
        # beyond θ_S, and refinement converges to that wider angle (CHANGELOG, issue 20)
        if margin is not None and margin < softridge.ridge.STRAIN_LIMIT_MARGIN and sol.tip_angle > theta:
            row["notes"] = [f"strain-locked layer (1 − I/I_m = {margin:.1e}): tip angle {sol.tip_angle:.2f}° "
                            f"opens beyond θ_S = {theta:g}°"]
        else:
            problems.append(f"tip angle {sol.tip_angle:.3f}° misses θ_S by more than 0.5°")
    try:
        b = softridge.beta(s, theta, NS, model=model, I_m=I_m, solution=sol)
        row |= {"beta": list(b.beta), "beta_error_estimate": list(b.error_estimate)}
        for n, v, e in zip(b.n, b.beta, b.error_estimate, strict=True):
            if not math.isfinite(v):
                problems.append(f"β not finite at n = {n}")
            elif v <= 0 and abs(v) > e:
                problems.append(f"β = {v:.3g} < 0 beyond its error estimate at n = {n}")
    except (softridge.SolverError, ValueError, FloatingPointError) as err:
        row["beta_error"] = str(err).splitlines()[0]
    row["status"] = "silent failure" if problems else "converged"
    row["problems"] = problems
    return row


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"converged": "tab:green", "refused": "tab:orange", "invalid": "tab:grey", "silent failure": "tab:red"}
    fig, axes = plt.subplots(1, 1 + len(GENT_THETAS), figsize=(12.0, 3.6), constrained_layout=True,
                             gridspec_kw={"width_ratios": [1.6] + [1.0] * len(GENT_THETAS)})
    neo = [r for r in rows if r["model"] == "neo-hookean"]
    ticks = sorted({r["theta_s"] for r in neo})
    axes[0].scatter([r["s"] for r in neo], [ticks.index(r["theta_s"]) for r in neo],
                    c=[colours[r["status"]] for r in neo], s=42, marker="s")
    axes[0].set_yticks(range(len(ticks)), [f"{t:g}" for t in ticks], fontsize=7)
    axes[0].set_ylabel(r"$\theta_S$ [deg] (not to scale)")
    axes[0].set_title("Neo-Hookean", fontsize=10)
    for ax, theta in zip(axes[1:], GENT_THETAS, strict=True):
        gent = [r for r in rows if r["model"] == "gent" and r["theta_s"] == theta]
        ax.scatter([r["s"] for r in gent], [r["I_m"] for r in gent], c=[colours[r["status"]] for r in gent],
                   s=42, marker="s")
        ax.set_yscale("log")
        ax.set_ylim(0.7, 150.0)
        ax.set_ylabel(r"Gent $I_m$")
        ax.set_title(rf"Gent, $\theta_S$ = {theta:g}°", fontsize=10)
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlim(3e-4, 3e4)
        ax.set_xlabel(r"$s = \gamma_s/GH$")
    for status, c in colours.items():
        axes[-1].scatter([], [], c=c, marker="s", label=status)
    axes[-1].legend(frameon=False, fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.savefig(path, dpi=160)
    plt.close(fig)


def main(resolution: str = "coarse", only_refused: bool = False, s_min: float = 0.0, s_max: float = math.inf) -> dict:
    import softridge

    softridge.enable_x64()
    scenes = [(s, th, "neo-hookean", None) for th in THETAS for s in S_VALUES]
    scenes += [(s, theta, "gent", I_m) for I_m, s, theta in GENT]
    suffix = "" if resolution == "coarse" else f"_{resolution}"
    path = HERE / "results" / f"stability{suffix}.json"
    kept, before = {}, {}
    if path.exists():
        old = json.loads(path.read_text())
        if old["resolution"] != resolution:
            raise SystemExit(f"{path} holds resolution {old['resolution']!r}, not {resolution!r}")
        # the rows not rerun stay in the file, each with the version that ran it
        before = {_key(r): r | {"version": r.get("version", "≤ 0.2.0")} for r in old["scenes"]}
    if only_refused:
        # keep what converged, and what this version already reran (the file is written
        # after every scene, so an interrupted rerun resumes); quick refusals first
        kept = {k: r for k, r in before.items()
                if r["status"] == "converged" or (r["status"] == "refused" and r["version"] == softridge.__version__)}
    # new scenes first, thin layers and sharp angles (the slow ones) last
    order = sorted(scenes, key=lambda sc: (before[sc]["time_s"] if sc in before else 0.0, sc[0], -sc[1]))
    done = dict(kept)
    for scene in order:
        if scene in done or not s_min <= scene[0] <= s_max:
            continue
        s, theta, model, I_m = scene
        r = run_scene(s, theta, model, I_m, resolution) | {"version": softridge.__version__,
                                                             "date": time.strftime("%Y-%m-%d")}
        done[scene] = r
        print(f"{model:11s} I_m={I_m} θ={theta:6.1f} s={s:8.0e}: {r['status']:9s} {r['time_s']:6.1f} s "
              + (r.get("error", "") or f"h_r={r['ridge_height']:.6g} tip err {r['tip_angle_error']:+.3f}°"), flush=True)
        out = _write(path, resolution, [done.get(sc, before.get(sc)) for sc in scenes if sc in done or sc in before],
                     len(scenes))
    out = _write(path, resolution, [done.get(sc, before.get(sc)) for sc in scenes if sc in done or sc in before],
                 len(scenes))
    plot(out["scenes"], HERE / "results" / f"stability_map{suffix}.png")
    print(out["counts"])
    return out


def _key(row) -> tuple:
    return (row["s"], row["theta_s"], row["model"], row["I_m"])


def _write(path, resolution, rows, grid_size) -> dict:
    """Write the results so far (after every scene: an interrupted run keeps what it did;
    in a rerun the rows not reached yet are the earlier ones, with their version)."""
    counts = {k: sum(r["status"] == k for r in rows) for k in ("converged", "refused", "invalid", "silent failure")}
    out = {"resolution": resolution, "machine": machine(), "counts": counts, "grid_size": grid_size, "scenes": rows}
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=1, default=float))
    return out


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("resolution", nargs="?", default="coarse")
    parser.add_argument("--refused", action="store_true",
                        help="keep the converged rows of the results file; run the others and the missing ones")
    parser.add_argument("--s-min", type=float, default=0.0, help="run only the scenes with s from this")
    parser.add_argument("--s-max", type=float, default=math.inf, help="run only the scenes with s up to this")
    args = parser.parse_args()
    main(args.resolution, only_refused=args.refused, s_min=args.s_min, s_max=args.s_max)
