"""Does β's error estimate cover what a finer tip changes? (issues 18, 20; README "What to expect")

Run: `.venv/bin/python benchmarks/bench_tip_coverage.py [--quick]`.
Every preset shares its final tip element (`resolution.tip_element_size`), so the
resolution ladder cannot see the tip's share of β's error, which grows as n → 1 (the
field above the first sample line comes from the tip law, eq. (34)). For each scene, β
at the default preset and with the tip alone TIP_FACTOR× finer
(`dataclasses.replace(PRESETS["default"], tip_fraction=…)`, default sampling), for
n ∈ NS: the move |β_fine tip − β| against the default's error estimate, both relative.
Writes benchmarks/results/tip_coverage.json and prints the table.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
NS = (0.5, 0.75, 0.9, 0.99)
TIP_FACTOR = 8
SCENES = ((0.01, 120.0), (0.1, 150.0), (1.0, 120.0), (10.0, 120.0), (30.0, 120.0), (30.0, 100.0), (100.0, 100.0),
          (100.0, 120.0), (300.0, 100.0), (300.0, 82.8), (1000.0, 82.8))
QUICK_SCENES = ((1.0, 120.0), (100.0, 120.0))


def scene_row(s: float, theta: float) -> dict:
    import softridge
    from softridge.resolution import PRESETS

    preset = PRESETS["default"]
    finer = dataclasses.replace(preset, tip_fraction=preset.tip_fraction / TIP_FACTOR)
    t0 = time.perf_counter()
    a = softridge.beta(s, theta, NS, resolution=preset)
    b = softridge.beta(s, theta, NS, resolution=finer)
    cells = {str(n): {"beta": x, "estimate": e, "beta_finer_tip": y, "move_rel": abs(y - x) / x,
                      "estimate_rel": e / x, "covered": abs(y - x) <= e}
             for n, x, e, y in zip(NS, a.beta, a.error_estimate, b.beta, strict=True)}
    return {"s": s, "theta_s": theta, "tip_element": a.solution.mesh.min_tip_element_size(),
            "dofs": a.solution.dofs, "dofs_finer_tip": b.solution.dofs, "n": cells,
            "wall_s": time.perf_counter() - t0}


def main(quick: bool = False) -> dict:
    import softridge

    softridge.enable_x64()
    rows = []
    for s, theta in (QUICK_SCENES if quick else SCENES):
        rows.append(scene_row(s, theta))
        print(f"s = {s:g}, θ_S = {theta:g}°: " + " | ".join(
            f"n = {n}: {c['move_rel'] * 100:.2f} % vs {c['estimate_rel'] * 100:.2f} %"
            + ("" if c["covered"] else " (not covered)") for n, c in rows[-1]["n"].items()), flush=True)
    cells = [c for r in rows for c in r["n"].values()]
    out = {"resolution": "default", "tip_factor": TIP_FACTOR, "n": list(NS), "quick": quick, "rows": rows,
           "covered": sum(c["covered"] for c in cells), "cells": len(cells), "machine": machine()}
    if not quick:
        (HERE / "results" / "tip_coverage.json").write_text(json.dumps(out, indent=1))
    print(f"covered {out['covered']} of {out['cells']}")
    return out


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:])
