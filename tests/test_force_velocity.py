"""dissipation_force: Chasset–Thirion through the Prony path reproduces β, small deformation
reproduces linear theory for any G*(ω), implicit gradients against central differences, the CLI."""

import json

import jax.numpy as jnp
import numpy as np
import pytest

import softridge
from softridge.cli import main
from softridge.dissipation import line_sampling
from softridge.errors import SolverError
from softridge.force_velocity import delta_cos_from_displacement, dissipation_force, dissipation_gradient
from softridge.rheology import ChassetThirion, Prony

H, LAM = 1e-4, 1e-2  # m, s
THREE = Prony(jnp.array([3000.0, 1000.0, 300.0]), jnp.array([1e-4, 1e-2, 1.0]), 1000.0)


@pytest.mark.parametrize("n", [0.25, 0.5])
def test_chasset_thirion_through_a_prony_series_reproduces_beta(solve, n):
    sol = solve(1.0, 120.0)
    b = softridge.beta(sol.scene, n=n, solution=sol).beta[0]
    ct = ChassetThirion(n, LAM, 1e3)
    U = np.logspace(-2, 0, 3) * H / LAM
    uu = (U * LAM / (H * sol.s)) ** n  # (U/U*)^n
    direct = dissipation_force(sol.scene, ct, U, H=H, solution=sol)
    assert np.allclose(direct.delta_cos, b * uu, rtol=1e-13, atol=0)
    prony = ct.to_prony(1e-12 * H / U.max(), 1e6 * H / U.min())  # 117 terms
    fv = dissipation_force(sol.scene, prony, U, H=H, solution=sol)
    # measured (coarse, s = 0.1, 1, 10): ≤ 1e-7 for n = 0.25, ≤ 5e-5 for n = 0.5
    assert np.allclose(fv.delta_cos, b * uu, rtol=2e-4, atol=0)
    flat = fv.delta_cos / uu  # D/U^{1+n}
    assert np.ptp(flat) / flat.mean() < 2e-4
    assert np.allclose(fv.dissipation, fv.delta_cos * fv.gamma * U) and np.allclose(fv.force, fv.dissipation / U)


def test_small_deformation_matches_linear_theory_for_a_three_term_prony(solve):
    sol = solve(1.0, 179.4)
    U = np.logspace(-2, 2, 9) * H  # four decades
    fv = dissipation_force(sol.scene, THREE, U, H=H, solution=sol, theta_eq=90.0)
    # measured: ≤ 7.8e-3 at the coarse resolution (≤ 2.7e-3 at the default one)
    assert np.allclose(fv.delta_cos, fv.delta_cos_linear, rtol=1e-2, atol=0)
    assert np.allclose(np.cos(np.radians(fv.theta)), -fv.delta_cos)
    assert fv.loss_tangent.shape == U.shape and np.all(fv.loss_tangent > 0)
    json.dumps(fv.summary())


def test_gradients_match_central_differences(solve):
    sol = solve(1.0, 120.0)
    speed = jnp.array([1e-2, 1.0, 100.0])  # U/H [1/s]
    ls = line_sampling(sol, "coarse")
    _, g = dissipation_gradient(sol, THREE, speed)

    def total(sol_, p):
        return float(np.sum(delta_cos_from_displacement(sol_.displacement, ls, sol_.s, sol_.scene.gamma_ratio, p,
                                                        speed)[0]))

    # measured relative differences: g_k, τ_k ≤ 1e-10, θ_S 3.5e-11, s 5.7e-9
    for name in ("g", "tau"):
        for k in range(3):
            x = getattr(THREE, name)
            h = 1e-5 * float(x[k])
            kw = {"g": THREE.g, "tau": THREE.tau, "G": THREE.G}
            plus = total(sol, Prony(**(kw | {name: x.at[k].add(h)})))
            minus = total(sol, Prony(**(kw | {name: x.at[k].add(-h)})))
            assert float(getattr(g["rheology"], name)[k]) == pytest.approx((plus - minus) / (2 * h), rel=1e-8)
    for name, h in (("theta_s", 1e-3), ("s", 1e-4)):
        x = getattr(sol.scene, name)
        fd = (total(softridge.resolve_ridge(sol, **{name: x + h}), THREE)
              - total(softridge.resolve_ridge(sol, **{name: x - h}), THREE)) / (2 * h)
        assert g[name] == pytest.approx(fd, rel=1e-7), name


def test_bad_input_names_the_parameter(solve):
    sol = solve(1.0, 120.0)
    for kwargs, match in (({"U": [-1.0]}, "U"), ({"U": [1e-6], "H": 0.0}, "H"),
                          ({"U": [1e-6], "theta_eq": 200.0}, "theta_eq")):
        kw = {"H": H} | kwargs
        with pytest.raises(ValueError, match=match):
            dissipation_force(sol.scene, THREE, solution=sol, **kw)
    with pytest.raises(ValueError, match="Prony.g"):
        dissipation_force(sol.scene, Prony(np.array([-1.0]), np.array([1.0]), 1.0), [1e-6], H=H, solution=sol)


def test_cli_force(tmp_path, capsys, monkeypatch):
    assert main(["force", "--s", "1", "--theta", "120", "--H", "1e-4", "--U", "1e-6", "-1", "--n", "0.5",
                 "--lam", "0.01", "--G", "1000"]) == 2
    assert "U (contact-line speed)" in capsys.readouterr().err
    assert main(["force", "--s", "1", "--theta", "120", "--H", "1e-4", "--U", "1e-6", "--n", "0.5"]) == 2
    assert "--lam" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    bad.write_text("# softridge rheology data v1\nomega [rad/s],G' [Pa],G'' [Pa]\n1,1,1\n2,-1,1\n")
    assert main(["force", "--s", "1", "--theta", "120", "--H", "1e-4", "--U", "1e-6", "--rheology", str(bad)]) == 2
    assert "data row 2" in capsys.readouterr().err
    assert main(["force", "--s", "1", "--theta", "120", "--H", "1e-4", "--U", "1e-6", "1e-5", "--n", "0.5",
                 "--lam", "0.01", "--G", "1000", "--resolution", "coarse", "--json"]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert len(out["dissipation_W_per_m"]) == 2 and out["dissipation_W_per_m"][1] > out["dissipation_W_per_m"][0]

    def refuse(*a, **k):
        raise SolverError("Newton did not converge", {"iterations": 3})

    monkeypatch.setattr("softridge.force_velocity.dissipation_force", refuse)
    assert main(["force", "--s", "1", "--theta", "120", "--H", "1e-4", "--U", "1e-6", "--n", "0.5",
                 "--lam", "0.01", "--G", "1000"]) == 3
