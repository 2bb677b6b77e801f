"""Error against run time: a resolution ladder for h_r and β (n = 0.25) on four scenes.

Run: `.venv/bin/python benchmarks/bench_convergence.py` (part of `make bench`).
Each (scene, level) runs in its own process: a cold solve (JIT included), a warm solve,
then β with the sampling preset of the level. Levels: coarse, default, fine (the
library's presets, 1–3 refinements) and "extra" (4 refinements, finer than fine; the
reference). Errors are against the finest level, and at 179.4° also against linear
theory. Writes benchmarks/results/convergence.json.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
SCENES = [  # (label, s, θ_S, model, I_m, levels)
    ("120°, s = 1", 1.0, 120.0, "neo-hookean", None, 4),
    ("82.8°, s = 100", 100.0, 82.8, "neo-hookean", None, 4),
    ("179.4°, s = 0.01", 0.01, 179.4, "neo-hookean", None, 4),
    ("Gent I_m = 10, 120°, s = 300", 300.0, 120.0, "gent", 10.0, 3),
]
LEVEL_NAMES = {1: "coarse", 2: "default", 3: "fine", 4: "extra"}
N = 0.25


def one_level(s, theta, model, I_m, refinements) -> dict:
    """Runs inside the child process."""
    import softridge
    from softridge.frozen import thaw
    from softridge.resolution import PRESETS, Resolution

    softridge.enable_x64()
    name = LEVEL_NAMES[refinements]
    res = PRESETS.get(name) or Resolution(name, 2, 2.0, 1.5, 16.0, refinements)
    sampling = {"coarse": "coarse", "default": "default"}.get(name, "fine")
    t0 = time.perf_counter()
    sol = softridge.solve_ridge(s, theta, model=model, I_m=I_m, resolution=res)
    cold = time.perf_counter() - t0
    t0 = time.perf_counter()
    sol = softridge.solve_ridge(s, theta, model=model, I_m=I_m, resolution=res)
    warm = time.perf_counter() - t0
    b = softridge.beta(s, theta, N, model=model, I_m=I_m, solution=sol, sampling=sampling)  # JIT of β
    b = softridge.beta(s, theta, N, model=model, I_m=I_m, solution=sol, sampling=sampling)
    return {"level": name, "refinements": refinements, "dofs": sol.dofs, "ridge_height": sol.ridge_height,
            "ridge_height_error_estimate": sol.error_estimate, "tip_angle": sol.tip_angle,
            "cold_s": cold, "warm_s": warm, "newton_iterations": sol.newton_iterations,
            "timings": thaw(sol.timings), "beta": b.beta[0], "beta_error_estimate": b.error_estimate[0],
            "beta_error_parts": thaw(b.error_parts[0]), "beta_time_s": b.wall_time, "beta_linear": b.beta_linear[0]}


def main() -> dict:
    rows = []
    for label, s, theta, model, I_m, levels in SCENES:
        ladder = []
        for ref in range(1, levels + 1):
            cmd = [sys.executable, __file__, "--child", json.dumps([s, theta, model, I_m, ref])]
            out = subprocess.run(cmd, capture_output=True, text=True)
            if out.returncode != 0:
                ladder.append({"level": LEVEL_NAMES[ref], "failed": out.stderr.strip().splitlines()[-1]})
                continue
            ladder.append(json.loads(out.stdout.strip().splitlines()[-1]))
            r = ladder[-1]
            print(f"{label}: {r['level']:8s} {r['dofs']:7d} DOFs  h_r {r['ridge_height']:.9g}  β {r['beta']:.7g}  "
                  f"cold {r['cold_s']:.1f} s  warm {r['warm_s']:.2f} s  β {r['beta_time_s']:.2f} s", flush=True)
        ok = [r for r in ladder if "failed" not in r]
        if not ok:
            raise SystemExit(f"{label}: every level failed; the last: {ladder[-1]['failed']}")
        ref = ok[-1]
        for r in ok[:-1]:
            r["ridge_height_error"] = abs(r["ridge_height"] - ref["ridge_height"]) / abs(ref["ridge_height"])
            r["beta_error"] = abs(r["beta"] - ref["beta"]) / abs(ref["beta"])
        if theta == 179.4:
            for r in ok:
                r["beta_error_vs_linear"] = abs(r["beta"] / r["beta_linear"] - 1.0)
        # observed order: h halves per level, fit log(error) against level over the non-reference levels
        order = {}
        for key in ("ridge_height_error", "beta_error"):
            pts = [(r["refinements"], r[key]) for r in ok[:-1] if r.get(key, 0) > 0]
            if len(pts) >= 2:
                k, e = zip(*pts, strict=True)
                order[key] = -float(_slope(list(k), [math.log2(x) for x in e]))
        rows.append({"label": label, "s": s, "theta_s": theta, "model": model, "I_m": I_m, "ladder": ladder,
                     "observed_order": order})
    out = {"machine": machine(), "n": N, "scenes": rows}
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "convergence.json").write_text(json.dumps(out, indent=1))
    return out


def _slope(x, y):
    mx, my = sum(x) / len(x), sum(y) / len(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y, strict=True)) / sum((a - mx) ** 2 for a in x)


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        print(json.dumps(one_level(*json.loads(sys.argv[2])), default=float))
    else:
        main()
