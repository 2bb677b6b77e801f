"""The sweep of issue 8: β(s) at θ_S = 120° for n ∈ {0.1, 0.25, 0.5, 0.75}, 25 values of s.

Run: `.venv/bin/python benchmarks/bench_sweep.py [resolution] [count]` (defaults "default", 25).
Times, each in a fresh Python process (so every run pays its own JIT compilation, as a
user's would):
  * cold, one process (empty cache): 25 static solves, each started from its neighbour;
  * cached: the same call again (everything from the cache);
  * a new n (0.6) on the cached solutions: β only, no static solve;
  * cold with 2 worker processes (empty cache).
"cores_busy_in_process" = CPU time / wall time of the sweeping process itself: above 1 when
JAX's own threads already share the work (then extra worker processes gain less).
Writes benchmarks/results/sweep.json (times, counts, the β curve, the machine).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
NS = [0.1, 0.25, 0.5, 0.75]

_RUN = """
import json, sys, time
import numpy as np, softridge
softridge.enable_x64()
t0, c0 = time.perf_counter(), time.process_time()
ds = softridge.sweep(np.geomspace(1e-2, 1e3, {count}), 120.0, n={ns}, resolution="{resolution}",
                     cache_dir=sys.argv[1], workers={workers}, progress=False)
wall = time.perf_counter() - t0
cpu = time.process_time() - c0  # all threads of this process (workers excluded)
print(json.dumps({{"wall_s": wall, "cores_busy_in_process": cpu / wall,
                  "attrs": {{k: (v.item() if hasattr(v, "item") else v) for k, v in ds.attrs.items()}},
                  "s": ds.s.values.tolist(), "beta": ds.beta.sel(theta_s=120.0).values.tolist(),
                  "beta_error": ds.beta_error.sel(theta_s=120.0).values.tolist()
}}))
"""


def _run(cache: Path, workers: int, ns, resolution: str, count: int) -> dict:
    code = _RUN.format(count=count, ns=ns, resolution=resolution, workers=workers)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code, str(cache)], capture_output=True, text=True, check=True)
    record = json.loads(out.stdout.strip().splitlines()[-1])
    record["process_wall_s"] = time.perf_counter() - t0  # including Python start-up and imports
    return record


def main(resolution: str = "default", count: int = 25) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        one, two = Path(tmp) / "one", Path(tmp) / "two"
        cold = _run(one, 1, NS, resolution, count)
        cached = _run(one, 1, NS, resolution, count)
        new_n = _run(one, 1, [0.6], resolution, count)
        parallel = _run(two, 2, NS, resolution, count)
        cache_mb = sum(f.stat().st_size for f in one.iterdir()) / 1e6
    runs = {"cold_1_worker": cold, "cached": cached, "new_n_on_cached_solutions": new_n, "cold_2_workers": parallel}
    summary = {name: {"wall_s": r["wall_s"], "process_wall_s": r["process_wall_s"], "solved": r["attrs"]["solved"],
                      "from_cache": r["attrs"]["from_cache"], "warm_starts": r["attrs"]["warm_starts"],
                      "workers": r["attrs"]["workers"], "cores_busy_in_process": r["cores_busy_in_process"]}
               for name, r in runs.items()}
    result = {
        "resolution": resolution,
        "theta_s": 120.0,
        "n": NS,
        "s": cold["s"],
        "beta": cold["beta"],
        "beta_error": cold["beta_error"],
        "runs": summary,
        "speedup_2_workers": cold["wall_s"] / parallel["wall_s"],
        "cache_size_MB": cache_mb,
        "machine": machine(),
    }
    out = HERE / "results" / "sweep.json"
    out.write_text(json.dumps(result, indent=1))
    for name, r in summary.items():
        print(f"{name:28s} {r['wall_s']:8.1f} s  solved {r['solved']:3d}  from cache {r['from_cache']:3d}  "
              f"warm starts {r['warm_starts']:3d}  workers {r['workers']}")
    print(f"2 workers: {result['speedup_2_workers']:.2f}× faster; cache {cache_mb:.1f} MB; wrote {out}")
    return result


if __name__ == "__main__":
    main(*(sys.argv[1:2] or ["default"]), *([int(sys.argv[2])] if len(sys.argv) > 2 else []))
