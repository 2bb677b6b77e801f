"""Static ridge timings: cold (JIT included) and warm, with the per-phase split.

Run: `make bench` (or `.venv/bin/python benchmarks/bench_ridge.py`). Writes
benchmarks/results/ridge.json and prints a summary. Targets (issue 2): default
resolution at (θ_S = 120°, s = 1) ≤ 10 s cold, ≤ 3 s warm on the 2-core CI machine.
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
SCENES = [(1.0, 120.0, "neo-hookean", None), (100.0, 82.8, "neo-hookean", None), (0.01, 179.4, "neo-hookean", None),
          (316.0, 120.0, "gent", 10.0)]


def cold_run(s, theta, resolution):
    cmd = [sys.executable, "-m", "softridge.cli", "ridge", "--s", str(s), "--theta", str(theta),
           "--resolution", resolution, "--json"]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return time.perf_counter() - t0, json.loads(out.strip().splitlines()[-1])




def main(repeats: int = 5):
    import softridge

    softridge.enable_x64()
    results = {"machine": machine(), "scenes": []}
    for s, theta, model, I_m in SCENES:
        for resolution in ("coarse", "default", "fine"):
            if resolution == "fine" and (s, theta) != (1.0, 120.0):
                continue
            row = {"s": s, "theta_s": theta, "model": model, "I_m": I_m, "resolution": resolution}
            if (s, theta) == (1.0, 120.0):
                row["cold_process_s"], _ = cold_run(s, theta, resolution)
            walls = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                sol = softridge.solve_ridge(s, theta, model=model, I_m=I_m, resolution=resolution)
                walls.append(time.perf_counter() - t0)
            summary = sol.summary()
            row |= {"warm_median_s": statistics.median(walls), "warm_runs_s": walls,
                    "ridge_height": sol.ridge_height, "error_estimate": sol.error_estimate,
                    "tip_angle_deg": sol.tip_angle, "dofs": sol.dofs, "level_dofs": list(sol.level_dofs),
                    "newton_iterations": sol.newton_iterations, "timings_s": summary["timings_s"]}
            results["scenes"].append(row)
            print(f"s={s:g} θ={theta:g} {model} {resolution:8s} dofs={sol.dofs:6d} it={sol.newton_iterations:3d} "
                  f"warm={row['warm_median_s']:.2f}s cold={row.get('cold_process_s', float('nan')):.2f}s "
                  f"h_r={sol.ridge_height:.8g} ±{sol.error_estimate:.1e}", flush=True)
    out = HERE / "results" / "ridge.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(results, indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
