"""Time of β: from an existing RidgeSolution (warm), `softridge beta` cold in a fresh
process, and the cost of the travelling-wave integral against its sampling.

Run: `.venv/bin/python benchmarks/bench_beta.py`. Scene θ_S = 120°, s = 1, default
resolution, n = 0.25. The sampling scan times one β evaluation (product integration:
exact pair weights of (X̃ − X)^{−n} on every pair of intervals of a line, so O(L·P²) for
L lines of P points) for lines per octave × points per half line, and its difference from
the densest sampling. Writes benchmarks/results/beta.json and prints a summary.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
REPEATS = 3
LINES_PER_OCTAVE = (2, 4, 6, 8)
POINTS = (60, 100, 160, 240, 360)


def _median_time(f, repeats=REPEATS) -> float:
    f()  # compile for this shape
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def sampling_scan(sol, n: float = 0.25) -> dict:
    """β and its warm time for each (lines per octave, points); slopes of time vs L·P²."""
    import numpy as np

    from softridge.dissipation import Sampling, beta_from_displacement, line_sampling

    g = sol.scene.gamma_ratio
    rows = []
    for m in LINES_PER_OCTAVE:
        for P in POINTS:
            ls = line_sampling(sol, Sampling(m, P))

            def one(ls=ls):
                return float(beta_from_displacement(sol.displacement, ls, sol.s, g, n))

            t = _median_time(one)
            rows.append({"lines_per_octave": m, "points": P, "lines": int(ls.X.shape[0]), "beta": one(), "time_s": t})
            print(f"  sampling {m} lines/octave, {P} points ({ls.X.shape[0]} lines): β = {rows[-1]['beta']:.8f}, "
                  f"{t * 1e3:.0f} ms", flush=True)
    ref = rows[-1]["beta"]
    for r in rows:
        r["difference_from_densest"] = abs(r["beta"] - ref) / ref
    work = np.array([r["lines"] * r["points"] ** 2 for r in rows], float)
    times = np.array([r["time_s"] for r in rows])
    slope = float(np.polyfit(np.log(work), np.log(times), 1)[0])
    return {"n": n, "rows": rows, "time_vs_lines_points2_loglog_slope": slope}


def main() -> dict:
    import softridge

    softridge.enable_x64()
    sol = softridge.solve_ridge(1.0, 120.0)
    softridge.beta(1.0, 120.0, 0.25, solution=sol)  # JIT warm-up
    times = {}
    for ns in ((0.25,), (0.1, 0.25, 0.5, 0.75)):
        samples = []
        for _ in range(REPEATS):
            r = softridge.beta(1.0, 120.0, ns, solution=sol)
            samples.append(r.wall_time)
        times[f"{len(ns)} n"] = {"median_s": statistics.median(samples), "samples_s": samples, "beta": list(r.beta),
                                 "error_estimate": list(r.error_estimate)}
        print(f"β from a solution, {len(ns)} n: median {statistics.median(samples):.2f} s", flush=True)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "softridge.cli", "beta", "--s", "1", "--theta", "120", "--n", "0.25",
                           "--json"], capture_output=True, text=True, check=True)
    cold = time.perf_counter() - t0
    summary = json.loads(proc.stdout.strip().splitlines()[-1])
    print(f"softridge beta cold (process): {cold:.1f} s (β {summary['beta']:.6f})", flush=True)
    scan = sampling_scan(sol)
    print(f"time ∝ (L·P²)^{scan['time_vs_lines_points2_loglog_slope']:.2f}", flush=True)
    out = {"scene": {"s": 1.0, "theta_s": 120.0, "resolution": "default", "dofs": sol.dofs},
           "beta_from_solution": times, "cli_cold_s": cold, "cli_summary": summary, "sampling_scan": scan,
           "machine": machine()}
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "beta.json").write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
