"""Stability map: every scene of a grid either converges and passes its checks, or refuses
with a specific error — never a silent wrong number.

Run: `.venv/bin/python benchmarks/bench_stability.py [resolution] [--refused]` (default
"coarse"); ``--refused`` reruns only the scenes the last results file did not converge
(after a solver change) and keeps the other rows, marked with the version that ran them.
Grid: θ_S ∈ {179.9 … 63}°, s ∈ {1e-3 … 1e4} Neo-Hookean, and Gent I_m ∈ {1, 3, 10, 100} on
s ∈ {10, 1e3, 1e4} at 120°; β for n ∈ {0.01, 0.25, 0.5, 0.9, 0.99} from each converged ridge.
Checks per converged scene: finite h_r and fields, tip angle within 0.5° of θ_S, β finite
and β > 0 (or |β| within its error estimate). Writes benchmarks/results/stability.json and
results/stability_map.png.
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
THETAS = (179.9, 179.4, 150.0, 120.0, 100.0, 82.8, 75.0, 70.0, 63.0)
S_VALUES = (1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4)
GENT = [(I_m, s) for I_m in (1.0, 3.0, 10.0, 100.0) for s in (10.0, 1e3, 1e4)]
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
    if abs(sol.tip_angle - theta) > 0.5:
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
    fig, ax = plt.subplots(figsize=(6.0, 3.8), constrained_layout=True)
    for r in rows:
        if r["model"] != "neo-hookean":
            continue
        ax.scatter(r["s"], r["theta_s"], c=colours[r["status"]], s=60, marker="s")
    for status, c in colours.items():
        ax.scatter([], [], c=c, marker="s", label=status)
    ax.set_xscale("log")
    ax.set_xlabel(r"$s = \gamma_s/GH$")
    ax.set_ylabel(r"$\theta_S$ [deg]")
    ax.set_title("Neo-Hookean stability map", fontsize=10)
    ax.legend(frameon=False, fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.savefig(path, dpi=160)
    plt.close(fig)


def main(resolution: str = "coarse", only_refused: bool = False) -> dict:
    import softridge

    softridge.enable_x64()
    scenes = [(s, th, "neo-hookean", None) for th in THETAS for s in S_VALUES]
    scenes += [(s, 120.0, "gent", I_m) for I_m, s in GENT]
    path = HERE / "results" / "stability.json"
    kept, before, order = {}, {}, list(scenes)
    if only_refused:
        old = json.loads(path.read_text())
        if old["resolution"] != resolution:
            raise SystemExit(f"{path} holds resolution {old['resolution']!r}, not {resolution!r}")
        # keep what converged, and what this version already reran (the file is written
        # after every scene, so an interrupted rerun resumes); quick refusals first
        before = {_key(r): r | {"version": r.get("version", "≤ 0.2.0")} for r in old["scenes"]}
        kept = {k: r for k, r in before.items() if r["status"] == "converged" or r["version"] == softridge.__version__}
        order = sorted(scenes, key=lambda sc: before[sc]["time_s"] if sc in before else 0.0)
    done = dict(kept)
    for scene in order:
        if scene in done:
            continue
        s, theta, model, I_m = scene
        r = run_scene(s, theta, model, I_m, resolution) | {"version": softridge.__version__}
        done[scene] = r
        print(f"{model:11s} I_m={I_m} θ={theta:6.1f} s={s:8.0e}: {r['status']:9s} {r['time_s']:6.1f} s "
              + (r.get("error", "") or f"h_r={r['ridge_height']:.6g} tip err {r['tip_angle_error']:+.3f}°"), flush=True)
        out = _write(path, resolution, [done.get(sc, before.get(sc)) for sc in scenes if sc in done or sc in before])
    out = _write(path, resolution, [done.get(sc, before.get(sc)) for sc in scenes if sc in done or sc in before])
    plot(out["scenes"], HERE / "results" / "stability_map.png")
    print(out["counts"])
    return out


def _key(row) -> tuple:
    return (row["s"], row["theta_s"], row["model"], row["I_m"])


def _write(path, resolution, rows) -> dict:
    """Write the results so far (after every scene: an interrupted run keeps what it did;
    in a rerun the rows not reached yet are the earlier ones, with their version)."""
    counts = {k: sum(r["status"] == k for r in rows) for k in ("converged", "refused", "invalid", "silent failure")}
    out = {"resolution": resolution, "machine": machine(), "counts": counts, "scenes": rows}
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=1, default=float))
    return out


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--refused"]
    main(*args[:1], only_refused="--refused" in sys.argv[1:])
