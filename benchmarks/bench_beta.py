"""Time of β: from an existing RidgeSolution (warm), `softridge beta` cold in a fresh
process, and the cost of the travelling-wave integral against its sampling, old and new.

Run: `.venv/bin/python benchmarks/bench_beta.py` (``--quick``: fewer repeats and points).
Scene θ_S = 120°, s = 1, default resolution. Two methods of the line integral of eq. (29)
(beta_num), `softridge.kernel.PowerLaw.method`:

* "exact" (old): product integration, the pair weights of (X̃ − X)^{−n} on every pair of
  intervals of a line, O(L·P²) for L lines of P points, per n;
* "expsum" (new, default): the kernel as a sum of exponentials, a recursion along each
  line, O(L·P·K) with K ≈ 60–90 terms shared by every n.

Measured, each as the median of REPEATS runs, old and new alternating in one process (the
ratio new/old is formed per pair of runs, then its median taken):

* ``cost_vs_points``: one β evaluation (one field, one n) against points per half line at
  8 lines per octave, both methods; a log–log plot results/beta_cost.png;
* ``beta_with_estimate``: β with its error estimate as `softridge.beta` forms it (the
  solution and its coarser level on the same lines, β on the half sampling), for one n and
  four n: old (exact, one call per n), new (expsum, one call per n: what beta.py does
  today) and new with all n in one call (what beta.py can do: PowerLaw(jnp.asarray(ns)));
* ``compile_s``: the XLA compilations of a first `beta_with_estimate` (the kernels of F on
  the lines, per mesh, and of β from F), per method, in a fresh process each (the
  in-process cache would hide it);
* ``beta_from_solution``: `softridge.beta(…, solution=sol)` itself (as the library is);
* ``sampling_scan``: β and its warm time (new method) per lines per octave × points, and
  its difference from the densest sampling; ``cli_cold_s``: `softridge beta` in a fresh
  process (``cli_cold``: new and old method alternating).

Writes benchmarks/results/beta.json and results/beta_cost.png and prints a summary.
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
REPEATS = 5
LINES_PER_OCTAVE = (2, 4, 6, 8)
POINTS = (60, 100, 160, 240, 360)
COST_POINTS = (30, 60, 100, 160, 240, 360)  # points per half line of the cost scan (8 lines/octave)
FOUR_N = (0.1, 0.25, 0.5, 0.75)


def _median_time(f, repeats=REPEATS) -> float:
    f()  # compile for this shape
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def _paired(fs: dict, repeats=REPEATS) -> dict:
    """Warm times of several callables, run alternately (one of each per round) after one
    warm-up call each; medians and the median of the per-round ratios to the first."""
    for f in fs.values():
        f()
    samples = {k: [] for k in fs}
    for _ in range(repeats):
        for k, f in fs.items():
            t0 = time.perf_counter()
            f()
            samples[k].append(time.perf_counter() - t0)
    first = next(iter(fs))
    out = {k: {"median_s": statistics.median(v), "samples_s": v} for k, v in samples.items()}
    for k in fs:
        if k != first:
            out[k][f"ratio_to_{first}"] = statistics.median(a / b for a, b in zip(samples[k], samples[first],
                                                                                   strict=True))
    return out


def _block(x):
    import jax

    return jax.block_until_ready(x)


def cost_vs_points(sol, n: float = 0.25, points=COST_POINTS, repeats=REPEATS) -> dict:
    """One β evaluation (one field, one n) against points per half line, old and new."""
    import numpy as np

    from softridge.dissipation import Sampling, beta_from_displacement, line_sampling
    from softridge.kernel import PowerLaw

    g = sol.scene.gamma_ratio
    rows = []
    for P in points:
        ls = line_sampling(sol, Sampling(8, P))
        fs = {m: (lambda m=m, ls=ls: float(beta_from_displacement(sol.displacement, ls, sol.s, g, PowerLaw(n, m))))
              for m in ("exact", "expsum")}
        t = _paired(fs, repeats)
        b = {m: f() for m, f in fs.items()}
        rows.append({"points": P, "lines": int(ls.X.shape[0]), "intervals_per_line": 2 * P,
                     "exact_s": t["exact"]["median_s"], "expsum_s": t["expsum"]["median_s"],
                     "ratio_expsum_to_exact": t["expsum"]["ratio_to_exact"],
                     "beta_exact": b["exact"], "beta_expsum": b["expsum"],
                     "relative_difference": abs(b["expsum"] / b["exact"] - 1.0)})
        print(f"  cost, {P} points ({ls.X.shape[0]} lines): exact {rows[-1]['exact_s'] * 1e3:.0f} ms, expsum "
              f"{rows[-1]['expsum_s'] * 1e3:.1f} ms (ratio {rows[-1]['ratio_expsum_to_exact']:.3f}), "
              f"|Δβ|/β {rows[-1]['relative_difference']:.1e}", flush=True)
    P = np.array([r["points"] for r in rows], float)
    big = P >= 100  # the asymptotic slope, past the fixed costs
    slopes = {m: float(np.polyfit(np.log(P[big]), np.log(np.array([r[f"{m}_s"] for r in rows])[big]), 1)[0])
              for m in ("exact", "expsum")}
    return {"n": n, "lines_per_octave": 8, "rows": rows, "loglog_slope_vs_points": slopes,
            "note": "slopes fitted for P ≥ 100; expected 2 (exact) and 1 (expsum)"}


def plot_cost(cost: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    rows = cost["rows"]
    P = [r["points"] for r in rows]
    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    for m, style, label in (("exact", "o-", "exact pair weights (old)"), ("expsum", "s-", "exponential sum (new)")):
        ax.loglog(P, [r[f"{m}_s"] for r in rows], style,
                  label=f"{label}, slope {cost['loglog_slope_vs_points'][m]:.2f}")
    ax.set_xticks(P, [str(p) for p in P])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("points per half line")
    ax.set_ylabel("one β evaluation, warm [s]")
    ax.set_title(f"β, s = 1, θ_S = 120°, n = {cost['n']}, 8 lines/octave", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def _estimate_inputs(sol, cache=None):
    """The lines, coarser-level field and half sampling of `softridge.beta` (beta.py)."""
    from softridge.dissipation import line_sampling, resample, sampling_for
    from softridge.mesh import coarsen
    from softridge.solver_cache import resolve_cache

    cache = resolve_cache(cache)
    smp = sampling_for(sol.resolution)
    ls = line_sampling(sol, smp, cache=cache)
    ls_coarse = line_sampling(sol, smp.halved(), cache=cache)
    coarse_mesh = cache.get("coarse_mesh", sol.mesh, lambda: coarsen(sol.mesh))
    fields = (sol.displacement, sol.previous_displacement[: coarse_mesh.n_nodes])
    return fields, (ls, resample(ls, coarse_mesh, cache)), ls_coarse


def beta_with_estimate(sol, ns, method: str, one_call: bool, inputs):
    """β and its mesh and sampling error parts as beta.py forms them, per n or in one call."""
    import jax.numpy as jnp
    import numpy as np

    from softridge.dissipation import beta_from_displacement, beta_parts_on_meshes
    from softridge.kernel import PowerLaw

    fields, samplings, ls_coarse = inputs
    g = sol.scene.gamma_ratio
    kernels = [PowerLaw(jnp.asarray(ns), method)] if one_call else [PowerLaw(n, method) for n in ns]
    out = []
    for k in kernels:
        bs, tips = (np.asarray(x) for x in beta_parts_on_meshes(fields, samplings, sol.s, g, k)[:2])
        half = np.asarray(beta_from_displacement(sol.displacement, ls_coarse, sol.s, g, k))
        out.append(np.stack([bs[0], np.abs(bs[0] - half), np.abs(bs[0] - bs[1]), tips[0]], axis=-1).reshape(-1, 4))
    return np.concatenate(out)  # (n, 4): β, sampling, mesh, tip


_COMPILE_SNIPPET = """
import json, sys
from jax._src import monitoring
import softridge
sys.path.insert(0, {here!r})
from bench_beta import _estimate_inputs, beta_with_estimate
softridge.enable_x64()
sol = softridge.RidgeSolution.load({path!r})
inputs = _estimate_inputs(sol)
seconds = []
def on_duration(event, duration, **kw):
    if event == "/jax/core/compile/backend_compile_duration":
        seconds.append(duration)
monitoring.register_event_duration_secs_listener(on_duration)
beta_with_estimate(sol, {ns!r}, {method!r}, {many!r}, inputs)
print(json.dumps(sum(seconds)))
"""


def compile_times(sol, ns=FOUR_N) -> dict:
    """Seconds of XLA compilation of a first `beta_with_estimate`, each method and n count
    in a fresh process (no in-memory or persistent cache)."""
    import os
    import tempfile

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = str(sol.save(Path(tmp) / "sol.npz"))
        env = {k: v for k, v in os.environ.items() if not k.startswith("JAX_COMPILATION_CACHE")}
        env["JAX_ENABLE_COMPILATION_CACHE"] = "false"
        for method in ("exact", "expsum"):
            for many in (False, True):
                code = _COMPILE_SNIPPET.format(here=str(HERE), path=path, ns=tuple(ns) if many else tuple(ns[:1]),
                                               many=many, method=method)
                proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                                      env=env)
                label = f"{method}, {len(ns)} n one call" if many else f"{method}, 1 n"
                out[label] = json.loads(proc.stdout.strip().splitlines()[-1])
                print(f"  compile {label}: {out[label]:.2f} s", flush=True)
    return out


def sampling_scan(sol, n: float = 0.25, lines=LINES_PER_OCTAVE, points=POINTS) -> dict:
    """β and its warm time (default method) for each (lines per octave, points)."""
    import numpy as np

    from softridge.dissipation import Sampling, beta_from_displacement, line_sampling

    g = sol.scene.gamma_ratio
    rows = []
    for m in lines:
        for P in points:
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
    times = np.array([r["time_s"] for r in rows])
    slope2 = float(np.polyfit(np.log([r["lines"] * r["points"] ** 2 for r in rows]), np.log(times), 1)[0])
    slope1 = float(np.polyfit(np.log([r["lines"] * r["points"] for r in rows]), np.log(times), 1)[0])
    return {"n": n, "method": "expsum", "rows": rows, "time_vs_lines_points2_loglog_slope": slope2,
            "time_vs_lines_points_loglog_slope": slope1}


_CLI_OLD = ("import functools, importlib, sys; from softridge.kernel import PowerLaw; "  # the module, not the function
            "importlib.import_module('softridge.beta').PowerLaw = functools.partial(PowerLaw, method='exact'); "
            "from softridge.cli import main; raise SystemExit(main(sys.argv[1:]))")


def cli_cold(repeats=2) -> dict:
    """`softridge beta --s 1 --theta 120 --n 0.25` in fresh processes, new and old method
    alternating (old: beta.py's PowerLaw patched to method="exact")."""
    args = ["beta", "--s", "1", "--theta", "120", "--n", "0.25", "--json"]
    cmds = {"expsum": [sys.executable, "-m", "softridge.cli", *args], "exact": [sys.executable, "-c", _CLI_OLD, *args]}
    samples = {k: [] for k in cmds}
    summaries = {}
    for _ in range(repeats):
        for k, cmd in cmds.items():
            t0 = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
            samples[k].append(time.perf_counter() - t0)
            summaries[k] = json.loads(proc.stdout.strip().splitlines()[-1])
    out = {k: {"median_s": statistics.median(v), "samples_s": v, "beta": summaries[k]["beta"],
               "beta_time_s": summaries[k]["beta_time_s"]} for k, v in samples.items()}
    out["ratio_expsum_to_exact"] = statistics.median(a / b for a, b in zip(samples["expsum"], samples["exact"],
                                                                          strict=True))
    out["summary"] = summaries["expsum"]
    print(f"softridge beta cold (process): expsum {out['expsum']['median_s']:.1f} s, exact "
          f"{out['exact']['median_s']:.1f} s (β {out['expsum']['beta']:.9f} / {out['exact']['beta']:.9f})", flush=True)
    return out


def main(quick: bool = False) -> dict:
    import numpy as np

    import softridge

    softridge.enable_x64()
    repeats = 3 if quick else REPEATS
    sol = softridge.solve_ridge(1.0, 120.0)
    t0 = time.perf_counter()
    softridge.beta(1.0, 120.0, 0.25, solution=sol)  # JIT warm-up
    first_call = time.perf_counter() - t0
    times = {}
    for ns in ((0.25,), FOUR_N):
        samples = []
        for _ in range(repeats):
            r = softridge.beta(1.0, 120.0, ns, solution=sol)
            samples.append(r.wall_time)
        times[f"{len(ns)} n"] = {"median_s": statistics.median(samples), "samples_s": samples, "beta": list(r.beta),
                                 "error_estimate": list(r.error_estimate)}
        print(f"softridge.beta from a solution, {len(ns)} n: median {statistics.median(samples):.3f} s", flush=True)

    compile_s = compile_times(sol)
    inputs = _estimate_inputs(sol)
    estimate = {}
    for ns in ((0.25,), FOUR_N):
        fs = {"exact": lambda ns=ns: beta_with_estimate(sol, ns, "exact", False, inputs),
              "expsum": lambda ns=ns: beta_with_estimate(sol, ns, "expsum", False, inputs),
              "expsum one call": lambda ns=ns: beta_with_estimate(sol, ns, "expsum", True, inputs)}
        t = _paired(fs, repeats)
        values = {k: f() for k, f in fs.items()}
        for k in fs:
            t[k]["beta"] = values[k][:, 0].tolist()
            t[k]["error_parts"] = {"sampling": values[k][:, 1].tolist(), "mesh": values[k][:, 2].tolist(),
                                   "tip": values[k][:, 3].tolist()}
        t["relative_difference_expsum_exact"] = np.abs(values["expsum"][:, 0] / values["exact"][:, 0] - 1).tolist()
        t["n"] = list(ns)
        estimate[f"{len(ns)} n"] = t
        print(f"β with its error estimate, {len(ns)} n: exact {t['exact']['median_s']:.3f} s, expsum "
              f"{t['expsum']['median_s']:.3f} s (ratio {t['expsum']['ratio_to_exact']:.4f}), expsum one call "
              f"{t['expsum one call']['median_s']:.3f} s (ratio {t['expsum one call']['ratio_to_exact']:.4f}); "
              f"|Δβ|/β ≤ {max(t['relative_difference_expsum_exact']):.1e}", flush=True)

    cost = cost_vs_points(sol, points=COST_POINTS[:4] if quick else COST_POINTS, repeats=repeats)
    (HERE / "results").mkdir(exist_ok=True)
    plot_cost(cost, HERE / "results" / "beta_cost.png")
    print(f"time ∝ P^{cost['loglog_slope_vs_points']['exact']:.2f} (exact), "
          f"P^{cost['loglog_slope_vs_points']['expsum']:.2f} (expsum)", flush=True)

    cli = cli_cold(repeats=1 if quick else 2)
    cold, summary = cli["expsum"]["median_s"], cli["summary"]
    scan = sampling_scan(sol, lines=(2, 8) if quick else LINES_PER_OCTAVE, points=(60, 240) if quick else POINTS)
    print(f"time ∝ (L·P)^{scan['time_vs_lines_points_loglog_slope']:.2f}", flush=True)
    out = {"scene": {"s": 1.0, "theta_s": 120.0, "resolution": "default", "dofs": sol.dofs},
           "beta_from_solution": times, "beta_first_call_s": first_call, "beta_with_estimate": estimate,
           "compile_s": compile_s, "cost_vs_points": cost, "cli_cold_s": cold, "cli_summary": summary,
           "cli_cold": cli,
           "sampling_scan": scan, "quick": quick, "machine": machine()}
    (HERE / "results" / "beta.json").write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:])
