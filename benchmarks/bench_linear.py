"""Linear-theory β̂ (eq. beta_lin): softridge (vectorised, jitted) vs scipy.integrate.quad point by point.

Run: `.venv/bin/python benchmarks/bench_linear.py`. 1000 log-spaced s ∈ [1e-3, 1e4],
n = 0.25, γ/γ_s = 1. Writes benchmarks/results/linear.json and prints a summary.
"""

from __future__ import annotations

import json
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
N_S, N_EXP, REPEATS = 1000, 0.25, 5


def kernel_np(Q):
    """K(Q) in numpy, same overflow/cancellation-free form as softridge.linear.kernel."""
    if Q < 0.5:
        q = 2.0 * Q
        num = sum(q ** (2 * k + 1) / math.factorial(2 * k + 1) for k in range(1, 12))
        return num / (math.cosh(q) + 0.5 * q * q + 1.0) / q
    e2 = math.exp(-2.0 * Q)
    return (1.0 - 4.0 * Q * e2 - e2 * e2) / (1.0 + (4.0 * Q * Q + 2.0) * e2 + e2 * e2) / (2.0 * Q)


def beta_hat_quad(s, n):
    """β̂ by adaptive quadrature of the same integrand, split at the scales 1 and 1/s."""
    from scipy.integrate import quad

    def f(Q):
        K = kernel_np(Q)
        return K * Q ** (n + 1) / (1.0 + s * Q * Q * K) ** 2

    q1 = max(2.0, 10.0 / s)
    total = sum(quad(f, a, b, limit=200, epsabs=0.0, epsrel=1e-12)[0] for a, b in ((0.0, 1.0), (1.0, q1), (q1, np.inf)))
    return s ** (1 + n) * math.sin(0.5 * math.pi * n) / math.pi * total




def main():
    import softridge

    softridge.enable_x64()
    import jax.numpy as jnp

    from softridge import linear

    s = np.logspace(-3, 4, N_S)
    s_j = jnp.asarray(s)
    t0 = time.perf_counter()
    b = linear.beta_hat(s_j, N_EXP, 1.0).block_until_ready()  # first call: trace + compile
    first = time.perf_counter() - t0
    warm = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        b = linear.beta_hat(s_j, N_EXP, 1.0).block_until_ready()
        warm.append(time.perf_counter() - t0)
    b = np.asarray(b)

    t0 = time.perf_counter()
    ref = np.array([beta_hat_quad(si, N_EXP) for si in s])
    t_quad = time.perf_counter() - t0

    rel = np.abs(b / ref - 1.0)
    warm_med = statistics.median(warm)
    results = {
        "machine": machine(),
        "case": {"n_s": N_S, "s_range": [1e-3, 1e4], "n": N_EXP, "gamma_ratio": 1.0},
        "softridge": {"first_call_s": first, "warm_median_s": warm_med, "warm_runs_s": warm},
        "scipy_quad": {"total_s": t_quad, "epsrel": 1e-12, "limit": 200, "splits": "0, 1, max(2, 10/s), inf"},
        "speedup_quad_over_warm": t_quad / warm_med,
        "speedup_quad_over_first": t_quad / first,
        "max_rel_disagreement": float(rel.max()),
        "s_at_max_disagreement": float(s[rel.argmax()]),
        "beta_hat_inf": float(linear.beta_hat_inf(N_EXP, 1.0)),
        "beta_hat_range": [float(b.min()), float(b.max())],
    }
    out = HERE / "results" / "linear.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(results, indent=1))
    m = results["machine"]
    print(f"β̂ at {N_S} s-values, n = {N_EXP} ({m['cpu']}, {m['cores']} cores, jax {m['jax']}, scipy {m['scipy']})")
    print(f"  softridge: first call {first * 1e3:.1f} ms, warm median {warm_med * 1e3:.2f} ms")
    print(f"  scipy quad: {t_quad:.2f} s  → ratio {t_quad / warm_med:.0f}× (warm), {t_quad / first:.0f}× (first call)")
    print(f"  max relative disagreement {rel.max():.2e} (at s = {s[rel.argmax()]:.3g})")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
