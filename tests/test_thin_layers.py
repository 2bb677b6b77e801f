"""Thin layers (Figs. hr and profiles b), coarse meshes: the 1/4 law up to s = 1e4, the
self-similar profile, the collapse of h_r γ_s/γ over θ_S, and why the isochoric
formulation is needed there."""


import jax.numpy as jnp
import numpy as np
import pytest

import softridge
from softridge import linear
from softridge.materials import NeoHookean

S_THIN = (100.0, 1e3, 1e4)


@pytest.fixture(scope="module")
def thin():
    """One coarse sweep in s at 120° (each scene warm-started from its neighbour)."""
    return softridge.sweep(s=S_THIN, theta_s=[120.0], outputs=("ridge_height", "profile"), resolution="coarse",
                           progress=False, workers=1)


def _h(ds, i):
    return float(ds["ridge_height"].isel(s=i, theta_s=0))


def test_quarter_power_law_up_to_s_1e4(thin):
    """d ln h_r/d ln s over [1e3, 1e4] is 0.25 ± 0.01 (linear theory: 0.257), and the error
    estimates bound the slope well inside that band."""
    assert (thin["converged"].values == 1).all()
    h = [_h(thin, i) for i in range(3)]
    err = thin["ridge_height_error"].isel(theta_s=0).values
    slope = np.log(h[2] / h[1]) / np.log(10.0)
    assert slope == pytest.approx(0.25, abs=0.01)  # measured: 0.2534
    worst = max(abs(np.log((h[2] + a * err[2]) / (h[1] - a * err[1])) / np.log(10.0) - slope) for a in (-1, 1))
    assert worst < 4e-4  # measured: 7.9e-5
    lin = np.asarray(linear.ridge_height(np.array([1e3, 1e4]), 1.0))
    assert slope == pytest.approx(np.log(lin[1] / lin[0]) / np.log(10.0), abs=0.01)  # measured: −0.0037
    # over [1e2, 1e3] the slope is steeper, as in linear theory (0.271)
    assert np.log(h[1] / h[0]) / np.log(10.0) > slope + 0.01  # measured: 0.2697 against 0.2534


def _scaled_profile(ds, i, grid):
    h = _h(ds, i)
    x = ds["profile_x"].isel(s=i, theta_s=0).values / h
    y = (ds["profile_y"].isel(s=i, theta_s=0).values - 1.0) / h
    return np.interp(grid, x, y)


def test_profiles_become_self_similar(thin):
    """Profiles scaled by h_r differ less between s = 1e3 and 1e4 than between 1e2 and 1e3."""
    grid = np.linspace(0.0, 2.0, 101)
    p = [_scaled_profile(thin, i, grid) for i in range(3)]
    thick_pair, thin_pair = np.abs(p[1] - p[0]).max(), np.abs(p[2] - p[1]).max()
    assert thin_pair < 0.6 * thick_pair  # measured: 0.39
    assert thin_pair < 0.01  # measured: 0.0042


def test_ridge_heights_collapse_over_theta_at_s_100(solve):
    """h_r γ_s/(γH) at s = 100 for θ_S = 179.4°, 120°, 82.8° lie within 10% of their mean."""
    scaled = np.array([solve(100.0, th).ridge_height / (2 * np.cos(np.radians(th) / 2)) for th in (179.4, 120.0, 82.8)])
    assert np.abs(scaled / scaled.mean() - 1.0).max() < 0.10  # measured: 0.071
    assert scaled[0] == pytest.approx(float(linear.ridge_height(100.0, 1.0)), rel=1e-4)  # 179.4°: linear (2.1e-5)


def _det_F_range(sol):
    m = sol.mesh
    F = np.eye(2) + np.einsum("eai,eqaj->eqij", sol.displacement[m.elements],
                              np.asarray(softridge.ridge.workspace(sol)[0].arrays.grad_N))
    J = np.linalg.det(F)
    return J.min(), J.max()


def test_isochoric_form_keeps_incompressibility_on_thin_layers(solve):
    """s = 1e3: both formulations converge to the same h_r, but the paper's W lets det F
    drift much further from 1 at the quadrature points (what stalls it at larger s)."""
    iso, old = solve(1e3, 120.0), solve(1e3, 120.0, material=NeoHookean(formulation="paper"))
    assert iso.material.formulation == "isochoric" and old.material.formulation == "paper"
    assert iso.ridge_height == pytest.approx(old.ridge_height, abs=iso.error_estimate + old.error_estimate)
    lo_iso, hi_iso = _det_F_range(iso)
    lo_old, hi_old = _det_F_range(old)
    assert 1.0 - lo_old > 5.0 * (1.0 - lo_iso)  # measured: min det F 0.211 (paper) against 0.907 (8.5×)
    assert lo_iso > 0.0  # admissible: the isochoric W needs det F > 0


def test_formulations_agree_at_s_1(solve):
    """At s = 1 the two discretisations converge to the same ridge within their error estimates."""
    iso = solve(1.0, 120.0, resolution="default")
    paper = softridge.solve_ridge(1.0, 120.0, NeoHookean(formulation="paper"), resolution="default")
    assert abs(iso.ridge_height - paper.ridge_height) <= iso.error_estimate + paper.error_estimate
    assert jnp.isfinite(iso.pressure).all()


def test_beta_error_estimate_covers_a_finer_tip_on_a_thin_layer(solve):
    """s = 100, 82.8°, default: thin layers grade their tip as s = 10 does
    (`TIP_GRADING_S_MAX`), so at n = 0.75 the first sample line lies outside the
    self-similar tip region and β still moves when the tip elements shrink 8× (a smaller
    tip_fraction) — by more than the tip part used to say. The estimate covers that move;
    h_r does not see the tip."""
    import dataclasses

    from softridge.resolution import get_resolution, tip_element_size

    sol = solve(100.0, 82.8, resolution="default")
    p = get_resolution("default")
    finer = dataclasses.replace(p, tip_fraction=p.tip_fraction / 8)
    ref = solve(100.0, 82.8, resolution=finer)
    assert ref.mesh.min_tip_element_size() == pytest.approx(tip_element_size(sol.scene, p) / 8, rel=1e-9)
    ns = (0.5, 0.75)
    b, b_ref = (softridge.beta(x.scene, ns, solution=x) for x in (sol, ref))
    moved = np.abs(np.array(b.beta) - b_ref.beta)
    assert np.all(moved <= np.array(b.error_estimate))  # measured: 4.5e-4 ≤ 6.2e-3, 0.072 ≤ 0.30
    assert moved[1] > 0.01 * b.beta[1]  # measured: 1.9 % (the move is real, not round-off)
    assert sol.ridge_height == pytest.approx(ref.ridge_height, abs=1e-6)  # measured: < 5e-7
