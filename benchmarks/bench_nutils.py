"""A second peer side by side: the static ridge of θ_S = 120°, s = 1 with Nutils (issue 18).

Run: `.venv/bin/python benchmarks/bench_nutils.py [--repeats R] [resolution ...]` (default:
coarse default). Needs Nutils (`pip install softridge[peer]`). Writes
benchmarks/results/nutils.json.

The same discrete problem as `softridge ridge --s 1 --theta 120` (the library's default law,
the isochoric Neo-Hookean of softridge.materials), written in Nutils' own terms: the total
energy of eq. (ftot), nondimensional as in softridge.energy,

    𝒰 = ∫ ½ Ī − p (det F − 1) dX dY + s ∫_{Y=1} (λ_s − 1) dX − ½ s (γ/γ_s) u_Y(0, 1),
    Ī = tr(F·Fᵀ)/det F − 2,

as one scalar functional of a P2 displacement and a P1 pressure (`nutils.solver.System`, whose
derivatives Nutils takes itself), on softridge's base mesh of the scene handed to
`nutils.mesh.simplex`, bottom and right wall clamped, u_X = 0 on the symmetry axis; the point
force by a one-point sample at the contact line. The schedule is softridge's: load
continuation on the base mesh (¼ of the target first, doubled after an easy step, halved on
failure; each step from the last equilibrium, Nutils' LinesearchNewton), then red refinement
(`topo.refined`, the same meshes as softridge's `refine`), the coarse fields carried over
exactly (an L2 projection onto the nested finer spaces) and Newton at full load per level.
Residual tolerance as softridge.NewtonOptions: ‖r‖ ≤ 1e-10 · ½ s γ/γ_s.

Matched accuracy: both solve the same equations on the same meshes, so at a resolution they
share h_r up to their quadrature rules (checked: the relative difference of h_r is printed)
and softridge's error against its finest level (benchmarks/results/convergence.json) is
Nutils' too. Timed, alternating, each in a fresh process: the command line `softridge ridge
--s 1 --theta 120` on a filled compilation cache (every process after the first), and a
Python process that imports Nutils, reads the base mesh and solves. The Nutils process does
less than the command line: it writes no figure and no files.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record, the CLI timing
from bench_cold import cli  # noqa: E402
from bench_peer import softridge_errors  # noqa: E402  (the peer extra holds scikit-fem and Nutils)
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent
S, THETA_S = 1.0, 120.0
LOAD = 2.0 * math.cos(math.radians(THETA_S) / 2.0)  # γ/γ_s = 2 cos(θ_S/2), eq. (theta_s)
RESOLUTIONS = ("coarse", "default")
RTOL = 1e-10  # as softridge.NewtonOptions
STEP_ITERATIONS = 16  # Newton iterations per load step, as softridge.ContinuationOptions
LEVEL_ITERATIONS = 25  # Newton iterations at full load per level, as softridge.NewtonOptions
BULK_DEGREE = 4  # softridge's Dunavant degree-4 rule
EDGE_DEGREE = 9  # softridge's 5 Gauss–Legendre points per surface edge


# ----------------------------------------------------------------------------- the parent: softridge's meshes
def write_base_mesh(resolution: str, path: Path) -> int:
    """softridge's base mesh of the scene as plain arrays (the Nutils process imports no
    softridge); returns the number of refinement levels of the preset."""
    from softridge.resolution import get_resolution, scene_mesh
    from softridge.scene import validate_parameters

    res = get_resolution(resolution)
    mesh = scene_mesh(validate_parameters(S, THETA_S, "neo-hookean", None), res)
    np.savez(path, vertices=mesh.vertices, triangles=mesh.triangles, width=mesh.width, levels=res.refinements)
    return res.refinements


def softridge_solution(resolution: str) -> dict:
    """The library's solve of the same scene at this resolution, for the comparison of h_r."""
    import softridge

    softridge.enable_x64()
    sol = softridge.solve_ridge(S, THETA_S, resolution=resolution)
    return {"ridge_height": sol.ridge_height, "level_ridge_heights": list(sol.level_ridge_heights),
            "dofs": sol.dofs, "error_estimate": sol.error_estimate}


# ----------------------------------------------------------------------------- the Nutils process
def nutils_topology(vertices: np.ndarray, triangles: np.ndarray, width: float):
    """`nutils.mesh.simplex` of softridge's triangles, with the boundary groups named. Nutils
    wants each triangle's vertices sorted; its edge i is the one without vertex i."""
    from nutils import mesh

    tri = np.sort(triangles, axis=1)
    on = {"top": lambda p: p[:, 1] == 1.0, "bottom": lambda p: p[:, 1] == 0.0,
          "right": lambda p: p[:, 0] == width, "axis": lambda p: p[:, 0] == 0.0}
    btags = {}
    for name, test in on.items():
        pairs = []
        for i in range(3):
            a, b = np.delete(tri, i, axis=1).T
            pairs += [(e, i) for e in np.flatnonzero(test(vertices[a]) & test(vertices[b]))]
        btags[name] = np.array(sorted(pairs))
    return mesh.simplex(tri, tri, vertices, {}, btags, {})


def nutils_level(topo, geom, level: int):
    """The ridge problem on one topology: (System, constraints, u, p, tip sample); the
    arguments of level k are u{k}, p{k}; the load is the argument 'load'."""
    from nutils import function, solver

    u = function.field(f"u{level}", topo.basis("std", degree=2), shape=(2,))
    p = function.field(f"p{level}", topo.basis("std", degree=1))
    F = np.eye(2) + function.grad(u, geom)
    J = F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]
    W = 0.5 * ((F * F).sum([0, 1]) / J - 2.0) - p * (J - 1.0)  # isochoric Neo-Hookean, units of G
    t = np.array([1.0, 0.0]) + function.grad(u, geom)[:, 0]  # ∂x/∂X along Y = 1
    tip = topo.locate(geom, [[0.0, 1.0]], tol=1e-12, weights=np.array([1.0]))
    load = function.Argument("load", ())
    energy = (topo.integral(W * function.J(geom), degree=BULK_DEGREE)
              + S * topo.boundary["top"].integral((np.sqrt((t * t).sum()) - 1.0) * function.J(geom), degree=EDGE_DEGREE)
              - 0.5 * S * load * tip.integral(u[1]))
    wall = (topo.boundary["bottom,right"].integral((u * u).sum() * function.J(geom), degree=BULK_DEGREE)
            + topo.boundary["axis"].integral(u[0] ** 2 * function.J(geom), degree=BULK_DEGREE))
    constrain = solver.System(wall, trial=f"u{level}").solve_constraints(droptol=1e-15)
    return solver.System(energy, trial=f"u{level},p{level}"), constrain, u, p, tip


def nutils_solve(mesh_file: str) -> dict:
    """The whole solve in a fresh Nutils process, as described at the top: timings, h_r per level."""
    t0 = time.perf_counter()
    # timed: the imports are part of the process
    import nutils.function  # noqa: F401
    import nutils.mesh  # noqa: F401
    import nutils.solver  # noqa: F401
    import treelog

    t_import = time.perf_counter() - t0
    data = np.load(mesh_file)
    t1 = time.perf_counter()
    with treelog.set(treelog.NullLog()):  # Nutils logs every solve; the benchmark shows none of it
        out = solve_levels(data["vertices"], data["triangles"], float(data["width"]), int(data["levels"]))
    return out | {"import_s": t_import, "solve_s": time.perf_counter() - t1}


def solve_levels(vertices, triangles, width: float, levels: int) -> dict:
    """Continuation on the base mesh, then Newton at full load on each red refinement."""
    from nutils import function, solver

    topo, geom = nutils_topology(vertices, triangles, width)
    system, constrain, u, p, tip = nutils_level(topo, geom, 0)
    args = {"u0": np.zeros(constrain["u0"].shape), "p0": np.zeros(topo.basis("std", degree=1).shape[0])}
    tol = RTOL * 0.5 * S * LOAD
    newton, its, loads = solver.LinesearchNewton(), 0, []

    def solve(system, start, constrain, load, maxiter):
        """Newton from ``start``, driven one iteration at a time (so that they are counted)."""
        nonlocal its
        steps = newton(system, arguments=start | {"load": load}, constrain=constrain)
        arguments, norm = next(steps)
        for _ in range(maxiter):
            if norm <= tol:
                return arguments
            arguments, norm = next(steps)
            its += 1
        if norm <= tol and np.isfinite(norm):
            return arguments
        raise solver.SolverError(f"no convergence in {maxiter} iterations (residual {norm:.1e})")

    load, step = 0.0, 0.25 * LOAD
    while load < LOAD:
        trial = min(LOAD, load + step)
        try:
            n0 = its
            args = solve(system, args, constrain, trial, STEP_ITERATIONS)
        except solver.SolverError:
            step *= 0.5
            if step < 1e-3 * LOAD:
                raise
            continue
        load = trial
        loads.append(load)
        if its - n0 <= 6:  # an easy step, as softridge.ContinuationOptions.easy_iterations
            step *= 2.0
    heights = [float(tip.eval(u[1], arguments=args)[0])]
    for level in range(1, levels + 1):
        topo = topo.refined
        system, constrain, u_f, p_f, tip = nutils_level(topo, geom, level)
        carry = topo.integral((((u_f - u) ** 2).sum() + (p_f - p) ** 2) * function.J(geom), degree=BULK_DEGREE)
        start = solver.System(carry, trial=f"u{level},p{level}").solve(arguments=args)
        args = solve(system, {f"u{level}": start[f"u{level}"], f"p{level}": start[f"p{level}"]}, constrain,
                     LOAD, LEVEL_ITERATIONS)
        u, p = u_f, p_f
        heights.append(float(tip.eval(u[1], arguments=args)[0]))
    dofs = int(np.isnan(constrain[f"u{level}"]).sum() + args[f"p{level}"].size)
    return {"ridge_height": heights[-1], "level_ridge_heights": heights, "newton_iterations": its,
            "continuation_loads": loads, "dofs": dofs}


# ----------------------------------------------------------------------------- the comparison
def nutils_process(mesh_file: Path) -> dict:
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, __file__, "--child", str(mesh_file)], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out.strip().splitlines()[-1]) | {"process_s": time.perf_counter() - t0}


def main(resolutions=RESOLUTIONS, repeats: int = 3) -> dict:
    import nutils

    errors = softridge_errors()
    work = Path(tempfile.mkdtemp(prefix="softridge-nutils-"))
    cache = work / "jax-cache"
    rows = []
    try:
        cli(str(cache))  # the first process fills the compilation cache
        for resolution in resolutions:
            mesh_file = work / f"{resolution}.npz"
            write_base_mesh(resolution, mesh_file)
            ref = softridge_solution(resolution)
            runs, cli_s = [], []
            for _ in range(repeats):  # alternating, so that a drift of the machine hits both
                cli_s.append(cli(str(cache)) if resolution == "default" else math.nan)
                runs.append(nutils_process(mesh_file))
            first = runs[0]
            row = {"resolution": resolution, "dofs": first["dofs"], "softridge_dofs": ref["dofs"],
                   "nutils_ridge_height": first["ridge_height"], "softridge_ridge_height": ref["ridge_height"],
                   "h_r_rel_diff": abs(first["ridge_height"] / ref["ridge_height"] - 1.0),
                   "level_h_r_max_rel_diff": max(abs(a / b - 1.0) for a, b in
                                                 zip(first["level_ridge_heights"], ref["level_ridge_heights"],
                                                     strict=True)),
                   "softridge_h_r_error_vs_finest": errors.get(resolution),
                   "nutils_newton_iterations": first["newton_iterations"],
                   "nutils_continuation_loads": first["continuation_loads"],
                   "nutils_process_s": statistics.median(r["process_s"] for r in runs),
                   "nutils_import_s": statistics.median(r["import_s"] for r in runs),
                   "nutils_solve_s": statistics.median(r["solve_s"] for r in runs),
                   "nutils_runs_s": [r["process_s"] for r in runs]}
            if resolution == "default":
                row |= {"cli_median_s": statistics.median(cli_s), "cli_runs_s": cli_s,
                        "ratio": statistics.median(cli_s) / row["nutils_process_s"]}
            rows.append(row)
            print(f"{resolution}: {row['dofs']} DOFs, h_r Nutils {row['nutils_ridge_height']:.12f}, softridge "
                  f"{row['softridge_ridge_height']:.12f} (rel. diff {row['h_r_rel_diff']:.1e}); Nutils process "
                  f"{row['nutils_process_s']:.2f} s (import {row['nutils_import_s']:.2f}, solve "
                  f"{row['nutils_solve_s']:.2f}, {row['nutils_newton_iterations']} Newton its)"
                  + (f"; CLI {row['cli_median_s']:.2f} s, ratio {row['ratio']:.3f}" if "ratio" in row else ""),
                  flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    out = {"machine": machine(), "nutils_version": nutils.version,
           "scene": {"s": S, "theta_s": THETA_S, "gamma_ratio": LOAD, "model": "neo-hookean (isochoric)"},
           "repeats": repeats, "resolutions": rows}
    (HERE / "results" / "nutils.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        print(json.dumps(nutils_solve(sys.argv[2])))
    else:
        parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
        parser.add_argument("resolutions", nargs="*", default=list(RESOLUTIONS))
        parser.add_argument("--repeats", type=int, default=3)
        a = parser.parse_args()
        main(tuple(a.resolutions), a.repeats)
