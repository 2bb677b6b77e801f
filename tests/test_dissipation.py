"""Dissipation β (eq. beta_num): elastic check, linear limit, interfaces, bad input."""

import json

import numpy as np
import pytest

from softridge import beta, dissipation_fields, linear
from softridge.cli import main
from softridge.dissipation import beta_from_displacement, line_sampling


def test_elastic_power_density_integrates_to_zero(solve):
    """n = 0 (Fig. dissipation a): stored and released power cancel, |∫α| ≤ 5e-5 ∫|α|."""
    sol = solve(1.0, 120.0, resolution="coarse")
    ls = line_sampling(sol, "coarse")
    total = float(beta_from_displacement(sol.displacement, ls, sol.s, 1.0, 0.0))
    f = dissipation_fields(sol, 0.0, sampling="coarse")
    rows = zip(ls.y_weights[0], f.power_density, f.X, strict=True)
    absolute = sum(w * np.trapezoid(np.abs(a), x) for w, a, x in rows)
    assert absolute > 0.01  # measured: 0.126
    assert abs(total) <= 5e-5 * absolute  # measured: 1.5e-5


@pytest.mark.parametrize("s", [0.01, 1.0, 100.0])
def test_linear_limit(solve, s):
    """θ_S = 179.4° (Fig. beta_lec_n a): β/β̂ = 1 within 1% for n from 0.1 to 0.75, one solve per s."""
    sol = solve(s, 179.4, resolution="default")
    res = beta(s, 179.4, [0.1, 0.25, 0.5, 0.75], solution=sol, sampling="coarse")
    ratio = np.array(res.beta) / np.array(res.beta_linear)
    # measured max |β/β̂ − 1|: 2.9e-3 (s = 0.01), 8.8e-3 (s = 1, n = 0.1), 4.3e-3 (s = 100)
    assert np.all(np.abs(ratio - 1.0) < 0.01), ratio


def test_extreme_exponents_stay_accurate(solve):
    """n → 0 (β → 0 linearly) and n → 1 (Γ(1 − n) and β̂_∞ ∝ 1/(1 − n) blow up): at 179.4° the
    linear theory holds, and β meets it within its own error estimate (and within 0.5 %)."""
    sol = solve(1.0, 179.4, resolution="default")
    res = beta(1.0, 179.4, [0.01, 0.99], solution=sol)
    for b, bl, err in zip(res.beta, res.beta_linear, res.error_estimate, strict=True):
        # measured: |β − β̂| = 0.79 err, β/β̂ − 1 = −1.3e-3 (n = 0.01); 0.43 err, −2.2e-3 (n = 0.99)
        assert abs(b - bl) < err and abs(b / bl - 1.0) < 5e-3, (b, bl, err)


def test_large_deformation_exceeds_linear_at_120(solve):
    """At θ_S = 120°, s = 1 large deformation raises β above linear theory (Fig. beta_lec_n b),
    and the error estimate is small against that difference."""
    sol = solve(1.0, 120.0, resolution="default")
    res = beta(1.0, 120.0, 0.25, solution=sol)
    assert res.beta[0] > 1.06 * res.beta_linear[0]  # measured: 1.088
    assert res.error_estimate[0] < 0.03 * (res.beta[0] - res.beta_linear[0])  # measured: 0.010


def test_beta_differentiable_in_n(solve):
    import jax

    sol = solve(1.0, 120.0, resolution="coarse")
    ls = line_sampling(sol, "coarse")

    @jax.jit  # one compilation for the three values (eager dispatch compiles op by op)
    def f(n):
        return beta_from_displacement(sol.displacement, ls, sol.s, 1.0, n)

    g = float(jax.jit(jax.grad(f))(0.4))
    fd = (float(f(0.4 + 1e-5)) - float(f(0.4 - 1e-5))) / 2e-5
    assert g == pytest.approx(fd, rel=2e-9)  # measured: 4.2e-10


@pytest.mark.parametrize("n, match", [
    (0.0, r"^n must lie in the open interval \(0, 1\), got 0\.0$"),
    (1.0, r"^n must lie in the open interval \(0, 1\), got 1\.0$"),
    (-0.2, r"^n must lie in the open interval \(0, 1\), got -0\.2$"),
    (float("nan"), r"^n \(Chasset–Thirion exponent\) must be finite, got nan$"),
    ("x", r"^n \(Chasset–Thirion exponent\) must be a real number, got 'x'$"),
])
def test_bad_n(solve, n, match):
    sol = solve(1.0, 120.0, resolution="coarse")
    with pytest.raises(ValueError, match=match):
        beta(1.0, 120.0, n, solution=sol)


def test_solution_mismatch(solve):
    sol = solve(1.0, 120.0, resolution="coarse")
    with pytest.raises(ValueError, match=r"^solution is for \{'s': 1\.0, 'theta_s': 120\.0, .*\}, "
                                         r"not for \{'s': 2\.0, 'theta_s': 120\.0, "):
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


def _smooth_field(X, Y):
    u = np.stack([0.1 * np.sin(2 * X) * Y**2 + 0.05 * np.cos(X * Y),
                  0.2 * np.cos(Y) * np.sin(X) + 0.03 * np.exp(Y) * X], 1)
    F = np.stack([np.stack([1 + 0.2 * np.cos(2 * X) * Y**2 - 0.05 * Y * np.sin(X * Y),
                            0.2 * np.sin(2 * X) * Y - 0.05 * X * np.sin(X * Y)], -1),
                  np.stack([0.2 * np.cos(Y) * np.cos(X) + 0.03 * np.exp(Y),
                            1 - 0.2 * np.sin(Y) * np.sin(X) + 0.03 * np.exp(Y) * X], -1)], -2)
    return u, F


def test_patch_recovery_is_exact_for_quadratics_and_second_order():
    """The recovered F reproduces any quadratic displacement exactly, and converges at
    second order (np.polyfit of log max error against log h) for a smooth field."""
    import jax.numpy as jnp

    from softridge.dissipation import recovery
    from softridge.mesh import graded_mesh, refine

    m = graded_mesh(0.05, 2.0, 2, np.array([0.5, 1.0, 1.0]))
    X, Y = m.nodes.T
    off_axis = X > 0  # on X = 0 the recovery takes the mirror symmetry (next test)
    u = np.stack([0.3 * X**2 + 0.1 * X * Y - 0.2 * Y, 0.2 * Y**2 - 0.1 * X * Y + 0.4 * X], 1)
    F = np.stack([np.stack([1 + 0.6 * X + 0.1 * Y, 0.1 * X - 0.2], -1),
                  np.stack([-0.1 * Y + 0.4, 1 + 0.4 * Y - 0.1 * X], -1)], -2)
    error = np.abs(np.asarray(recovery(m).nodal_F(jnp.asarray(u))) - F)[off_axis]
    assert error.max() < 3e-14  # measured: 7.0e-15
    h, err = [], []
    for _ in range(4):
        m = refine(m)
        u, F = _smooth_field(*m.nodes.T)
        h.append(m.element_sizes().max())
        err.append(np.abs(np.asarray(recovery(m).nodal_F(jnp.asarray(u))) - F)[m.nodes[:, 0] > 0].max())
    # measured: 2.010 (pairwise 2.07, 1.97, 2.00)
    assert np.polyfit(np.log(h), np.log(err), 1)[0] == pytest.approx(2.0, abs=0.05)


def test_patch_recovery_keeps_the_mirror_symmetry_on_the_axis():
    """On X = 0 the recovered F_XY, F_YX are 0 (odd in X) whatever the field; a quadratic
    field of the ridge's symmetry (u_X odd, u_Y even in X) is then reproduced everywhere."""
    import jax.numpy as jnp

    from softridge.dissipation import recovery
    from softridge.mesh import graded_mesh

    m = graded_mesh(0.05, 2.0, 2, np.array([0.5, 1.0, 1.0]))
    X, Y = m.nodes.T
    axis = X == 0
    assert axis.sum() > 5
    general = np.stack([0.3 * X**2 + 0.1 * X * Y - 0.2 * Y, 0.2 * Y**2 - 0.1 * X * Y + 0.4 * X], 1)
    F = np.asarray(recovery(m).nodal_F(jnp.asarray(general)))
    assert np.all(F[axis, 0, 1] == 0.0) and np.all(F[axis, 1, 0] == 0.0)
    assert np.abs(F[axis, 1, 1] - (1 + 0.4 * Y[axis])).max() < 3e-14  # the diagonal is kept
    mirror = np.stack([0.3 * X + 0.1 * X * Y, 0.2 * Y**2 + 0.4 * X**2 - 0.2 * Y], 1)
    exact = np.stack([np.stack([1.3 + 0.1 * Y, 0.1 * X], -1), np.stack([0.8 * X, 1 + 0.4 * Y - 0.2], -1)], -2)
    assert np.abs(np.asarray(recovery(m).nodal_F(jnp.asarray(mirror))) - exact).max() < 3e-14  # measured: 4e-15


def test_beta_converges_as_the_line_points_are_refined(solve):
    """β settles as the points per line double: the samples are uniform near X = 0 with
    no jump in spacing, and the mirrored metric is continuous there. (A jump of C₁₂ at
    X = 0, from a one-sided recovery on the axis, grew β like (interval)^{−n}.)"""
    from softridge.dissipation import Sampling

    sol = solve(1.0, 120.0, resolution="coarse")
    b = [beta(1.0, 120.0, 0.75, solution=sol, sampling=Sampling(2, p)).beta[0] for p in (100, 200, 400)]
    first, second = b[1] - b[0], b[2] - b[1]
    # measured: 3.2e-3 then 7.2e-4 (ratio 0.23); with the jump, on the default mesh, they grew (ratio 1.5)
    assert abs(second) < abs(first) / 2.5


def test_mesh_error_part_compares_the_previous_level_on_its_own_mesh(solve):
    """error_parts["mesh"] = |β_L − β_{L−1}| with the coarser level's own field and mesh on
    the same lines; it is of the size of β's actual change with one more refinement."""
    coarse, default = solve(1.0, 120.0, resolution="coarse"), solve(1.0, 120.0, resolution="default")
    b_c = beta(1.0, 120.0, 0.5, solution=coarse, sampling="coarse")
    b_d = beta(1.0, 120.0, 0.5, solution=default, sampling="coarse")
    change = abs(b_d.beta[0] - b_c.beta[0])  # one refinement more (same tip element size)
    # measured: 5.9e-4 against a change of 3.8e-4; the whole estimate 2.7e-3
    assert 0.5 * change < b_d.error_parts[0]["mesh"] < 2.0 * change
    assert b_d.error_estimate[0] > change


def test_the_estimates_coarser_sampling_halves_lines_and_points():
    """`Sampling.halved`, the sampling error's comparison (softridge.beta): half the lines per
    octave, kept even and ≥ 2 (Simpson on every octave), half the points, ≥ 8."""
    from softridge.dissipation import SAMPLINGS, Sampling

    assert {name: (h.lines_per_octave, h.points) for name, h in
            ((name, smp.halved()) for name, smp in SAMPLINGS.items())} == {
        "coarse": (2, 50), "default": (4, 120), "fine": (6, 180)}
    assert Sampling(6, 9, first_depth=2.0).halved() == Sampling(4, 8, first_depth=2.0)  # 3 lines → 4; 4 points → 8
