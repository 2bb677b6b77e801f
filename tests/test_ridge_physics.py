"""Physics of the static ridge on coarse meshes (fine-mesh numbers: see the benchmarks)."""

import math

import numpy as np
import pytest

import softridge
from softridge import linear
from softridge.resolution import Resolution

# (tip tolerance, chord tolerance) in degrees, coarse mesh at s = 1. Measured: 120°: tip
# 0.0039°, chords 0.036°, 0.068°, 0.096°; 82.8°: tip 0.012°, chords 0.085°, 0.158°, 0.223°
TIP_TOLERANCE = {120.0: (0.02, 0.2), 82.8: (0.05, 0.45)}


@pytest.mark.parametrize("theta", [120.0, 82.8])
def test_tip_angle_is_the_neumann_angle(solve, theta):
    sol = solve(1.0, theta)
    tip_tol, chord_tol = TIP_TOLERANCE[theta]
    assert abs(sol.tip_angle - theta) < tip_tol
    # the chords to the first surface vertices approach the same angle towards the tip
    chords, d = sol.chord_angles(3)
    assert np.all(np.abs(chords - theta) < chord_tol)
    assert np.all(np.diff(np.abs(chords - theta)) > 0) and np.all(np.diff(d) > 0)


@pytest.mark.parametrize("s", [0.01, 0.1, 1.0, 10.0, 100.0])
def test_linear_limit_of_ridge_height(solve, s):
    theta = 179.4
    sol = solve(s, theta)
    lam = 2 * math.cos(math.radians(theta) / 2)
    h_lin = float(linear.ridge_height(s, lam))
    # measured |h_r/h_lin − 1|: 5.8e-4, 3.5e-4, 8.7e-6, 5.8e-5, 2.1e-5 for s = 0.01 … 100
    # (the coarse mesh's error estimates are 6e-3 … 6e-5 of h_r)
    assert sol.ridge_height == pytest.approx(h_lin, rel=2e-3)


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
    """For s ≪ 1, h_r ≈ (γ/G) ln(1/s)/(2π)·…: growth exponent d ln h_r / d ln s → 1⁻,
    that of the x ln x law of linear theory."""
    h = [solve(s, 120.0).ridge_height for s in (1e-3, 1e-2)]
    slope = math.log(h[1] / h[0]) / math.log(10.0)
    lin = [float(linear.ridge_height(s, 1.0)) for s in (1e-3, 1e-2)]
    lin_slope = math.log(lin[1] / lin[0]) / math.log(10.0)
    assert slope < 1.0
    assert abs(slope - lin_slope) < 5e-3  # measured: 0.8350 against linear theory's 0.8336


def test_gent_saturates_below_neo_hookean(solve):
    s_values = (10.0, 100.0, 316.0)
    nh = [solve(s, 120.0).ridge_height for s in s_values]
    gent = [solve(s, 120.0, model="gent", I_m=10.0).ridge_height for s in s_values]
    assert gent[0] == pytest.approx(nh[0], rel=0.02)  # moderate strain: nearly Neo-Hookean (measured: −1.0 %)
    assert gent[-1] < 0.9 * nh[-1]  # measured: 0.852
    growth = np.diff(np.log(gent)) / np.diff(np.log(s_values))
    assert growth[1] < 0.8 * growth[0]  # measured: 0.190 against 0.282


def test_convergence_order_and_error_estimate(solve):
    """h_r at (120°, s = 1) under red refinement: fitted order, and at `default` the
    error is ≤ 3e-5 relative and bracketed by the error estimate, which is not a blanket bound."""
    base = softridge.PRESETS["default"]
    fine = Resolution("test-fine", base.elements_per_arm, base.ring_ratio, base.column_growth,
                      base.width_factor, base.refinements + 1, base.tip_fraction)
    ref = softridge.solve_ridge(1.0, 120.0, resolution=fine)
    h = np.array(ref.level_ridge_heights)
    err = np.abs(h[:-1] - h[-1])
    size = 2.0 ** -np.arange(err.size)
    order = np.polyfit(np.log(size), np.log(err), 1)[0]
    assert order > 3.5  # measured: 3.82 (pairwise 3.84, 3.79)
    default = solve(1.0, 120.0, resolution="default")
    true_err = abs(default.ridge_height - ref.ridge_height)
    assert true_err / ref.ridge_height <= 3e-5  # measured: 1.15e-5
    # measured: estimate 2.42e-5 against a true error of 1.89e-6 (12.8×)
    assert true_err <= default.error_estimate <= 30 * true_err


@pytest.mark.parametrize("s", [1.0, 100.0])
def test_domain_is_wide_enough(solve, s):
    base = softridge.PRESETS["coarse"]
    wide = Resolution("wide", base.elements_per_arm, base.ring_ratio, base.column_growth,
                      2 * base.width_factor, base.refinements, base.tip_fraction)
    a = solve(s, 120.0)  # coarse, shared with the tests above
    b = softridge.solve_ridge(s, 120.0, resolution=wide)
    assert b.mesh.width > 1.9 * a.mesh.width
    assert abs(a.ridge_height / b.ridge_height - 1) < 1e-11  # measured: 5.1e-13 (s = 1), 2.6e-12 (s = 100)
