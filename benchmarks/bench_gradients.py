"""Cost of exact gradients, and the time of a typical fit.

Run: `.venv/bin/python benchmarks/bench_gradients.py [resolution]` (default resolution
"default"). For each scene of the issue's finite-difference table it times, on fresh
scenes (the cache cleared, JIT already warm from a first scene):
  * β alone (static solve + β),
  * value and gradient of β with respect to every parameter (solve + β + adjoint),
and reports the ratio. Then it fits n and I_m to the shipped synthetic data set
(10 thicknesses) from n = 0.5, I_m = 20, each from an empty cache, as `fit_beta` runs by
default (converged on the coarse mesh first, then at the resolution): on one thread (which
compiles the kernels of the fit's meshes), on the default workers (one thread per core), on
one thread again; and on the default workers at the resolution alone (no coarse start).
Writes benchmarks/results/gradients.json.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
SCENES = [(1.0, 120.0, 0.25, None), (100.0, 82.8, 0.5, None), (300.0, 120.0, 0.25, 10.0)]


def main(resolution: str = "default") -> dict:
    import jax

    import softridge
    softridge.enable_x64()
    rows = []
    for s, theta, n, I_m in SCENES:
        extra = (I_m,) if I_m is not None else ()
        argnums = tuple(range(3 + len(extra)))
        # warm the JIT caches on a neighbouring scene
        jax.value_and_grad(softridge.beta_value, argnums=argnums)(s * 1.02, theta, n, *extra, resolution=resolution)
        softridge.default_cache().clear()
        t0 = time.perf_counter()
        value = float(softridge.beta_value(s * 1.01, theta, n, *extra, resolution=resolution))
        t_value = time.perf_counter() - t0
        softridge.default_cache().clear()
        t0 = time.perf_counter()
        v2, grads = jax.value_and_grad(softridge.beta_value, argnums=argnums)(s * 1.01, theta, n, *extra,
                                                                               resolution=resolution)
        t_grad = time.perf_counter() - t0
        rows.append({"s": s * 1.01, "theta_s": theta, "n": n, "I_m": I_m, "beta": value,
                     "gradient": [float(g) for g in grads], "time_value_s": t_value, "time_value_and_grad_s": t_grad,
                     "ratio": t_grad / t_value, "same_value": abs(float(v2) - value) <= 1e-12 * abs(value)})
        print(f"s={s * 1.01:g} θ={theta:g} n={n:g} I_m={I_m}: β {t_value:.2f} s, value+grad {t_grad:.2f} s, "
              f"ratio {t_grad / t_value:.2f}", flush=True)

    data = softridge.load_beta_data(HERE.parent / "examples" / "data" / "synthetic_beta_gent.csv")
    runs = []
    # the fit as it runs by default (started on the coarse mesh), then at `resolution` alone
    for workers, start in ((1, "coarse"), (None, "coarse"), (1, "coarse"), (None, None)):
        softridge.default_cache().clear()
        t0 = time.perf_counter()
        fit = softridge.fit_beta(data, fit=("n", "I_m"), n=0.5, I_m=20.0, resolution=resolution, workers=workers,
                                 start_resolution=start)
        runs.append((fit, time.perf_counter() - t0))
        first = (f"; started from the {fit.start.resolution} fit ({fit.start.evaluations} evaluations, "
                 f"{fit.start.wall_time:.1f} s)" if fit.start is not None else "")
        print(f"fit of {len(data)} points, workers={workers}: n = {fit.estimates['n']:.4f} ± "
              f"{fit.standard_errors['n']:.4f}, I_m = {fit.estimates['I_m']:.3f} ± {fit.standard_errors['I_m']:.3f} "
              f"(true 0.3, 10); {fit.evaluations} evaluations, {fit.cold_solves} cold + {fit.warm_solves} warm "
              f"solves, {runs[-1][1]:.1f} s{first}", flush=True)
    (_, t_first), (fit, t_fit), (one, t_one), (alone, t_alone) = runs

    def rel(a, b):
        return max(abs(a.estimates[k] / b.estimates[k] - 1.0) for k in ("n", "I_m"))

    fit_row = fit.summary() | {"wall_time_s": t_fit, "points": len(data), "true": {"n": 0.3, "I_m": 10.0},
                               "workers": os.cpu_count() or 1, "wall_time_one_thread_s": t_one,
                               "wall_time_first_fit_one_thread_s": t_first,
                               "max_rel_difference_to_one_thread": rel(fit, one),
                               "without_start": {"wall_time_s": t_alone, "evaluations": alone.evaluations,
                                                 "cold_solves": alone.cold_solves, "warm_solves": alone.warm_solves,
                                                 "max_rel_difference": rel(fit, alone)}}
    out = {"resolution": resolution, "machine": machine(), "gradients": rows, "fit": fit_row}
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "gradients.json").write_text(json.dumps(out, indent=1, default=float))
    return out


if __name__ == "__main__":
    main(*(sys.argv[1:2]))
