"""Time of β: from an existing RidgeSolution (warm), and `softridge beta` cold in a fresh process.

Run: `.venv/bin/python benchmarks/bench_beta.py`. Scene θ_S = 120°, s = 1, default
resolution. Writes benchmarks/results/beta.json and prints a summary.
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
    out = {"scene": {"s": 1.0, "theta_s": 120.0, "resolution": "default", "dofs": sol.dofs},
           "beta_from_solution": times, "cli_cold_s": cold, "cli_summary": summary, "machine": machine()}
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "beta.json").write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
