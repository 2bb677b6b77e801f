"""`softridge figures`: every figure of the paper from a fresh process (issue 18).

Run: `make bench` (or `.venv/bin/python benchmarks/bench_figures.py [--full]`). Writes
benchmarks/results/figures.json.

Each run is the command line in a fresh process, into an empty output folder (so every scene
is solved again: the folder holds the cache of solves), in two states of JAX's persistent
compilation cache: empty (the first process on a fresh machine) and filled by that first run
(every later process). `--quick` always; `--full` adds the full set on the filled cache (about
5 to 10 minutes on this machine, so not part of `make bench`). Each run has its figures side by
side on the command's default processes (one per core). The per-figure seconds are those the command writes
to its summary; with several processes they add up to more than the wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
GOALS_S = {"quick": 45.0, "full": 300.0}  # issue 18


def run_figures(out: Path, cache: Path, quick: bool) -> dict:
    """One `softridge figures` process; its wall time and the per-figure summary it wrote."""
    env = dict(os.environ, SOFTRIDGE_COMPILATION_CACHE=str(cache), MPLBACKEND="Agg")
    env.pop("SOFTRIDGE_QUICK", None)
    cmd = [sys.executable, "-m", "softridge.cli", "figures", "--out", str(out)] + (["--quick"] if quick else [])
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"softridge figures failed:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
    summary = json.loads((out / "figures.json").read_text())
    return {"wall_s": wall, "total_seconds": summary["total_seconds"], "workers": summary["workers"],
            "figures": {r["name"]: r.get("seconds") for r in summary["figures"]}}


def main(full: bool = False) -> dict:
    work = Path(tempfile.mkdtemp(prefix="softridge-figures-"))
    cache = work / "jax-cache"
    runs = {}
    try:
        runs["quick, empty compilation cache"] = run_figures(work / "quick-1", cache, quick=True)
        runs["quick, filled compilation cache"] = run_figures(work / "quick-2", cache, quick=True)
        if full:
            runs["full, filled compilation cache"] = run_figures(work / "full", cache, quick=False)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for name, r in runs.items():
        goal = GOALS_S["quick" if name.startswith("quick") else "full"]
        print(f"{name}: {r['wall_s']:.1f} s (goal ≤ {goal:g} s)", flush=True)
    result = {"machine": machine(), "goals_s": GOALS_S, "runs": runs}
    previous = HERE / "results" / "figures.json"
    if not full and previous.exists():  # a quick run keeps the last full one
        old = json.loads(previous.read_text())["runs"]
        result["runs"] |= {k: v for k, v in old.items() if k.startswith("full")}
    previous.write_text(json.dumps(result, indent=1) + "\n")
    return result


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--full", action="store_true", help="the full set as well (5 to 10 minutes)")
    main(p.parse_args().full)
