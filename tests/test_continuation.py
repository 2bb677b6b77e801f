"""Load continuation: the tangent and second-order predictors, the step control on thin
layers, Newton's chord and damped-step exits, restarts from an intermediate equilibrium,
and the refinement level re-entering the load path where the interpolated coarse
solution is inadmissible on the finer mesh."""

import dataclasses

import numpy as np
import pytest

from softridge import continuation as cont
from softridge import ridge
from softridge.assembly import discretize
from softridge.linsolve import Factorization
from softridge.materials import Gent, as_material
from softridge.resolution import get_resolution, scene_mesh
from softridge.scene import validate_parameters


@pytest.fixture(scope="module")
def scene():
    params = validate_parameters(1.0, 120.0, "neo-hookean", None)
    disc = discretize(scene_mesh(params, get_resolution("coarse")))
    material = as_material("neo-hookean")
    return params, disc, material


def _solve_to(scene, load, start=(0.0, None)):
    params, disc, material = scene
    z0 = ridge._rest_state(disc, material) if start[1] is None else start[1]
    return cont.continuation(lambda lam: ridge.newton_problem(disc, material, params.s, lam),
                             ridge._tangent_rhs(disc, params.s), z0, load, start_load=start[0])


def test_restart_from_an_intermediate_equilibrium(scene):
    """Continuing from the equilibrium at half load reaches the same state as from rest,
    and the record lists only the loads above the start, with their states."""
    z_full, _, _, _ = _solve_to(scene, 1.0)
    z_half, _, _, _ = _solve_to(scene, 0.5)
    z, _, _, rec = _solve_to(scene, 1.0, start=(0.5, z_half))
    assert min(rec.loads) > 0.5 and rec.loads[-1] == pytest.approx(1.0)
    assert len(rec.states) == len(rec.loads)
    np.testing.assert_allclose(rec.states[-1], z)
    assert np.abs(z - z_full).max() < 5e-13 * (1.0 + np.abs(z_full).max())  # measured: 1.1e-13


def test_tangent_from_a_stale_factorisation_is_the_load_derivative(scene):
    """dz/dλ from the factorisation of a load step behind (what Newton hands over after
    inexact steps), polished by GMRES on exact Hessian-vector products, matches the
    centred difference of equilibria in the load far better than the raw back-substitution."""
    params, disc, material = scene
    lam, d = 0.8, 1e-3
    z, _, _, _ = _solve_to(scene, lam)
    z_lo, _, _, _ = _solve_to(scene, lam - d)
    z_hi, _, _, _ = _solve_to(scene, lam + d)
    problem = ridge.newton_problem(disc, material, params.s, lam)
    stale = Factorization(problem.hessian(_solve_to(scene, lam - 0.1)[0]))
    tangent = cont._tangent(problem, z, stale, ridge._tangent_rhs(disc, params.s))
    fd = (z_hi - z_lo) / (2 * d)
    assert np.linalg.norm(tangent - fd) < 1e-2 * np.linalg.norm(fd)  # measured: 3e-3
    raw = stale.solve(ridge._tangent_rhs(disc, params.s))  # measured: 6e-2
    assert np.linalg.norm(raw - fd) > 10 * np.linalg.norm(tangent - fd)


def test_gent_near_its_limit_reenters_the_load_path(solve):
    """Gent I_m = 3 at s = 1e3: the interpolated base solution has Ī > I_m at level-1
    quadrature points (between the coarse ones), so level 1 restarts from the highest
    earlier equilibrium that is admissible there and continues in the load. It agrees
    with the paper's formulation, which needs no restart, within the error estimates."""
    iso = solve(1e3, 120.0, model="gent", I_m=3.0)
    restarts = iso.timings["level_restarts"]
    assert [r["level"] for r in restarts] == [1]
    assert iso.timings["level_volume_shifts"] == ()  # a strain bound, which no volume shift repairs
    assert 0.0 < restarts[0]["start_load"] < iso.scene.gamma_ratio
    old = solve(1e3, 120.0, material=Gent(3.0, formulation="paper"))
    assert len(old.timings["level_restarts"]) == 0
    assert abs(iso.ridge_height - old.ridge_height) <= iso.error_estimate + old.error_estimate
    assert iso.tip_angle == pytest.approx(120.0, abs=2.5e-3)  # measured: 4.9e-4


def test_states_move_exactly_across_several_levels(scene):
    """A base-level equilibrium carried two refinements up keeps its values at the base
    nodes (they stay nodes of every finer level) and its ridge height."""
    params, disc, material = scene
    z, _, _, _ = _solve_to(scene, 1.0)
    one = discretize(ridge.refine(disc.mesh))
    two = discretize(ridge.refine(one.mesh))
    z2 = ridge._prolongate_state([disc, one], 0, z, two)
    u0, p0 = disc.expand(z)
    u2, p2 = two.expand(z2)
    np.testing.assert_allclose(u2[: disc.mesh.n_nodes], u0, atol=1e-13)
    np.testing.assert_allclose(p2[: disc.mesh.n_vertices], p0, atol=1e-13)
    assert ridge._ridge_height(two, z2) == pytest.approx(ridge._ridge_height(disc, z), abs=1e-14)


def test_newton_stops_trying_a_stale_factorisation_after_it_fails():
    """With a factorisation far from the problem (here of 10⁴·I, with GMRES allowed 2
    iterations), the first inexact step fails; the rest of the run then factorises
    afresh instead of paying GMRES before every factorisation — and still converges."""
    import scipy.sparse as sp

    from softridge.newton import NewtonOptions, NewtonProblem, newton

    rng = np.random.default_rng(5)
    n = 40
    B = rng.standard_normal((n, n))
    A = B @ B.T / n + np.eye(n)  # SPD, spread eigenvalues: GMRES(2) with a poor preconditioner fails
    b = rng.standard_normal(n)
    products = []

    def hvp(z, v):
        products.append(1)
        return A @ v + 3.0 * z**2 * v

    problem = NewtonProblem(residual=lambda z: A @ z + z**3 - b,
                            hessian=lambda z: sp.csr_matrix(A + np.diag(3.0 * z**2)),
                            hvp=hvp, admissible=lambda z: True, force_scale=float(np.abs(b).max()))
    stale = Factorization(sp.csr_matrix(1e4 * np.eye(n)), "superlu")
    z, stats, _ = newton(problem, np.zeros(n), NewtonOptions(krylov_maxiter=2, backend="superlu"), stale)
    assert stats.converged and np.abs(A @ z + z**3 - b).max() < 1e-9
    assert stats.factorizations == stats.iterations - stats.chord_steps  # every step after the failed one factorised
    assert stats.krylov_iterations <= 2 and len(products) <= 3  # one GMRES attempt only


def test_the_second_order_predictor_misses_the_path_by_the_cube_of_the_step(scene):
    """From the equilibrium at λ = 0.6, the tangent prediction z + Δ z' misses the
    equilibrium at λ + Δ by O(Δ²), the second-order one z + Δ z' + ½ Δ² z'' by O(Δ³):
    the fitted orders over Δ = 0.02 … 0.08, and the second-order miss is the smaller."""
    params, disc, material = scene
    lam = 0.6
    z, _, _, _ = _solve_to(scene, lam)
    problem = ridge.newton_problem(disc, material, params.s, lam)
    factor = Factorization(problem.hessian(z))
    tangent = cont._tangent(problem, z, factor, ridge._tangent_rhs(disc, params.s))
    steps = np.array([0.02, 0.04, 0.08])
    first, second = [], []
    for d in steps:
        exact, _, _, _ = _solve_to(scene, lam + d, start=(lam, z))
        curvature = cont._curvature(problem, z, factor, tangent, d)
        first.append(np.abs(z + d * tangent - exact).max())
        second.append(np.abs(z + d * tangent + 0.5 * d**2 * curvature - exact).max())
    order_first = np.polyfit(np.log(steps), np.log(first), 1)[0]
    order_second = np.polyfit(np.log(steps), np.log(second), 1)[0]
    assert abs(order_first - 2.0) < 0.1, first  # measured: 2.02
    assert abs(order_second - 3.0) < 0.1, second  # measured: 3.02
    assert all(b < 0.1 * a for a, b in zip(first, second, strict=True)), (first, second)  # measured: 0.011 … 0.044


def test_newton_confirms_convergence_by_a_chord_step():
    """Once the residual is below the tolerance, the step test is passed by a chord step
    with the factorisation at hand (no new assembly): same solution, one factorisation
    fewer than plain Newton, and the chord step is counted."""
    import scipy.sparse as sp

    from softridge.newton import NewtonOptions, NewtonProblem, newton

    assembled = []

    def hessian(z):
        assembled.append(1)
        return sp.csr_matrix(np.diag(1.0 + 3.0 * z**2))

    problem = NewtonProblem(residual=lambda z: z + z**3 - 10.0, hessian=hessian,
                            hvp=lambda z, v: (1.0 + 3.0 * z**2) * v, admissible=lambda z: True,
                            force_scale=10.0)
    opts = NewtonOptions(backend="superlu", reuse_factorization=False)
    z, st, _ = newton(problem, np.array([1.0, 3.0]), opts)
    assert st.converged and np.abs(z - 2.0).max() < 1e-14
    assert st.chord_steps == 1 and st.factorizations == len(assembled) == st.iterations - 1
    assert st.residual_history[-1] <= opts.rtol * problem.force_scale


def test_newton_gives_up_after_damped_steps_only_when_asked():
    """arctan(z) = 0 from z = 1e3: Newton's full steps overshoot and the line search cuts
    the first three to ≤ 1/8. By default Newton crawls on and converges; with
    max_damped_steps=3 it stops there, unconverged, and says why."""
    import scipy.sparse as sp

    from softridge.newton import DAMPED_STEP, NewtonOptions, NewtonProblem, newton

    problem = NewtonProblem(residual=np.arctan, hessian=lambda z: sp.csr_matrix(np.diag(1 / (1 + z**2))),
                            hvp=lambda z, v: v / (1 + z**2), admissible=lambda z: True, force_scale=1.0)
    opts = NewtonOptions(backend="superlu", reuse_factorization=False, max_iterations=40)
    z, st, _ = newton(problem, np.array([1e3]), opts)
    assert st.converged and abs(z[0]) < 1e-14
    assert max(st.step_lengths[:3]) <= DAMPED_STEP  # measured: 2⁻¹⁰, 2⁻⁹, 2⁻⁹
    _, st, _ = newton(problem, np.array([1e3]), dataclasses.replace(opts, max_damped_steps=3))
    assert not st.converged and st.iterations == 3 and "damped steps" in st.message
    assert len(st.residual_history) == 4  # the state it stopped at is in the history


def test_thin_layer_load_path_takes_few_newton_iterations():
    """s = 1e3, 82.8°, base mesh: the second-order predictor, giving up on damped Newton
    runs and not re-growing a step straight after a rejection take the load path in
    81 Newton iterations (175 with the tangent predictor and 12-iteration rejections)."""
    params = validate_parameters(1e3, 82.8, "neo-hookean", None)
    disc = discretize(scene_mesh(params, get_resolution("coarse")))
    material = as_material("neo-hookean")
    z, _, stats, rec = _solve_to((params, disc, material), params.gamma_ratio)
    assert stats.converged and rec.loads[-1] == pytest.approx(params.gamma_ratio)
    assert stats.iterations <= 100, stats.iterations  # measured: 81
    assert len(rec.rejected) <= 4, rec.rejected  # measured: 2
    assert ridge._ridge_height(disc, z) == pytest.approx(2.50205254, abs=1e-7)  # before the change: 2.5020525426


def test_a_warm_re_solve_starts_from_the_parameter_tangent(solve):
    """resolve_ridge predicts the new state along dz/dt = −H⁻¹ ∂r/∂t before Newton: at Gent
    I_m = 10 → 12 (s = 30, coarse) its first residual is far below that of the old state
    at the new parameters (measured 5.7×: 2.4e-3 against 1.3e-2), and the result is the equilibrium
    Newton reaches from the old state without a predictor."""
    from softridge.newton import NewtonOptions, newton
    from softridge.ridge import factorization, newton_problem, resolve_ridge
    from softridge.solver_cache import SolverCache

    cache = SolverCache()
    old = solve(30.0, 120.0, model="gent", I_m=10.0)
    new = resolve_ridge(old, I_m=12.0, cache=cache)
    disc = discretize(old.mesh)
    z_old = disc.reduce(old.displacement, old.pressure)
    at_new = newton_problem(disc, new.scene.material, new.s, new.scene.gamma_ratio)
    start = float(np.linalg.norm(at_new.residual(z_old)))
    print("MEASURED", "warm re-solve", start, new.residual_history[0], new.newton_iterations)
    assert new.residual_history[0] < start / 3.0, (new.residual_history[0], start)
    z, stats, _ = newton(at_new, z_old, NewtonOptions(), factorization(old, cache))
    assert stats.converged and stats.iterations >= new.newton_iterations
    assert new.ridge_height == pytest.approx(float(z[int(disc.arrays.tip_uy)]), rel=1e-10)


def test_the_volume_shifted_law_is_the_law_where_no_volume_is_lost():
    """VolumeShifted(law, δ): at δ = 0 the law's energy to the last bit; where det F = 1
    (simple shear) the law's energy for any δ; elsewhere its invariant and admissibility see
    det F + δ, so a fold of det F = −0.1 is admissible at δ = 0.5 and not at δ = 0."""
    import jax.numpy as jnp

    from softridge.materials import NeoHookean, VolumeShifted

    shear = jnp.array([[1.0, 0.7], [0.0, 1.0]])
    stretch = jnp.array([[1.3, 0.2], [0.1, 0.8]])
    folded = jnp.array([[1.0, 0.3], [0.0, -0.1]])
    for law in (NeoHookean(), Gent(5.0)):
        for F in (shear, stretch):
            assert float(VolumeShifted(law, 0.0).energy_density(F, 0.3)) == float(law.energy_density(F, 0.3))
        assert float(VolumeShifted(law, 0.5).energy_density(shear, 0.3)) == pytest.approx(
            float(law.energy_density(shear, 0.3)), rel=1e-15)
        assert float(VolumeShifted(law, 0.5).energy_density(stretch, 0.3)) != pytest.approx(
            float(law.energy_density(stretch, 0.3)), rel=1e-3)
        assert float(law.strain_margin(folded)) == pytest.approx(-0.1)
        assert float(VolumeShifted(law, 0.5).strain_margin(folded)) == pytest.approx(0.4)
        assert np.isinf(float(law.energy_density(folded, 0.0)))
        assert np.isfinite(float(VolumeShifted(law, 0.5).energy_density(folded, 0.0)))


def test_a_fold_between_quadrature_points_is_carried_through_the_shifted_volume(solve):
    """An equilibrium with one element folded at a quadrature point (a midpoint node pushed
    towards the opposite vertex), as an interpolated coarse solution can be on the finer
    mesh: plain Newton refuses to start there; the shifted law starts, and the shift
    continued to 0 returns the equilibrium of the law itself (the same h_r and state)."""
    from softridge.newton import NewtonOptions, NewtonStats, newton

    sol = solve(1.0, 120.0)
    disc = discretize(sol.mesh)
    material = sol.scene.material
    z = disc.reduce(sol.displacement, sol.pressure)
    mesh = sol.mesh
    # an element inside the layer, away from the contact line: its midpoint m01 pushed 60 %
    # of the way to the opposite vertex folds it near v2's corner
    centre = mesh.nodes[mesh.elements[:, :3]].mean(axis=1)
    e = int(np.argmin(np.abs(centre[:, 0] - 0.6) + np.abs(centre[:, 1] - 0.5)))
    v0, v1, v2, m01 = mesh.elements[e, [0, 1, 2, 3]]
    u = np.array(sol.displacement)
    u[m01] += 0.6 * (mesh.nodes[v2] - mesh.nodes[m01])
    folded = disc.reduce(u, sol.pressure)
    problem = ridge.newton_problem(disc, material, sol.s, sol.scene.gamma_ratio)
    assert not problem.admissible(folded)
    _, st, _ = newton(problem, folded, NewtonOptions())
    assert not st.converged and st.iterations == 0
    stats = NewtonStats()
    carried = ridge._through_shifted_volume(disc, material, sol.scene, folded, NewtonOptions(),
                                            cont.ContinuationOptions(), stats)
    assert carried is not None
    z_new, _, shift = carried
    print("MEASURED", "volume shift", shift, "iterations", stats.iterations, np.abs(z_new - z).max())
    assert shift > 0.0
    assert ridge._ridge_height(disc, z_new) == pytest.approx(sol.ridge_height, rel=1e-10)
    np.testing.assert_allclose(z_new, z, rtol=0, atol=1e-10)  # measured: 2.1e-12 (δ = 0.33, 16 iterations)

