"""The scikit-fem peer solver of benchmarks/bench_peer.py solves softridge's discrete problem.

The only check against an independent assembly, so it is never skipped: scikit-fem is in
the dev extra (`pip install -e '.[dev]'`), and a missing scikit-fem is an import error here.
"""

import sys
from pathlib import Path

import numpy as np
import pytest
import skfem  # noqa: F401  (a hard dependency of this file: fail, do not skip, without it)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import bench_peer  # noqa: E402

from softridge.assembly import discretize  # noqa: E402
from softridge.materials import NeoHookean  # noqa: E402
from softridge.mesh import graded_mesh  # noqa: E402
from softridge.newton import newton  # noqa: E402
from softridge.ridge import newton_problem  # noqa: E402


@pytest.fixture(scope="module")
def small():
    mesh = graded_mesh(1e-3, 2.0, 2, np.array([0.5, 1.0, 2.0]))
    return mesh, bench_peer.PeerProblem(mesh)


def test_same_discrete_equations(small):
    mesh, problem = small
    assert bench_peer.check_midpoints(mesh, problem.basis, bench_peer.dof_map(mesh, problem.basis)) < 1e-15
    out = bench_peer.check_against_softridge(mesh, problem)
    assert out["same_constraints"] and out["tip_dof_matches"]
    assert out["residual_rel_diff"] < 3e-15  # measured: 5.5e-16
    assert out["tangent_rel_diff"] < 4e-15  # measured: 7.9e-16


def test_tangent_is_the_derivative_of_the_residual(small):
    errors = bench_peer.check_tangent_fd(small[1], eps=(1e-5, 1e-6))
    assert errors["1e-06"] < 1e-6  # measured: 2.7e-7
    assert errors["1e-06"] / errors["1e-05"] == pytest.approx(0.01, rel=0.01)  # second order in ε (measured: 0.01000)


def test_same_ridge_height_at_small_load(small):
    mesh, problem = small
    load = 0.25
    x, _, ok, _, _ = bench_peer.newton(problem, problem.rest_state(), load)
    assert ok
    disc = discretize(mesh)
    rest = disc.reduce(np.zeros((mesh.n_nodes, 2)), np.ones(mesh.n_vertices))  # p = G
    z, st, _ = newton(newton_problem(disc, NeoHookean(formulation="paper"), bench_peer.S, load), rest)
    assert st.converged
    h_sr = z[int(disc.arrays.tip_uy)]
    assert abs(x[problem.tip_uy] - h_sr) <= 2e-14 * abs(h_sr)  # measured: 3.7e-15


def test_the_benchmarks_two_schedules_give_the_same_ridge():
    """The whole scene of the benchmark (θ_S = 120°, s = 1, coarse: load path on the base mesh,
    one refinement) solved by softridge and by scikit-fem on softridge's schedule: the same
    ridge height on every level — the peer check end to end, and the benchmark's softridge
    run kept in step with the library's API."""
    ours = bench_peer.solve_softridge("coarse")
    theirs = bench_peer.solve_skfem_levels("coarse")
    assert ours["dofs"] == theirs["dofs"]
    assert len(ours["level_ridge_heights"]) == len(theirs["level_ridge_heights"]) == 2
    for h_sr, h_fem in zip(ours["level_ridge_heights"], theirs["level_ridge_heights"], strict=True):
        assert abs(h_sr - h_fem) <= 1e-13 * abs(h_sr)  # measured: 4.2e-15 (base mesh), 7.9e-15 (level 1)
