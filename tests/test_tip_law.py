"""The tip law of Fig. asymptotics (eq. (34)) on a coarse ridge: exponent and R → 0 limit.

The cheap part of benchmarks/bench_tip.py (which has the three tip resolutions, the
ring ladder and n = 0.25, 0.5, 0.75): one coarse solve with its tip element at
1e-5 γ_s/G, ε/ε_asym at Φ = −2 averaged over one ring ratio in R.
"""

import math

import numpy as np
import pytest
from scipy.optimize import curve_fit

import softridge
from softridge import tip
from softridge.dissipation import Sampling
from softridge.resolution import Resolution

S, THETA, PHI, N = 1.0, 120.0, -2.0, 0.5


@pytest.fixture(scope="module")
def coarse_tip():
    res = Resolution("tip1e-5r1", 2, 2.0, 1.5, 16.0, 1, tip_fraction=1e-5)
    sol = softridge.solve_ridge(S, THETA, resolution=res)
    h = sol.mesh.min_tip_element_size()
    R = np.geomspace(4.0 * h * math.sqrt(2.0) * 1.0001, 1e-2, 15)  # 2 per octave, window ≥ 4 tip elements
    return sol, R, tip.epsilon_polar(sol, N, R, [PHI], window=2.0, per_window=8)


def test_inner_decade_exponent(coarse_tip):
    _, R, pol = coarse_tip
    decade = R <= 10.0 * R[0] * 1.0001
    slope = np.polyfit(np.log(R[decade]), np.log(pol.epsilon[decade, 0]), 1)[0]
    # measured: −1.5156 (1 refinement; −1.5 expected)
    assert slope == pytest.approx(-(1.0 + N), abs=0.04)


def test_two_term_limit(coarse_tip):
    _, R, pol = coarse_tip
    law = lambda r, A, c, k: A * (1.0 + c * r**k)  # noqa: E731
    p, cov = curve_fit(law, R / S, pol.ratio[:, 0], p0=(1.0, -1.0, 0.5),
                       bounds=([0.0, -np.inf, 0.02], [np.inf, np.inf, 3.0]), maxfev=20000)
    # measured: A = 0.936 ± 0.015 at 1 refinement: the discrete limit A_h sits below 1 by
    # the ring resolution (0.96–0.97 at 2 refinements), and the ratio rises towards it
    assert 0.89 < p[0] < 0.99
    assert p[1] < 0.0
    assert np.all(pol.ratio[:, 0] < 1.0)


def test_point_values_oscillate_around_the_window_mean(coarse_tip):
    sol, R, pol = coarse_tip
    pts = tip.epsilon_polar(sol, N, R[:4], [PHI])
    assert pts.window == 1.0 and pol.window == 2.0
    # the rings' log-periodic oscillation of the point values (measured up to ±20 %)
    assert np.max(np.abs(pts.ratio[:, 0] / pol.ratio[:4, 0] - 1.0)) < 0.35


def test_angle_cell_mean_smooths_the_element_edge_spikes(coarse_tip):
    """On the symmetry line (an element edge on every line) the point value of ε is far off
    eq. (34); the mean over a cell of π/24 in Φ is not."""
    sol, R, _ = coarse_tip
    phis = np.array([-math.pi / 2, -2.0])
    point = tip.epsilon_polar(sol, N, R[:1], phis, window=2.0, per_window=8)
    cell = tip.epsilon_polar(sol, N, R[:1], phis, window=2.0, per_window=8, angle_window=math.pi / 24)
    assert cell.angle_window == math.pi / 24 and point.angle_window == 0.0
    # measured (1 refinement): −0.379 (point) and 0.687 (cell) on the axis; at Φ = −2, where
    # ε is smooth in Φ, the cell mean is the point value to 1.5e-3 (the cell's points lie
    # between shared lines, the point's on a line of its own)
    assert point.ratio[0, 0] < 0.0
    assert 0.5 < cell.ratio[0, 0] < 0.9
    assert abs(cell.ratio[0, 1] - point.ratio[0, 1]) < 5e-3


@pytest.fixture(scope="module")
def small_tip():
    """A 1e-7 tip on rings of 3 refinements (62 777 DOFs), and its smallest resolved R."""
    res = Resolution("tip1e-07r3", 2, 2.0, 1.5, 16.0, 3, tip_fraction=1e-7)
    sol = softridge.solve_ridge(S, THETA, resolution=res)
    return sol, 4.0 * sol.mesh.min_tip_element_size() * math.sqrt(2.0) * 1.0001


def test_the_symmetry_line_cell_converges_in_its_points(small_tip):
    """On the symmetry line, an element edge on every line, ε spikes like |X|^{−n} over a
    width set by the lines' samples; the cell mean needs Φ points as dense (with 8 × 8
    points it grew with the points per line: 1.054 at 480, 1.134 at 720)."""
    sol, R0 = small_tip
    smp = Sampling(8, 720)
    cell = [tip.epsilon_polar(sol, 0.75, [R0], [-math.pi / 2], smp, window=2.0, per_window=m,
                              angle_window=math.pi / 24, angle_points=q).ratio[0, 0] for m, q in ((16, 128), (32, 256))]
    # measured: 1.0139 with 32 × 256 points (1.0138 with 32 × 1024)
    assert abs(cell[0] - cell[1]) < 2e-3
    assert cell[1] == pytest.approx(1.0, abs=0.02)


def test_epsilon_polar_rejects_points_inside_the_tip_elements(coarse_tip):
    sol, R, _ = coarse_tip
    with pytest.raises(ValueError, match="4 tip elements"):
        tip.epsilon_polar(sol, N, [R[0] / 2.0], [PHI])
    with pytest.raises(ValueError, match="window"):
        tip.epsilon_polar(sol, N, R[:1], [PHI], window=0.5)
    with pytest.raises(ValueError, match="Phi"):
        tip.epsilon_polar(sol, N, R[:1], [0.5])
    with pytest.raises(ValueError, match="angle_window"):
        tip.epsilon_polar(sol, N, R[:1], [PHI], angle_window=-0.1)
    with pytest.raises(ValueError, match="angle window"):
        tip.epsilon_polar(sol, N, R[:1], [-0.05], angle_window=0.2)
    with pytest.raises(ValueError, match="angle_points"):
        tip.epsilon_polar(sol, N, R[:1], [PHI], angle_window=0.1, angle_points=0)


def test_fold_map_line_quadrature():
    # the line quadrature alone, on the exact fold map: 0.16–0.50 % at Φ = −2 (default sampling)
    r = tip.fold_map_line_ratio([1e-6, 1e-4, 1e-2], PHI, THETA, N, 20.0)
    assert np.all(np.abs(r - 1.0) < 0.008)
    # and over the angles (measured: within 1.4 %): the lines' samples have no jump in
    # spacing (one interval |X| < depth/8 gave +70 % at Φ = −1.70)
    angles = np.linspace(-2.9, -0.3, 27)
    r = np.array([tip.fold_map_line_ratio([1e-4], a, THETA, N, 20.0)[0] for a in angles])
    assert np.abs(r - 1.0).max() < 0.03


@pytest.mark.parametrize("n", [0.25, 0.75])
def test_fold_map_line_quadrature_is_second_order_in_the_points(n):
    """The sampled ε converges like points⁻² at every angle of the profile, n → 1 included:
    with the memory integrand constant on the interval after each sample, the error there
    is ∝ h^{2−n} (measured at n = 0.75: 6.9, 4.0, 2.0 % at 240, 480, 960 points, order 0.9)."""
    phis = np.linspace(-math.pi, 0.0, 25)[1:-1]
    points = np.array([240, 480, 960])
    worst = [max(abs(tip.fold_map_line_ratio([6e-7], a, THETA, n, 20.0, Sampling(8, int(p)))[0] - 1.0)
                 for a in phis) for p in points]
    order = -np.polyfit(np.log(points), np.log(worst), 1)[0]
    # measured: 8.0, 2.0, 0.50 % (order 2.00) at n = 0.25; 3.1, 0.80, 0.27 % (order 1.77) at 0.75
    assert order > 1.6
    assert worst[1] < 0.025


# ---------------------------------------------------------------------------- tip elements ≪ 1e-6
def _noisy_problem(noise, round_off=None):
    """r(z) = z − 2 with a deterministic noise of size ``noise``: a floor no step can pass."""
    import scipy.sparse as sp

    from softridge.newton import NewtonProblem

    rng = np.random.default_rng(0)
    return NewtonProblem(residual=lambda z: z - 2.0 + noise * rng.standard_normal(z.shape),
                         hessian=lambda z: sp.identity(z.size, format="csr"), hvp=lambda z, v: v,
                         admissible=lambda z: True, force_scale=1.0, round_off=round_off)


def test_newton_accepts_the_round_off_of_its_state_and_only_that():
    from softridge.newton import NewtonOptions, newton

    z0, opts = np.zeros(4), NewtonOptions(rtol=1e-12, backend="superlu")
    # noise 10× above the tolerance, within the state's stated round-off: converged
    z, st, _ = newton(_noisy_problem(1e-11, round_off=lambda z: 1e-10), z0, opts)
    assert st.converged and np.abs(z - 2.0).max() < 1e-10
    _, st, _ = newton(_noisy_problem(1e-11), z0, opts)
    assert not st.converged  # without it: the tolerance alone
    # noise 100× above the stated round-off: a real stall is never called converged
    _, st, _ = newton(_noisy_problem(1e-8, round_off=lambda z: 1e-10), z0, opts)
    assert not st.converged


def test_the_ridge_round_off_estimate_covers_the_measured_stall():
    """The state's round-off in the surface forces, 4 s·ε|u|·(Σ ℓ⁻²)^½, against ‖r‖ at the
    converged 1e-8 tip. Measured: ‖r‖ = 0.37–0.38 × the estimate at tips of 1e-5, 1e-6, 1e-7
    and 1e-8 (1.8e-8 against 4.6e-8 here): the stall grows as 1/ℓ, as derived."""
    from softridge.assembly import discretize
    from softridge.ridge import newton_problem

    res = Resolution("tip1e-8r1", 2, 2.0, 1.5, 16.0, 1, tip_fraction=1e-8)
    sol = softridge.solve_ridge(S, THETA, resolution=res)
    disc = discretize(sol.mesh)
    z = disc.reduce(np.asarray(sol.displacement), np.asarray(sol.pressure))
    problem = newton_problem(disc, sol.material, S, 1.0)
    rnorm, estimate = float(np.linalg.norm(problem.residual(z))), problem.round_off(z)
    assert sol.residual_history[-1] <= estimate + 1e-10 * problem.force_scale + problem.residual_floor
    assert 0.2 * estimate < rnorm < 0.8 * estimate  # the estimate is the stall's size, not a blanket


@pytest.mark.parametrize("tip_fraction", [1e-6, 1e-8])
def test_tip_elements_far_below_the_presets_converge(tip_fraction):
    """Refused before (1e-6: the residual stalled at its round-off above the tolerance; 1e-8:
    unscaled LU pivots left det F − 1 wrong by O(1) in the tip elements). Now: h_r as on the
    1e-5 tip within the coarse level's error, the Neumann angle at the tip."""
    res = Resolution(f"tip{tip_fraction:g}r1", 2, 2.0, 1.5, 16.0, 1, tip_fraction=tip_fraction)
    sol = softridge.solve_ridge(S, THETA, resolution=res)
    ref = softridge.solve_ridge(S, THETA, resolution=Resolution("tip1e-5r1", 2, 2.0, 1.5, 16.0, 1, tip_fraction=1e-5))
    assert sol.converged and sol.mesh.min_tip_element_size() < 2 * tip_fraction
    # measured: h_r 0.1651091 (1e-6), 0.1651093 (1e-8), 0.1651099 (1e-5)
    assert abs(sol.ridge_height - ref.ridge_height) <= ref.error_estimate
    assert abs(sol.tip_angle - THETA) < 1e-3
