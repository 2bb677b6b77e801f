"""A cold solve, taken apart: import, XLA compilations (count and seconds), solve — with JAX's
persistent compilation cache off, on an empty cache (the first process on a fresh machine) and
on the cache the previous process filled (every later process).

Run: `make bench` (or `.venv/bin/python benchmarks/bench_cold.py [--repeats R]`). Writes
benchmarks/results/cold.json. Every number comes from a fresh Python process; the wall time of
the command line `softridge ridge --s 1 --theta 120` is measured beside it, in the same states
of the cache.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
SCENE = (1.0, 120.0)

# One fresh process: the split of a cold solve. JAX's monitoring events count the XLA
# compilations (backend_compile_duration, one per compiled executable) and the hits of the
# persistent cache.
_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
import jax
from jax._src import monitoring
import softridge
import softridge.ridge  # the names of the package load lazily: import what the solve needs
t_import = time.perf_counter() - t0
counts = {"compiles": 0, "compile_s": 0.0, "cache_hits": 0}
def on_duration(event, duration, **kw):
    if event == "/jax/core/compile/backend_compile_duration":
        counts["compiles"] += 1
        counts["compile_s"] += duration
def on_event(event, **kw):
    if event == "/jax/compilation_cache/cache_hits":
        counts["cache_hits"] += 1
monitoring.register_event_duration_secs_listener(on_duration)
monitoring.register_event_listener(on_event)
softridge.enable_x64()
cache = sys.argv[1]
if cache != "off":
    softridge.enable_compilation_cache(cache)
t1 = time.perf_counter()
sol = softridge.solve_ridge(float(sys.argv[2]), float(sys.argv[3]))
t_solve = time.perf_counter() - t1
print(json.dumps(counts | {"import_s": t_import, "solve_s": t_solve, "ridge_height": sol.ridge_height,
                           "error_estimate": sol.error_estimate, "dofs": sol.dofs}))
"""


def child(cache: str) -> dict:
    env = dict(os.environ, SOFTRIDGE_COMPILATION_CACHE="off" if cache == "off" else cache)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", _CHILD, cache, *map(str, SCENE)], capture_output=True, text=True,
                         check=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1]) | {"process_s": time.perf_counter() - t0}


def cli(cache: str) -> float:
    env = dict(os.environ, SOFTRIDGE_COMPILATION_CACHE=cache)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "softridge.cli", "ridge", "--s", str(SCENE[0]), "--theta", str(SCENE[1])],
                   capture_output=True, text=True, check=True, env=env)
    return time.perf_counter() - t0


def main(repeats: int = 3) -> dict:
    rows = {"off": [], "empty cache": [], "filled cache": []}
    cli_s = {"empty cache": [], "filled cache": [], "off": []}
    for _ in range(repeats):
        d = tempfile.mkdtemp(prefix="softridge-jax-cache-")
        try:
            rows["off"].append(child("off"))
            rows["empty cache"].append(child(d))
            rows["filled cache"].append(child(d))
        finally:
            shutil.rmtree(d, ignore_errors=True)
        d = tempfile.mkdtemp(prefix="softridge-jax-cache-")
        try:
            cli_s["off"].append(cli("off"))
            cli_s["empty cache"].append(cli(d))
            cli_s["filled cache"].append(cli(d))
        finally:
            shutil.rmtree(d, ignore_errors=True)
    summary = {}
    for state, runs in rows.items():
        med = {k: statistics.median(r[k] for r in runs) for k in ("import_s", "solve_s", "compile_s", "process_s")}
        summary[state] = med | {"compiles": runs[0]["compiles"], "cache_hits": runs[0]["cache_hits"],
                                "cli_median_s": statistics.median(cli_s[state]), "cli_runs_s": cli_s[state],
                                "ridge_height": runs[0]["ridge_height"], "error_estimate": runs[0]["error_estimate"]}
        print(f"{state:13s} import {med['import_s']:.2f} s, {runs[0]['compiles']:3d} compilations "
              f"({med['compile_s']:.2f} s), {runs[0]['cache_hits']:3d} cache hits, solve {med['solve_s']:.2f} s; "
              f"CLI {summary[state]['cli_median_s']:.2f} s", flush=True)
    results = {"machine": machine(), "scene": {"s": SCENE[0], "theta_s": SCENE[1], "resolution": "default"},
               "repeats": repeats, "summary": summary, "runs": rows}
    out = HERE / "results" / "cold.json"
    out.write_text(json.dumps(results, indent=1))
    print(f"wrote {out}")
    return results


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    main(p.parse_args().repeats)
