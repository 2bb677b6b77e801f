"""Dissipation β (eq. beta_num): elastic check, linear limit, interfaces, bad input."""

import json

import numpy as np
import pytest

from softridge import beta, dissipation_fields, linear
from softridge.cli import main
from softridge.dissipation import beta_from_displacement, line_sampling


def test_elastic_power_density_integrates_to_zero(solve):
    """n = 0 (Fig. dissipation a): stored and released power cancel, |∫α| ≤ 1e-3 ∫|α|."""
    sol = solve(1.0, 120.0, resolution="coarse")
    ls = line_sampling(sol, "coarse")
    total = float(beta_from_displacement(sol.displacement, ls, sol.s, 1.0, 0.0))
    f = dissipation_fields(sol, 0.0, sampling="coarse")
    rows = zip(ls.y_weights[0], f.power_density, f.X, strict=True)
    absolute = sum(w * np.trapezoid(np.abs(a), x) for w, a, x in rows)
    assert absolute > 0.01
    assert abs(total) <= 1e-3 * absolute


@pytest.mark.parametrize("s", [0.01, 1.0, 100.0])
def test_linear_limit(solve, s):
    """θ_S = 179.4° (Fig. beta_lec_n a): β/β̂ = 1 within 1% for n from 0.1 to 0.75, one solve per s."""
    sol = solve(s, 179.4, resolution="default")
    res = beta(s, 179.4, [0.1, 0.25, 0.5, 0.75], solution=sol, sampling="coarse")
    ratio = np.array(res.beta) / np.array(res.beta_linear)
    assert np.all(np.abs(ratio - 1.0) < 0.01), ratio


def test_extreme_exponents_stay_accurate(solve):
    """n → 0 (β → 0 linearly) and n → 1 (Γ(1 − n) and β̂_∞ ∝ 1/(1 − n) blow up): at 179.4° the
    linear theory holds, and β meets it within its own error estimate (and within 1%)."""
    sol = solve(1.0, 179.4, resolution="default")
    res = beta(1.0, 179.4, [0.01, 0.99], solution=sol)
    for b, bl, err in zip(res.beta, res.beta_linear, res.error_estimate, strict=True):
        assert abs(b - bl) < err and abs(b / bl - 1.0) < 0.01, (b, bl, err)


def test_large_deformation_exceeds_linear_at_120(solve):
    """At θ_S = 120°, s = 1 large deformation raises β above linear theory (Fig. beta_lec_n b),
    and the error estimate is small against that difference."""
    sol = solve(1.0, 120.0, resolution="default")
    res = beta(1.0, 120.0, 0.25, solution=sol)
    assert res.beta[0] > 1.03 * res.beta_linear[0]
    assert res.error_estimate[0] < 0.3 * (res.beta[0] - res.beta_linear[0])


def test_beta_differentiable_in_n(solve):
    import jax

    sol = solve(1.0, 120.0, resolution="coarse")
    ls = line_sampling(sol, "coarse")

    def f(n):
        return beta_from_displacement(sol.displacement, ls, sol.s, 1.0, n)

    g = float(jax.grad(f)(0.4))
    fd = (float(f(0.4 + 1e-5)) - float(f(0.4 - 1e-5))) / 2e-5
    assert g == pytest.approx(fd, rel=1e-6)


@pytest.mark.parametrize("n", [0.0, 1.0, -0.2, float("nan"), "x"])
def test_bad_n(solve, n):
    sol = solve(1.0, 120.0, resolution="coarse")
    with pytest.raises(ValueError, match="n"):
        beta(1.0, 120.0, n, solution=sol)


def test_solution_mismatch(solve):
    sol = solve(1.0, 120.0, resolution="coarse")
    with pytest.raises(ValueError, match="solution is for"):
        beta(2.0, 120.0, 0.25, solution=sol)


def test_previous_level_survives_save_load(solve, tmp_path):
    from softridge import RidgeSolution

    sol = solve(1.0, 120.0, resolution="coarse")
    back = RidgeSolution.load(sol.save(tmp_path / "r.npz"))
    np.testing.assert_array_equal(back.previous_displacement, sol.previous_displacement)


def test_cli_linear_json(capsys):
    assert main(["linear", "--s", "1", "--n", "0.25", "--theta", "120", "--json"]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["beta_hat"] == pytest.approx(float(linear.beta_hat(1.0, 0.25, 1.0)), rel=1e-12)
    assert {"beta_hat", "beta_hat_inf", "ridge_height"} <= out.keys()


def test_cli_beta_bad_n_exit_code(capsys):
    assert main(["beta", "--s", "1", "--theta", "120", "--n", "1.5"]) == 2
    assert "n must lie" in capsys.readouterr().err
