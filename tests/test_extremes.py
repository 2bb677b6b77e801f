"""The edges of the accepted input (issue 17): θ_S within 1e-5 of 180° (the ridge becomes
linear theory, nothing turns NaN), a solid angle sharper than 82.8°, and s at the bounds
1e-8 and 1e5 of the accepted range.

Coarse meshes; scenes shared with other tests come from the `solve` fixture. s = 1e5 is
checked at the input boundary only: its coarse mesh has 100,557 P2 nodes (4.6× those of
s = 1e4) and a solve did not finish in 400 s on the 2-core CI machine (2026-12-15); the
thinnest layer solved in the suite is s = 1e4 (tests/test_thin_layers.py).
"""

import numpy as np
import pytest

import softridge
from softridge import linear
from softridge.angles import surface_energy_ratio
from softridge.scene import S_RANGE, Scene, check_s

NEARLY_FLAT = 180.0 - 1e-5  # γ/γ_s = 2 cos(θ_S/2) = 1.75e-7


def _gamma_ratio(theta):
    return float(surface_energy_ratio(theta))


def test_nearly_flat_ridge_is_linear_theory(solve):
    sol = solve(1.0, NEARLY_FLAT)
    assert sol.converged
    assert np.isfinite(sol.displacement).all() and np.isfinite(sol.pressure).all()
    h_lin = float(linear.ridge_height(1.0, _gamma_ratio(NEARLY_FLAT)))
    # measured: h_r/h_lin − 1 = −1.65e-4 (the coarse mesh's error), estimate 2.0e-3 of h_r
    assert abs(sol.ridge_height - h_lin) <= sol.error_estimate
    # the response is linear in the load: h_r/(γ/γ_s) as at 179.4°, up to the nonlinear
    # correction there (measured: 1.74e-4)
    per_load = sol.ridge_height / _gamma_ratio(NEARLY_FLAT)
    assert per_load == pytest.approx(solve(1.0, 179.4).ridge_height / _gamma_ratio(179.4), rel=5e-4)
    # the tip is the Neumann angle, no NaN at γ → 0 (measured: 6.4e-10°, chords ≤ 1.1e-8°)
    assert abs(sol.tip_angle - NEARLY_FLAT) < 5e-9
    chords, _ = sol.chord_angles(3)
    assert np.all(np.abs(chords - NEARLY_FLAT) < 5e-8)
    res = softridge.beta(1.0, NEARLY_FLAT, [0.25, 0.5], solution=sol)
    assert np.isfinite(res.beta).all() and np.isfinite(res.error_estimate).all()
    # measured: |β − β̂| = 0.50 (n = 0.25) and 0.77 (n = 0.5) of the error estimate
    for b, bl, err in zip(res.beta, res.beta_linear, res.error_estimate, strict=True):
        assert abs(b - bl) <= err, (b, bl, err)


def test_flat_surface_itself_is_refused():
    with pytest.raises(ValueError, match=r"^theta_s must lie in the open interval \(0°, 180°\), got 180\.0°$"):
        softridge.solve_ridge(1.0, 180.0, resolution="coarse")


def test_angle_sharper_than_82_8(solve):
    """θ_S = 70° (γ/γ_s = 1.64) at s = 1: converges, the tip is at the Neumann angle within
    what the coarse mesh resolves, and the ridge is higher than at 82.8° and 120°."""
    sol = solve(1.0, 70.0)
    assert sol.converged and np.isfinite(sol.displacement).all()
    assert abs(sol.tip_angle - 70.0) < 0.1  # measured: 0.018°
    chords, d = sol.chord_angles(3)
    assert np.all(np.abs(chords - 70.0) < 0.6)  # measured: 0.11°, 0.21°, 0.30°
    assert np.all(np.diff(np.abs(chords - 70.0)) > 0)  # closer to θ_S nearer the tip
    # measured h_r: 0.290 (70°), 0.260 (82.8°), 0.165 (120°)
    assert sol.ridge_height > solve(1.0, 82.8).ridge_height > solve(1.0, 120.0).ridge_height
    assert sol.error_estimate < 5e-3 * sol.ridge_height  # measured: 2.4e-3


def test_s_bounds_are_accepted_and_refused_beyond():
    assert S_RANGE == (1e-8, 1e5)
    assert check_s(1e-8) == 1e-8 and check_s(1e5) == 1e5
    assert Scene(1e5, 120.0).s == 1e5 and Scene(1e-8, 120.0).s == 1e-8
    rule = r"^s \(= γ_s/\(GH\)\) must lie in \[1e-08, 100000\] \(tested range 1e-3 … 1e4\), got "
    for bad, shown in ((0.99e-8, r"9\.9e-09$"), (1.01e5, r"101000\.0$")):
        with pytest.raises(ValueError, match=rule + shown):
            softridge.solve_ridge(bad, 120.0, resolution="coarse")
        with pytest.raises(ValueError, match=rule + shown):
            softridge.beta_value(bad, 120.0, 0.25, resolution="coarse")


def test_thinnest_accepted_s_solves(solve):
    """s = 1e-8 (a layer 1e8 elastocapillary lengths thick): linear theory's thick-layer
    h_r within the error estimate, the tip at the Neumann angle."""
    sol = solve(1e-8, 120.0)
    assert sol.converged and np.isfinite(sol.displacement).all() and np.isfinite(sol.pressure).all()
    h_lin = float(linear.ridge_height(1e-8, 1.0))
    # measured: h_r/h_lin − 1 = +1.1e-3, estimate 7.9e-3 of h_r
    assert abs(sol.ridge_height - h_lin) <= sol.error_estimate
    assert abs(sol.tip_angle - 120.0) < 0.2  # measured: 0.067°


def test_gent_at_its_extensibility_limit_is_refused_with_the_reason():
    """Gent I_m = 1 on a thin layer (s = 1e3, 120°): the column under the contact line
    stretches to the law's limit (b² + b⁻² − 2 < I_m on the symmetry axis: b < 1.618), the
    load path stalls there, and the SolverError says so: the strain margin at the last
    equilibrium, its ridge height, and the bound h_r < (b_max − 1) H it cannot pass."""
    with pytest.raises(softridge.SolverError) as info:
        softridge.solve_ridge(1e3, 120.0, model="gent", I_m=1.0, resolution="coarse")
    d = info.value.diagnostics
    assert d["load_reached"] == pytest.approx(0.650, abs=0.02)  # measured: 0.6504
    assert 0.0 < d["strain_margin"] < 1e-3  # measured: 1.0e-4
    assert d["ridge_height_bound"] == pytest.approx((1 + 5**0.5) / 2 - 1, rel=1e-12)
    assert 0.7 * d["ridge_height_bound"] < d["ridge_height_reached"] < d["ridge_height_bound"]  # measured: 0.491
    assert "extensibility limit" in str(info.value) and "h_r < 0.618" in str(info.value)


def test_a_strain_locked_gent_layer_opens_the_wedge_beyond_neumann():
    """Neumann's angle holds where the bulk cannot carry a point force. A Gent layer held
    at its extensibility limit can (its stiffness diverges there): at I_m = 1, s = 10,
    θ_S = 82.8° the strain margin 1 − I/I_m is 5e-4 and the tip angle converges under
    refinement to about 85.6°, not to θ_S (coarse 86.00°, default 85.68°, fine 85.65°);
    at I_m = 2 (margin 0.09) Neumann holds again (82.84°)."""
    tips = []
    for resolution in ("coarse", "default"):
        sol = softridge.solve_ridge(10.0, 82.8, model="gent", I_m=1.0, resolution=resolution)
        margin = softridge.ridge.strain_margin(sol)
        assert 0.0 < margin < softridge.ridge.STRAIN_LIMIT_MARGIN  # measured: 5.2e-4, 5.9e-4
        tips.append(sol.tip_angle)
    assert min(tips) > 82.8 + 2.5  # measured: 86.00°, 85.68°
    assert abs(tips[1] - tips[0]) < 0.15 * (tips[1] - 82.8)  # converging to a wider wedge: 0.33° against 2.9°
    free = softridge.solve_ridge(10.0, 82.8, model="gent", I_m=2.0, resolution="coarse")
    assert abs(free.tip_angle - 82.8) < 0.1  # measured: 0.038°
