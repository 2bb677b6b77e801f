"""The Yeoh solid: closed forms, validation, and the whole pipeline (solve, β, gradients, fit).

Tolerances are small multiples of what was measured (noted beside each).
"""

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import softridge
from softridge.dissipation import beta_from_displacement, line_sampling
from softridge.materials import MATERIALS, NeoHookean, Yeoh, as_material, material_from_dict
from softridge.ridge import solution_for
from softridge.scene import as_scene

softridge.enable_x64()

C2, C3 = 0.5, 0.1
FORMULATIONS = ("isochoric", "paper")


# ---------------------------------------------------------------- closed forms


@pytest.mark.parametrize("formulation", FORMULATIONS)
@pytest.mark.parametrize("gamma", [0.1, 0.5, 1.3])
def test_simple_shear_energy_and_stress(formulation, gamma):
    """F = [[1, γ], [0, 1]]: det F = 1, I = γ², W = ½γ² + c2 γ⁴ + c3 γ⁶, ∂W/∂γ = γ + 4c2 γ³ + 6c3 γ⁵."""
    m = Yeoh(C2, C3, formulation=formulation)
    p = m.rest_pressure

    def W(g):
        return m.energy_density(jnp.array([[1.0, g], [0.0, 1.0]]), p)

    exact = 0.5 * gamma**2 + C2 * gamma**4 + C3 * gamma**6
    shear = gamma + 4 * C2 * gamma**3 + 6 * C3 * gamma**5
    assert float(W(gamma)) == pytest.approx(exact, rel=1e-13)  # measured ≤ 2.2e-14
    assert float(jax.grad(W)(gamma)) == pytest.approx(shear, rel=1e-14)  # measured ≤ 8e-16


@pytest.mark.parametrize("formulation", FORMULATIONS)
@pytest.mark.parametrize("lam", [1.1, 1.7, 0.6])
def test_uniaxial_plane_strain_cauchy_stress(formulation, lam):
    """F = diag(λ, 1/λ): σ11 − σ22 = 2 W'(I)(λ² − λ⁻²), σ = (∂W/∂F) Fᵀ (det F = 1)."""
    m = Yeoh(C2, C3, formulation=formulation)
    F = jnp.diag(jnp.array([lam, 1.0 / lam]))
    sigma = jax.grad(m.energy_density)(F, m.rest_pressure) @ F.T
    I = lam**2 + lam**-2 - 2.0
    dW = 0.5 + 2 * C2 * I + 3 * C3 * I**2
    exact = 2.0 * dW * (lam**2 - lam**-2)
    assert float(sigma[0, 0] - sigma[1, 1]) == pytest.approx(exact, rel=1e-14)  # measured ≤ 3.2e-16
    assert float(sigma[0, 1]) == 0.0 and float(sigma[1, 0]) == 0.0


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_zero_coefficients_are_neo_hookean(formulation):
    rng = np.random.default_rng(0)
    nh, y0 = NeoHookean(formulation=formulation), Yeoh(0.0, 0.0, formulation=formulation)
    for _ in range(5):
        F = jnp.eye(2) + 0.3 * jnp.asarray(rng.standard_normal((2, 2)))
        p = float(rng.standard_normal())
        a, b = float(nh.energy_density(F, p)), float(y0.energy_density(F, p))
        assert abs(a - b) <= 1e-15 * max(1.0, abs(a))  # measured 0
        ga, gb = jax.grad(nh.energy_density)(F, p), jax.grad(y0.energy_density)(F, p)
        assert np.allclose(ga, gb, rtol=1e-15, atol=1e-15)


def test_stiffens_and_is_stress_free_at_rest():
    m = Yeoh(C2, C3)
    assert float(m.strain_energy(0.0)) == 0.0
    assert float(jax.grad(m.strain_energy)(0.0)) == 0.5  # G is the shear modulus
    for I in (0.1, 1.0, 3.0):
        assert float(m.strain_energy(I)) > float(NeoHookean().strain_energy(I))


# ---------------------------------------------------------------- validation and registry


@pytest.mark.parametrize("c2, c3, bad", [
    (-0.1, 0.1, "c2"),
    (0.5, -1e-9, "c3"),
    (math.nan, 0.1, "c2"),
    (0.5, math.inf, "c3"),
    (True, 0.1, "c2"),
    ("0.5", 0.1, "c2"),
    (0.5, None, "c3"),
])
def test_bad_parameters_are_rejected(c2, c3, bad):
    with pytest.raises(ValueError, match=rf"^yeoh: {bad} must be"):
        Yeoh(c2, c3).checked()
    with pytest.raises(ValueError, match=rf"yeoh: {bad} must be"):
        as_scene(1.0, 120.0, Yeoh(c2, c3))


def test_zero_is_admitted_and_values_become_floats():
    m = Yeoh(0, np.float32(0.25)).checked()
    assert m.parameters == {"c2": 0.0, "c3": 0.25}
    assert type(m.c2) is float and type(m.c3) is float


def test_registry_and_as_material():
    assert MATERIALS["yeoh"] is Yeoh
    assert "yeoh" in softridge.materials.MODELS and "Yeoh" in softridge.materials.__all__
    with pytest.raises(ValueError, match=r"model 'yeoh' needs c2, c3"):
        as_material(model="yeoh")
    with pytest.raises(ValueError, match="I_m applies only"):
        as_material(model="yeoh", I_m=10.0)
    m = Yeoh(C2, C3, formulation="paper")
    assert as_material(m) == m
    assert as_material(Yeoh(C2, C3), formulation="paper") == m
    assert m.to_dict() == {"name": "yeoh", "formulation": "paper", "c2": C2, "c3": C3}
    assert material_from_dict(m.to_dict()) == m
    with pytest.raises(ValueError, match="yeoh: c2 must be"):
        material_from_dict({"name": "yeoh", "c2": -1.0, "c3": 0.0})


def test_is_a_pytree_of_its_two_parameters():
    m = Yeoh(C2, C3, formulation="paper")
    leaves, treedef = jax.tree_util.tree_flatten(m)
    assert leaves == [C2, C3]
    assert jax.tree_util.tree_unflatten(treedef, leaves) == m
    g = jax.grad(lambda mm: mm.strain_energy(2.0))(Yeoh(C2, C3))
    assert isinstance(g, Yeoh)
    assert float(g.c2) == pytest.approx(4.0) and float(g.c3) == pytest.approx(8.0)


# ---------------------------------------------------------------- the pipeline (coarse, s = 1, θ_S = 120°)


@pytest.fixture(scope="module")
def cache():
    """This module's own solver cache (independent of what other test modules solved)."""
    return softridge.SolverCache()


def test_ridge_zero_coefficients_equal_neo_hookean_and_stiffening_lowers_it(cache):
    nh = softridge.solve_ridge(1.0, 120.0, resolution="coarse", cache=cache)
    y0 = softridge.solve_ridge(1.0, 120.0, Yeoh(0.0, 0.0), resolution="coarse", cache=cache)
    y = softridge.solve_ridge(1.0, 120.0, Yeoh(C2, C3), resolution="coarse", cache=cache)
    assert y0.ridge_height == pytest.approx(nh.ridge_height, rel=1e-10)  # measured 1.0e-15
    # measured h_r: Neo-Hookean 0.165109, Yeoh(0.5, 0.1) 0.156110 (−5.4 %)
    assert y.ridge_height < 0.97 * nh.ridge_height
    assert abs(y.tip_angle - 120.0) < 0.05  # measured 120.0048°
    assert y.converged and y0.converged


def test_beta_is_finite_and_positive(cache):
    res = softridge.beta(1.0, 120.0, 0.25, Yeoh(C2, C3), resolution="coarse", cache=cache)
    b = float(np.ravel(res.beta)[0])
    assert np.isfinite(b) and b > 0.0  # measured 0.127493


def test_material_gradient_matches_central_differences(cache):
    m = Yeoh(C2, C3)
    g = jax.grad(softridge.beta_value, argnums=3)(1.0, 120.0, 0.25, m, resolution="coarse", cache=cache)
    assert isinstance(g, Yeoh)
    sol, _ = solution_for(as_scene(1.0, 120.0, m), "coarse", cache)
    ls = line_sampling(sol, "coarse")

    def beta(sol):
        return float(beta_from_displacement(sol.displacement, ls, sol.s, sol.scene.gamma_ratio, 0.25))

    h = 1e-4
    for name in ("c2", "c3"):
        x = getattr(m, name)
        plus = softridge.resolve_ridge(sol, material=dataclasses.replace(m, **{name: x + h}), cache=cache)
        minus = softridge.resolve_ridge(sol, material=dataclasses.replace(m, **{name: x - h}), cache=cache)
        fd = (beta(plus) - beta(minus)) / (2 * h)
        # measured: ∂β/∂c2 = −0.0188458, ∂β/∂c3 = −0.00359036, relative to FD 2.3e-9, 2.4e-9
        assert float(getattr(g, name)) == pytest.approx(fd, rel=1e-5), name
        assert float(getattr(g, name)) < 0.0  # a stiffer solid dissipates less


def test_fit_recovers_n_and_c2_from_library_data():
    """No noise: the fit lands on the parameters that made the data, to round-off.

    The loss has a second, genuine minimum at (n, c2) = (0.4164, 15.34), loss 1.3e-5 (n and c2
    correlate at 0.987 over s ∈ [1, 100]). Fitting c2 in log (an earlier choice) let the first
    trust-region step from (0.4, 1) overshoot into it; c2 is now fitted as it is, with its
    range c2 ≥ 0 as a bound, and the default method reaches the true minimum.
    """
    cache = softridge.SolverCache()
    s = np.array([1.0, 10.0, 100.0])
    truth = Yeoh(C2, C3)
    data = np.array([float(softridge.beta_value(si, 120.0, 0.3, truth, resolution="coarse", cache=cache))
                     for si in s])
    fit = softridge.fit_beta((s, data), fit=("n", "c2"), theta_s=120.0, material=Yeoh(1.0, C3), n=0.4,
                             resolution="coarse", cache=cache)
    print(f"\nYeoh fit: {fit.summary()}")
    assert fit.converged
    assert fit.estimates["c3"] == C3  # held fixed
    for name, true in (("n", 0.3), ("c2", C2)):
        err, se = abs(fit.estimates[name] - true), fit.standard_errors[name]
        # measured (default trust region, c2 ≥ 0 as a bound): n 0.3 − 5.5e-12 ± 2.8e-11,
        # c2 0.5 − 2.9e-10 ± 6.8e-10; a round-off floor of 1e-12 relative keeps the 2 σ test
        # meaningful when σ itself is round-off
        assert err <= 2.0 * se + 1e-12 * true, name
        assert err <= 3e-9 * true, name
        assert 0.0 < se < 1e-8 * true, name
    # cost (measured: 12 evaluations, 36 warm re-solves, 0 cold solves)
    assert fit.cold_solves == 0  # the data generation solved these scenes
    assert fit.evaluations <= 15 and fit.warm_solves <= 45
    assert fit.loss < 1e-19
