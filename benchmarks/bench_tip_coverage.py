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
NS = (0.25, 0.5, 0.75, 0.9, 0.99)
TIP_FACTOR = 8
# (s, θ_S, Gent I_m or None for Neo-Hookean): thick and thin layers, sharp and near-flat
# ridges, Gent near its limit
SCENES = ((0.01, 120.0, None), (0.1, 150.0, None), (1.0, 120.0, None), (1.0, 60.0, None), (10.0, 120.0, None),
          (30.0, 120.0, None), (30.0, 100.0, None), (100.0, 100.0, None), (100.0, 120.0, None), (300.0, 100.0, None),
          (300.0, 82.8, None), (1000.0, 82.8, None), (0.01, 179.4, None), (1000.0, 179.4, None), (0.01, 170.0, None),
          (100.0, 170.0, None), (1.0, 120.0, 1.0), (1.0, 82.8, 1.0), (10.0, 120.0, 3.0))
QUICK_SCENES = ((1.0, 120.0, None), (100.0, 120.0, None))


def scene_row(s: float, theta: float, I_m: float | None = None) -> dict:
    import softridge
    from softridge.resolution import PRESETS

    preset = PRESETS["default"]
    finer = dataclasses.replace(preset, tip_fraction=preset.tip_fraction / TIP_FACTOR)
    material = None if I_m is None else softridge.Gent(I_m)
    t0 = time.perf_counter()
    a = softridge.beta(s, theta, NS, resolution=preset, material=material)
    b = softridge.beta(s, theta, NS, resolution=finer, material=material)
    cells = {str(n): {"beta": x, "estimate": e, "beta_finer_tip": y, "move_rel": abs(y - x) / x,
                      "estimate_rel": e / x, "covered": abs(y - x) <= e}
             for n, x, e, y in zip(NS, a.beta, a.error_estimate, b.beta, strict=True)}
    return {"s": s, "theta_s": theta, "I_m": I_m, "tip_element": a.solution.mesh.min_tip_element_size(),
            "dofs": a.solution.dofs, "dofs_finer_tip": b.solution.dofs, "n": cells,
            "wall_s": time.perf_counter() - t0}


def main(quick: bool = False) -> dict:
    import softridge

    softridge.enable_x64()
    rows = []
    for s, theta, I_m in (QUICK_SCENES if quick else SCENES):
        rows.append(scene_row(s, theta, I_m))
        gent = "" if I_m is None else f", Gent I_m = {I_m:g}"
        print(f"s = {s:g}, θ_S = {theta:g}°{gent}: " + " | ".join(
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
