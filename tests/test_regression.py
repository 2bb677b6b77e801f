"""Regression values: h_r, β (n = 0.25, 0.5) and ∂β/∂θ_S at three scenes, pinned so that a
change in the numbers is noticed.

Computed on 2026-12-15 with softridge 0.3.0 (git 317a79d plus the uncommitted working tree of
that day: the core redesign and the "expsum" kernel of β, softridge/kernel.py 22:15; JAX 0.10.2,
float64), by solve_ridge, softridge.beta (the resolution's default sampling) and
jax.grad(softridge.beta_value, argnums=1) at n = 0.25. The "expsum" kernel moved β by ~2e-8
and ∂β/∂θ_S by 1.7e-8 (s = 1) and 1.0e-8 (s = 100) relative to the exact product integration
of an hour before: this test noticed it, and the numbers were re-pinned.

Re-pinned on 2026-12-20 (softridge 0.3.0, git efffaed plus the working tree of that day)
for β and ∂β/∂θ_S: the line samples became uniform near X = 0 (`line_abscissae`: one
interval |X| < d/8 before) and the recovered shear on the symmetry line 0. β moved by
9.1e-5, 3.5e-4 (s = 1), 8.4e-5, 6.0e-4 (s = 100), 4.2e-5, 2.7e-4 (s = 316, Gent), each
within its pinned error estimate; ∂β/∂θ_S by 6e-4, 1.1e-3, 2.9e-3 relative; h_r unchanged.

∂β/∂θ_S re-pinned on 2026-12-25 (git 68e2c93 plus the working tree of that day): the part of
β above the first sample line comes from the fold map where the lines approach it
(`dissipation._tip_limit`). ∂β/∂θ_S moved by 8.1e-5 (s = 1) and 4.2e-4 (s = 316, Gent)
relative and agrees with central differences to 5.6e-10 and 2.6e-9; at s = 100 (coarse,
the tip law kept) it is unchanged. β moved within its pinned estimates (s = 1: 2.3e-6,
1.6e-4; s = 316: 1.3e-4, 1.0e-3 relative) and stays pinned.

Tolerances: h_r and β within their own error estimates at pinning time (sol.error_estimate,
BetaResult.error_estimate), and the estimates themselves within a factor 2 of the pinned
ones. ∂β/∂θ_S (the derivative of the discrete β) within 5× its measured agreement with
central differences of converged re-solves (steps 1e-3°, 2e-3°, 4e-3°; the worst is given):
a change of mesh, sampling or formulation shows there first, a change beyond the claimed
accuracy in h_r and β. Re-pin deliberately, with a note of why the numbers moved.

The scenes are those other tests solve (the `solve` fixture), so pinning costs no solve.
"""

import jax
import pytest

import softridge
from softridge.ridge import remember

PINNED = {
    # s = 1, θ_S = 120°, Neo-Hookean, default resolution
    "s1-120-default": dict(
        s=1.0, theta=120.0, resolution="default", material={},
        ridge_height=(0.16513288714663593, 2.420388623211589e-05),
        beta={0.25: (0.13950180407155116, 1.1956130307144708e-04), 0.5: (0.5220351134237372, 2.093643924888644e-04)},
        dbeta_dtheta=(-0.0026503312900577, 5.6e-10),  # (value per degree, relative agreement with FD)
    ),
    # s = 100, θ_S = 82.8°, Neo-Hookean, coarse
    "s100-82.8-coarse": dict(
        s=100.0, theta=82.8, resolution="coarse", material={},
        ridge_height=(1.3466550410797462, 1.3653464803340398e-03),
        beta={0.25: (0.1329087041464061, 2.274530460909724e-03), 0.5: (0.7380349298366574, 1.5035862963554525e-02)},
        dbeta_dtheta=(-0.001681894334357176, 2.2e-9),
    ),
    # s = 316, θ_S = 120°, Gent I_m = 10, coarse
    "s316-120-gent10-coarse": dict(
        s=316.0, theta=120.0, resolution="coarse", material=dict(model="gent", I_m=10.0),
        ridge_height=(0.966233075437423, 4.179201794526355e-04),
        beta={0.25: (0.054420247438479806, 1.207708050121624e-03), 0.5: (0.3461809258942441, 9.15322604276253e-03)},
        dbeta_dtheta=(-0.00038360003259449167, 2.6e-9),
    ),
}


def _solution(solve, p):
    return solve(p["s"], p["theta"], resolution=p["resolution"], **p["material"])


@pytest.mark.parametrize("name", list(PINNED))
def test_ridge_height_is_pinned(solve, name):
    p = PINNED[name]
    sol = _solution(solve, p)
    value, err = p["ridge_height"]
    assert abs(sol.ridge_height - value) <= err, (sol.ridge_height, value, err)
    assert 0.5 * err <= sol.error_estimate <= 2.0 * err, (sol.error_estimate, err)


@pytest.mark.parametrize("name", list(PINNED))
def test_beta_is_pinned(solve, name):
    p = PINNED[name]
    res = softridge.beta(p["s"], p["theta"], list(p["beta"]), solution=_solution(solve, p), **p["material"])
    for b, e, (value, err) in zip(res.beta, res.error_estimate, p["beta"].values(), strict=True):
        assert abs(b - value) <= err, (b, value, err)
        assert 0.5 * err <= e <= 2.0 * err, (e, err)


@pytest.mark.parametrize("name", list(PINNED))
def test_gradient_is_pinned(solve, name):
    p = PINNED[name]
    remember(_solution(solve, p))  # beta_value then finds the solution: no new solve
    mat = p["material"]
    args = (p["s"], p["theta"], 0.25) + ((mat["I_m"],) if mat else ())
    g = float(jax.grad(softridge.beta_value, argnums=1)(*args, model=mat.get("model"), resolution=p["resolution"]))
    value, fd_agreement = p["dbeta_dtheta"]
    assert g == pytest.approx(value, rel=5 * fd_agreement)
