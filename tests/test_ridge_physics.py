"""Physics of the static ridge on coarse meshes (fine-mesh numbers: see the benchmarks)."""

import math

import numpy as np
import pytest

import softridge
from softridge import linear
from softridge.resolution import Resolution


@pytest.mark.parametrize("theta", [120.0, 82.8])
def test_tip_angle_is_the_neumann_angle(solve, theta):
    sol = solve(1.0, theta)
    assert abs(sol.tip_angle - theta) < 0.5
    # the chords to the first surface vertices approach the same angle
    chords, d = sol.chord_angles(3)
    assert np.all(np.abs(chords - theta) < 0.5)


@pytest.mark.parametrize("s", [0.01, 0.1, 1.0, 10.0, 100.0])
def test_linear_limit_of_ridge_height(solve, s):
    theta = 179.4
    sol = solve(s, theta)
    lam = 2 * math.cos(math.radians(theta) / 2)
    h_lin = float(linear.ridge_height(s, lam))
    assert sol.ridge_height == pytest.approx(h_lin, rel=0.02)


def test_collapse_of_scaled_heights_at_s_100(solve):
    scaled = []
    for theta in (179.4, 120.0, 82.8):
        sol = solve(100.0, theta)
        scaled.append(sol.ridge_height / (2 * math.cos(math.radians(theta) / 2)))
    # measured: 0.790, 0.827, 0.898 (spread 13.6 %, see the issue note); sharper ridges rise
    # a little more than linear theory predicts
    assert scaled[0] < scaled[1] < scaled[2]
    assert max(scaled) / min(scaled) < 1.15


def test_thick_layer_x_log_x_regime(solve):
    """For s ≪ 1, h_r ≈ (γ/G) ln(1/s)/(2π)·…: growth exponent d ln h_r / d ln s → 1⁻."""
    h = [solve(s, 120.0).ridge_height for s in (1e-3, 1e-2)]
    slope = math.log(h[1] / h[0]) / math.log(10.0)
    assert 0.75 < slope < 1.0


def test_gent_saturates_below_neo_hookean(solve):
    s_values = (10.0, 100.0, 316.0)
    nh = [solve(s, 120.0).ridge_height for s in s_values]
    gent = [solve(s, 120.0, model="gent", I_m=10.0).ridge_height for s in s_values]
    assert gent[0] == pytest.approx(nh[0], rel=0.02)  # moderate strain: nearly Neo-Hookean
    assert gent[-1] < nh[-1]
    growth = np.diff(np.log(gent)) / np.diff(np.log(s_values))
    assert growth[1] < growth[0]


def test_convergence_order_and_error_estimate():
    """h_r at (120°, s = 1) under red refinement: fitted order, and at `default` the
    error is ≤ 1e-4 relative and bracketed by the error estimate."""
    base = softridge.PRESETS["default"]
    fine = Resolution("test-fine", base.elements_per_arm, base.ring_ratio, base.column_growth,
                      base.width_factor, base.refinements + 1, base.tip_fraction)
    ref = softridge.solve_ridge(1.0, 120.0, resolution=fine)
    h = np.array(ref.level_ridge_heights)
    err = np.abs(h[:-1] - h[-1])
    size = 2.0 ** -np.arange(err.size)
    order = np.polyfit(np.log(size), np.log(err), 1)[0]
    assert order > 2.0
    default = softridge.solve_ridge(1.0, 120.0, resolution="default")
    true_err = abs(default.ridge_height - ref.ridge_height)
    assert true_err / ref.ridge_height <= 1e-4
    assert default.error_estimate >= true_err


@pytest.mark.parametrize("s", [1.0, 100.0])
def test_domain_is_wide_enough(s):
    base = softridge.PRESETS["coarse"]
    wide = Resolution("wide", base.elements_per_arm, base.ring_ratio, base.column_growth,
                      2 * base.width_factor, base.refinements, base.tip_fraction)
    a = softridge.solve_ridge(s, 120.0, resolution="coarse")
    b = softridge.solve_ridge(s, 120.0, resolution=wide)
    assert b.mesh.width > 1.9 * a.mesh.width
    assert abs(a.ridge_height / b.ridge_height - 1) < 1e-5
