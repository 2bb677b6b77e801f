"""Eq. (epsilonasymptotic) against a direct quadrature of the definitions.

The paper obtained eq. (epsilonasymptotic) with Mathematica; here it is checked
independently. Travelling wave g = 𝒢(X − Ut, Y); with t̄ = t/λ and only the
time-dependent part G t̄^{-n}/Γ(1−n) of ψ (eq. CT_fourier), the change of variables
X̂ = X − Ut, X̃ = X − Ut' of eq. (P_psi) turns eq. (sigmacurvilinear) into

    σ^ij(X̂) = c ∫_{X̂}^∞ dX̃ (X̃ − X̂)^{-n} 𝒢^ij′(X̃),   c = G (Uλ)ⁿ / Γ(1−n),

[so that ½ σ^ij ġ_ij with ġ_ij = −U 𝒢_ij′(X̂) is eq. (dissipation_fin_dim)], and at
a material point σ̇^ij = −U ∂σ^ij/∂X̂, so eq. (epsilon_def) reads

    ε(X̂) = −½ g_ij σ̇^ij = (U/2) c 𝒢_ij(X̂) ∫_0^∞ du u^{-n} 𝒢^ij″(X̂ + u).

Both routes below (this one, and ε = 𝒫 − D𝒲/Dt with 𝒲 = ½ g_ij σ^ij, eqs.
neoHookean/split) use the fold map rebuilt here from its definition, differentiated
by JAX, and scipy's QUADPACK with the algebraic weight u^{-n} at the endpoint.
"""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad

import softridge
from softridge import asymptotics, tip
from softridge import asymptotics as asy

# Dimensional parameters, deliberately not 1, to exercise the unit conversion.
G, LAM, U, H, S = 1.7, 2.3, 0.37, 0.8, 0.6  # s = γ_s/(GH)
GAMMA_S = S * G * H


def _deformed(XY, b):
    """Fold map from its definition: (r, φ) = (R/√b, b(Φ + π/2) − π/2), Y < 0."""
    R, Phi = jnp.hypot(XY[0], XY[1]), jnp.arctan2(XY[1], XY[0])
    r, phi = R / jnp.sqrt(b), b * (Phi + jnp.pi / 2) - jnp.pi / 2
    return jnp.stack([r * jnp.cos(phi), r * jnp.sin(phi)])


def _metrics(X, Y, b):
    F = jax.jacfwd(_deformed)(jnp.stack([X, Y]), b)
    C = F.T @ F
    return C, jnp.linalg.inv(C)


def _d_dX(f, k):
    for _ in range(k):
        f = jax.jacfwd(f, argnums=0)
    return f


_cov = jax.jit(lambda X, Y, b: _metrics(X, Y, b)[0])
_cov_1 = jax.jit(_d_dX(lambda X, Y, b: _metrics(X, Y, b)[0], 1))
_con_1 = jax.jit(_d_dX(lambda X, Y, b: _metrics(X, Y, b)[1], 1))
_con_2 = jax.jit(_d_dX(lambda X, Y, b: _metrics(X, Y, b)[1], 2))


def _memory(f, Xh, Y, n):
    """∫_0^∞ u^{-n} f(X̂ + u) du: algebraic weight on [0, |Y|] (f analytic there, its
    nearest singularities are X̃ = ±i|Y|), a plain panel over the core (split where X̃
    passes the tip), and QUADPACK's infinite-interval rule for the ~u^{-1-n} tail."""
    opts = dict(epsabs=0.0, epsrel=1e-11, limit=400)
    a, L = abs(Y), abs(Y) + 40.0 * math.hypot(Xh, Y)
    head = quad(lambda u: f(Xh + u), 0.0, a, weight="alg", wvar=(-n, 0.0), **opts)[0]
    pts = [-Xh] if a < -Xh < L else None
    core = quad(lambda u: u**-n * f(Xh + u), a, L, points=pts, **opts)[0]
    tail = quad(lambda u: u**-n * f(Xh + u), L, np.inf, **opts)[0]
    return head + core + tail


def _eps_numeric(R, Phi, theta, n):
    """Dimensional ε = (U/2) c 𝒢_ij(X̂) ∫ u^{-n} 𝒢^ij″(X̂+u) du at R, Φ (R, X̂, Y dimensional)."""
    b = theta / 180.0
    Xh, Y = R * math.cos(Phi), R * math.sin(Phi)
    Ch = np.asarray(_cov(Xh, Y, b))
    integral = _memory(lambda x: float(np.sum(Ch * np.asarray(_con_2(x, Y, b)))), Xh, Y, n)
    c = G * (U * LAM) ** n / math.gamma(1.0 - n)
    return 0.5 * U * c * integral


def _eps_split(R, Phi, theta, n, h=0.005):
    """ε = 𝒫 − D𝒲/Dt = 𝒫 + U 𝒲′(X̂): first derivatives of the metric only, 𝒲′ by a
    five-point stencil (relative error ~ 1e-8 at h = 0.005)."""
    b = theta / 180.0
    Xh, Y = R * math.cos(Phi), R * math.sin(Phi)
    c = G * (U * LAM) ** n / math.gamma(1.0 - n)

    def stress_contracted(Xp, weight):  # weight_ij σ^ij(Xp)
        return c * _memory(lambda x: float(np.sum(weight * np.asarray(_con_1(x, Y, b)))), Xp, Y, n)

    P = -0.5 * U * stress_contracted(Xh, np.asarray(_cov_1(Xh, Y, b)))
    W = {k: 0.5 * stress_contracted(Xh + k * h * R, np.asarray(_cov(Xh + k * h * R, Y, b))) for k in (-2, -1, 1, 2)}
    dW = (W[-2] - 8 * W[-1] + 8 * W[1] - W[2]) / (12 * h * R)
    return P + U * dW


def _to_library_units(eps, theta, n):
    """ε / [(Uγ/H²)(U/U*)ⁿ], U* = γ_s/(Gλ), γ = 2 cos(θ_S/2) γ_s (eqs. alpha_def, theta_s)."""
    gamma = 2.0 * math.cos(math.radians(theta) / 2.0) * GAMMA_S
    u_star = GAMMA_S / (G * LAM)
    return eps / ((U * gamma / H**2) * (U / u_star) ** n)


def _paper_formula(R, Phi, theta, n):
    """Eq. (epsilonasymptotic) typed in literally (dimensional)."""
    b = theta / 180.0
    return (
        0.5 * G * LAM**n * (b * b - 1.0) ** 2 / b**2
        * math.pi * n * (n + 1) / (math.gamma(1.0 - n) * math.sin(n * math.pi))
        * math.sin(Phi) * math.sin(n * Phi) * (U / R) ** (n + 1)
    )  # fmt: skip


CASES = [(t, n) for t in (120.0, 82.8) for n in (0.25, 0.5)]
POINTS = [(R, Phi) for R in (1e-3, 1e-2) for Phi in (-0.5, -1.0, -2.0, -2.8)]


@pytest.mark.parametrize("theta,n", CASES)
def test_quadrature_matches_closed_form(theta, n):
    worst = 0.0
    for R, Phi in POINTS:
        num = _eps_numeric(R, Phi, theta, n)
        assert num > 0.0
        lib = float(asy.epsilon_asymptotic(R / H, Phi, theta, n, S))
        dim = float(asy.epsilon_asymptotic_dimensional(R, Phi, theta, n, G, LAM, U))
        paper = _paper_formula(R, Phi, theta, n)
        assert dim == pytest.approx(paper, rel=1e-12)
        worst = max(worst, abs(num / dim - 1.0), abs(_to_library_units(num, theta, n) / lib - 1.0))
    assert worst < 1e-13, worst  # measured: ≤ 1.9e-14


@pytest.mark.parametrize("theta,n", [(120.0, 0.25), (82.8, 0.5)])
def test_power_minus_stored_energy_rate(theta, n):
    for R, Phi in [(1e-2, -2.0), (1e-3, -0.5)]:
        ref = float(asy.epsilon_asymptotic_dimensional(R, Phi, theta, n, G, LAM, U))
        # measured: ≤ 7.3e-9 (the five-point stencil's error, ~1e-8)
        assert _eps_split(R, Phi, theta, n) == pytest.approx(ref, rel=3e-8)


def test_fold_map_gradient_and_metric():
    rng = np.random.default_rng(0)
    X, Y = rng.normal(size=7), -rng.uniform(0.1, 2.0, size=7)
    for theta in (120.0, 82.8, 179.4):
        b = theta / 180.0
        F = asy.fold_map_deformation_gradient(X, Y, theta)
        C, Ci = asy.fold_map_metric(X, Y, theta)
        F_ref = jax.vmap(jax.jacfwd(_deformed), (1, None))(jnp.stack([X, Y]), b)
        np.testing.assert_allclose(F, F_ref, atol=1e-13)
        np.testing.assert_allclose(C, np.swapaxes(F_ref, -1, -2) @ F_ref, atol=1e-13)
        np.testing.assert_allclose(C @ Ci, np.broadcast_to(np.eye(2), C.shape), atol=1e-13)
        np.testing.assert_allclose(np.linalg.det(F), 1.0, atol=1e-13)
        x, y = asy.fold_map(X, Y, theta)
        np.testing.assert_allclose(np.stack([x, y], -1), jax.vmap(_deformed, (1, None))(jnp.stack([X, Y]), b))
        np.testing.assert_allclose(C, asy.fold_map_metric(10 * X, 10 * Y, theta)[0], atol=1e-13)  # degree 0
    # free surface Y = 0: the flanks Φ = 0 and Φ = −π open up to the solid angle θ_S
    x, y = asy.fold_map(np.array([1.0, -1.0]), np.array([0.0, 0.0]), 120.0)
    opening = abs(math.atan2(y[0], x[0]) - math.atan2(y[1], x[1]))
    assert opening == pytest.approx(math.radians(120.0), rel=1e-14)


def test_epsilon_nonnegative_and_zero_on_surface():
    Phi = np.linspace(-math.pi, 0.0, 401)
    for n in (0.05, 0.25, 0.5, 0.9):
        A = np.asarray(asy.epsilon_angular(Phi, n))
        assert np.all(A[1:-1] > 0.0)
        assert abs(A[0]) < 1e-15 and A[-1] == 0.0
        for theta in (30.0, 82.8, 120.0, 179.4):
            assert np.all(np.asarray(asy.epsilon_asymptotic(0.01, Phi[1:-1], theta, n, S)) > 0.0)


def test_radial_exponent():
    R = np.array([1e-4, 1e-3, 1e-2, 1e-1])
    for n in (0.25, 0.5):
        e = np.asarray(asy.epsilon_asymptotic(R, -2.0, 120.0, n, S))
        np.testing.assert_allclose(np.diff(np.log(e)) / np.diff(np.log(R)), -(1.0 + n), rtol=1e-12)


def test_vanishes_at_180_like_b2_minus_1_squared():
    assert float(asy.epsilon_asymptotic(0.01, -2.0, 180.0, 0.25, S)) == 0.0
    thetas = np.array([179.0, 179.9, 179.99])
    b = thetas / 180.0
    ratio = np.asarray(asy.epsilon_prefactor(thetas, 0.25)) / (b * b - 1.0) ** 2
    np.testing.assert_allclose(ratio, 0.5 * math.gamma(2.25) / b**2, rtol=1e-9)


def test_grad_in_n_matches_finite_differences():
    for theta, n in CASES:
        f = lambda m, theta=theta: asy.epsilon_asymptotic(3e-3, -1.7, theta, m, S)  # noqa: E731
        h = 1e-5
        fd = (f(n + h) - f(n - h)) / (2 * h)
        assert float(jax.grad(f)(n)) == pytest.approx(float(fd), rel=5e-9)  # measured: ≤ 9.4e-10


def test_travelling_wave_epsilon_reproduces_the_fold_map_law():
    """The ε machinery of softridge.dissipation, fed the exact fold-map metric on a line,
    returns eq. (epsilonasymptotic) near Φ = −2 (pipeline and prefactor check)."""
    import jax.numpy as jnp

    from softridge.dissipation import _fields_on_line, _mirror_x
    from softridge.kernel import PowerLaw

    theta, n, s = 120.0, 0.25, 1.0
    pref = float(PowerLaw(n).prefactor(s, 2.0 * np.cos(np.radians(theta) / 2.0)))
    for d in (1e-3, 3e-3):
        X = np.concatenate([[0.0], (d / 8.0) * (16.0 / (d / 8.0)) ** (np.arange(320) / 319.0)])
        Xf = np.asarray(_mirror_x(jnp.asarray(X[None, :])))[0]
        C, Cinv = asymptotics.fold_map_metric(Xf, -d * np.ones_like(Xf), theta)
        eps = -pref * np.asarray(_fields_on_line(jnp.asarray(Xf), C, Cinv, PowerLaw(n))[2])
        R, Phi = asymptotics.reference_polar(Xf, -d * np.ones_like(Xf))
        k = int(np.argmin(np.abs(np.asarray(Phi) + 2.0)))
        ref = float(asymptotics.epsilon_asymptotic(R[k], Phi[k], theta, n, s))
        assert eps[k] == pytest.approx(ref, rel=3e-3)  # measured: 6.0e-4, 7.1e-4


def test_tip_extrapolation_recovers_a_power_law_limit():
    """B(d₀·2^i) = β* − K (d₀ 2^i)^p: the Richardson limit is β* whatever p ∈ (0.3, 2)."""
    import jax.numpy as jnp

    from softridge.dissipation import _tip_extrapolation

    for p in (0.3, 0.62, 1.0, 1.9):
        B = 2.0 - 0.5 * (1e-3 * 2.0 ** np.arange(4)) ** p
        beta, err, geometric = _tip_extrapolation(jnp.asarray(B))
        assert float(beta) == pytest.approx(2.0, rel=1e-12)
        assert float(err) < 1e-12 and bool(geometric)
    beta, err, _ = _tip_extrapolation(jnp.asarray([1.0, 1.0, 1.0, 1.0]))  # no tip contribution at all
    assert float(beta) == 1.0 and float(err) == 0.0


def test_tip_extrapolation_is_uncertain_where_the_rate_is_not_seen():
    """Differences that do not shrink (d₀ outside the self-similar tip region) keep B[0]
    with the tail of the slowest accepted rate; a rate not seen one octave deeper leaves
    the whole Richardson correction uncertain; fast decay (round-off) leaves |Δ₀|."""
    import jax.numpy as jnp

    from softridge.dissipation import RATE_RANGE, _tip_extrapolation

    r_min, r_max = RATE_RANGE
    # differences that shrink by only 1.05 per octave towards the tip (r₀ = 1.05)
    B = 2.0 - 0.01 * np.cumsum(1.05 ** -np.arange(4))[::-1] + 0.01
    beta, err = (float(x) for x in _tip_extrapolation(jnp.asarray(B))[:2])
    d0 = B[0] - B[1]
    assert beta == B[0] and err == pytest.approx(abs(d0) / (r_min - 1.0), rel=1e-12)
    # geometric at r = 1.5 over the first octave only (then r₁ = 0.2)
    B = np.array([1.0, 0.9, 0.75, 0.72])
    beta, err = (float(x) for x in _tip_extrapolation(jnp.asarray(B))[:2])
    assert beta == pytest.approx(1.0 + 0.1 / 0.5) and err == pytest.approx(0.1 / 0.5)
    # decay by 10 per octave: B[0] kept, |Δ₀| its uncertainty
    B = np.array([1.0, 1.0 - 1e-9, 1.0 - 1.1e-8, 1.0 - 1.11e-7])
    beta, err = (float(x) for x in _tip_extrapolation(jnp.asarray(B))[:2])
    assert r_max < 10.0 and beta == 1.0 and err == pytest.approx(1e-9, rel=1e-6)


def _fold_map_lines(m, e, J=2.0, d0=1e-4):
    """Tip lines d₀·2^i whose line integrals deviate by e from the fold map's J δ^{−m}."""
    d = d0 * 2.0 ** np.arange(4)
    fold = J * d**-m
    return d, fold * (1.0 + np.asarray(e)), fold, fold * d / (1.0 - m)


def test_tip_limit_recovers_the_limit_of_lines_approaching_the_fold_map():
    """I(δ) = J δ^{−m}(1 + c δ^κ): β = ∫₀¹ I exactly (the fold map above the first line plus
    the decaying deviation), with no uncertainty, for m up to 0.99 and κ over its range."""
    from softridge.dissipation import _tip_limit

    J, c = 2.0, -0.3
    for m, kappa in ((0.5, 0.35), (0.9, 0.16), (0.99, 0.66), (0.99, 0.12)):
        d, line, fold, fold_top = _fold_map_lines(m, c * (1e-4 * 2.0 ** np.arange(4)) ** kappa, J)
        below = J * ((1.0 - d ** (1 - m)) / (1 - m) + c * (1.0 - d ** (1 - m + kappa)) / (1 - m + kappa))  # ∫_d^1 I
        B = below + line * d / (1.0 - m)  # the tip law from each line
        exact = J * (1.0 / (1 - m) + c / (1 - m + kappa))
        beta, err = (float(x) for x in _tip_limit(*(jnp.asarray(a) for a in (B, line, fold, fold_top)), m))
        assert beta == pytest.approx(exact, rel=1e-12)
        assert err < 1e-11 * exact


def test_tip_limit_falls_back_where_the_lines_do_not_approach_the_fold_map():
    """Deviations that grow towards the surface (a tip moving away from the fold map) keep
    the extrapolation of the tip law from B, with its uncertainty; deviations that shrink,
    but not as one power law with 0.1 ≤ κ < 1 or below 1 % at the first line, keep it
    too, and where B does not converge
    geometrically either the distance to the fold map's value (e = 0 above the first line)
    joins the uncertainty."""
    from softridge.dissipation import DEVIATION_RESOLVED, KAPPA_RANGE, _tip_extrapolation, _tip_limit

    m = 0.9
    cases = {"away": ([-0.3, -0.2, -0.1, -0.05], False),
             "no one power law": ([-0.1, -0.2, -0.25, -0.27], True),
             "outer field (κ ≥ 1)": (-0.01 * (2.0 ** KAPPA_RANGE[1]) ** np.arange(4) * 1.05 ** np.arange(4), True),
             "too slow (κ < 0.1)": (-0.2 * (2.0 ** (0.9 * KAPPA_RANGE[0])) ** np.arange(4), True),
             "below the lines' accuracy": (-0.5 * DEVIATION_RESOLVED * (2.0 ** 0.4) ** np.arange(4), True)}
    B_slow = jnp.asarray([1.0, 0.95, 0.92, 0.90])  # differences that do not shrink: not geometric
    B_geometric = jnp.asarray(2.0 - 0.5 * (1e-3 * 2.0 ** np.arange(4)) ** 0.6)
    for B in (B_slow, B_geometric):
        old_beta, old_err, geometric = (float(x) for x in _tip_extrapolation(B))
        for name, (e, approaching) in cases.items():
            _, line, fold, fold_top = _fold_map_lines(m, e)
            beta, err = (float(x) for x in _tip_limit(B, *(jnp.asarray(a) for a in (line, fold, fold_top)), m))
            assert beta == old_beta, name
            bracket = abs(float(B[0]) - fold_top[0] * e[0] - old_beta) if approaching and not geometric else 0.0
            assert err == pytest.approx(old_err + bracket, rel=1e-12), name
    assert not bool(_tip_extrapolation(B_slow)[2]) and bool(_tip_extrapolation(B_geometric)[2])


def test_beta_at_n_near_1_does_not_move_with_a_finer_tip(solve):
    """s = 1, 120°, default, n = 0.9 and 0.99: the part of β above the first sample line
    comes from the fold map, so an 8× finer tip moves β by far less than 1 %, within an
    estimate below 0.5 %; the tip law extrapolated from the first line alone (the rule
    before) moved it 20–80× as far."""
    import dataclasses

    from softridge.dissipation import _tip_extrapolation, beta_parts, line_sampling, sampling_for
    from softridge.kernel import PowerLaw
    from softridge.resolution import get_resolution

    p = get_resolution("default")
    sol = solve(1.0, 120.0, resolution="default")
    ref = solve(1.0, 120.0, resolution=dataclasses.replace(p, tip_fraction=p.tip_fraction / 8))
    ns = (0.9, 0.99)
    b, b_ref = (softridge.beta(x.scene, ns, solution=x) for x in (sol, ref))
    beta = np.array(b.beta)
    moved = np.abs(beta - b_ref.beta)
    assert np.all(moved <= np.array(b.error_estimate))  # measured: 2.3e-4, 1.3e-4 of β ≤ 2.7e-3, 1.2e-3
    assert np.all(np.array(b.error_estimate) < 5e-3 * beta)

    def tip_law_alone(x):
        ls = line_sampling(x, sampling_for(x.resolution))
        B = beta_parts(x.displacement, ls, x.s, x.scene.gamma_ratio, PowerLaw(jnp.asarray(ns)))[2]
        return np.array([float(_tip_extrapolation(B[:, i])[0]) for i in range(len(ns))])

    assert np.all(np.abs(tip_law_alone(sol) - tip_law_alone(ref)) > 10 * moved)  # measured: 4.5e-3, 1.05e-2 of β


def test_compare_tip_on_a_solved_ridge(solve):
    """Numerical ε near the tip follows eq. (epsilonasymptotic) over R = 1e-3 … 1e-2 γ_s/G:
    the ratio is O(1) and approaches 1 towards the tip (the ridge nears the fold map), the
    radial exponent is −(1 + n) (default mesh; the note has the deep-tip numbers)."""
    sol = solve(1.0, 120.0, resolution="default")
    c = tip.compare_tip(sol, 0.25)
    # measured: ratio 0.76 … 0.91, nearest three 0.095 above the farthest three, exponent −1.311 (−1.25)
    assert np.all((c.ratio > 0.7) & (c.ratio < 0.95))
    assert c.ratio[:3].mean() > c.ratio[-3:].mean() + 0.05  # closer to the law nearer the tip
    assert abs(c.exponent - c.expected_exponent) < 0.1
    with pytest.raises(ValueError, match=r"^Phi must lie in \(-3\.14159, 0\); got 0\.5$"):
        tip.compare_tip(sol, 0.25, Phi=0.5)
    with pytest.raises(ValueError, match=r"^R must lie in \[4 tip elements, 0\.5 H\] = \[4\.00e-04, 0\.5\], "
                                         r"got 1\.00e-07 … 1\.00e-07$"):
        tip.compare_tip(sol, 0.25, R=[1e-7])
