"""Linear theory (softridge.linear) against independent mpmath quadrature.

References are computed with mpmath at 20–30 digits by a different route from the
library: tanh–sinh on [0, 40] split at the scales s^{-1/4}, 1, 4, 10, and the exact
half-space tail beyond Q = 40 (K = 1/2Q to 1e-33 there) from the incomplete beta
function (β̂) or a logarithm (h_r); the profile with mpmath.quadosc over [0, ∞).
"""

from __future__ import annotations

import itertools
import math

import jax
import jax.numpy as jnp
import mpmath as mp
import numpy as np
import pytest

from softridge import linear

S_GRID = [1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4]
N_GRID = [0.1, 0.25, 0.5, 0.75, 0.9]
Q_SPLIT = 40


def mp_kernel(Q):
    """K(Q) in mpmath; series for sinh 2Q − 2Q at small Q (the closed form cancels)."""
    if Q < mp.mpf("0.5"):
        q = 2 * Q
        term, num, k = q, mp.mpf(0), 1
        while True:
            term *= q * q / ((2 * k) * (2 * k + 1))
            num += term
            k += 1
            if abs(term) < mp.eps * abs(num):
                break
        return num / (2 * Q * (mp.cosh(q) + q * q / 2 + 1))
    return (mp.sinh(2 * Q) - 2 * Q) / (2 * Q * (mp.cosh(2 * Q) + 2 * Q * Q + 1))


def _splits(s):
    pts = {mp.mpf(0), s ** mp.mpf(-0.25) / 4, s ** mp.mpf(-0.25), mp.mpf(1), mp.mpf(4), mp.mpf(10), mp.mpf(Q_SPLIT)}
    return sorted(p for p in pts if p <= Q_SPLIT)


def mp_beta_hat(s, n):
    with mp.workdps(30):
        s, n = mp.mpf(s), mp.mpf(n)
        head = mp.quad(lambda Q: mp_kernel(Q) * Q ** (n + 1) / (1 + s * Q * Q * mp_kernel(Q)) ** 2, _splits(s))
        # ∫_{40}^∞ ½Q^n/(1+sQ/2)² dQ = ½(2/s)^{n+1} ∫_{v}^{1} t^n (1−t)^{−n} dt, v = u/(1+u), u = 20 s
        u = s * Q_SPLIT / 2
        tail = (2 / s) ** (n + 1) / 2 * mp.betainc(n + 1, 1 - n, u / (1 + u), 1)
        return float(s ** (1 + n) * mp.sin(n * mp.pi / 2) / mp.pi * (head + tail))


def mp_ridge_height(s):
    with mp.workdps(30):
        s = mp.mpf(s)
        head = mp.quad(lambda Q: mp_kernel(Q) / (1 + s * Q * Q * mp_kernel(Q)), _splits(s))
        return float(s / mp.pi * (head + mp.log1p(2 / (s * Q_SPLIT)) / 2))


def mp_profile(X, s):
    with mp.workdps(20):
        X, s = mp.mpf(X), mp.mpf(s)
        f = lambda Q: mp_kernel(Q) / (1 + s * Q * Q * mp_kernel(Q)) * mp.cos(Q * X)  # noqa: E731
        return float(s / mp.pi * mp.quadosc(f, [0, mp.inf], omega=X))


def mp_profile_ci(X, s):
    """Second route, for small X where quadosc is unreliable (long 1/Q range before the
    1/(sQ²) decay): quad on [0, 40] in half-periods, the tail ½∫cos(QX)(1/Q − 1/(Q+b)) dQ,
    b = 2/s, in closed form with Ci and Si."""
    with mp.workdps(30):
        X, s = mp.mpf(X), mp.mpf(s)
        nseg = int(mp.ceil(Q_SPLIT * X / mp.pi)) + 1
        pts = sorted({mp.mpf(Q_SPLIT) * i / nseg for i in range(nseg + 1)} | set(_splits(s)))
        head = mp.quad(lambda Q: mp_kernel(Q) / (1 + s * Q * Q * mp_kernel(Q)) * mp.cos(Q * X), pts)
        b = 2 / s
        A = Q_SPLIT + b
        tail = (-mp.ci(Q_SPLIT * X) + mp.cos(b * X) * mp.ci(A * X) + mp.sin(b * X) * (mp.si(A * X) - mp.pi / 2)) / 2
        return float(s / mp.pi * (head + tail))


@pytest.fixture(scope="module")
def beta_refs():
    return {(s, n): mp_beta_hat(s, n) for s, n in itertools.product(S_GRID, N_GRID)}


def test_beta_hat_matches_mpmath(beta_refs):
    s = np.array([k[0] for k in beta_refs])
    n = np.array([k[1] for k in beta_refs])
    ref = np.array(list(beta_refs.values()))
    got = np.asarray(linear.beta_hat(s, n, 1.0))  # one broadcast call for all pairs
    rel = np.abs(got / ref - 1)
    # measured: 1.1e-15 (the library claims ~1e-15)
    assert rel.max() < 5e-15, (s[rel.argmax()], n[rel.argmax()], rel.max())


def test_beta_hat_gamma_ratio_and_broadcast(beta_refs):
    # s as a column against n as a row: the (8, 5) table, scaled linearly by γ/γ_s
    got = np.asarray(linear.beta_hat(np.array(S_GRID)[:, None], np.array(N_GRID)[None, :], 1.5))
    ref = 1.5 * np.array([[beta_refs[(s, n)] for n in N_GRID] for s in S_GRID])
    assert got.shape == (len(S_GRID), len(N_GRID))
    np.testing.assert_allclose(got, ref, rtol=5e-15)  # measured: 1.1e-15


@pytest.mark.parametrize("s", [1e-6, 1e-2, 1.0, 1e3, 1e6])
def test_ridge_height_matches_mpmath(s):
    # measured: ≤ 2.2e-16 (one ulp) for s = 1e-6 … 1e6
    assert float(linear.ridge_height(s, 1.0)) == pytest.approx(mp_ridge_height(s), rel=1e-15)


@pytest.mark.parametrize("n", [0.05, 0.5, 0.95])
def test_beta_hat_thick_limit(n):
    """β̂ → β̂_∞ with relative correction (sin(nπ/2)/π) C(n) s^{1+n}/β̂_∞ · (1 + O(s)),
    C(n) = ∫₀^∞ (K Q^{n+1} − Q^n/2) dQ < 0 (the region Q ~ 1, where K ≠ 1/2Q)."""
    binf = float(linear.beta_hat_inf(n, 1.0))
    assert binf == pytest.approx(n * 2 ** (n - 1) / math.cos(n * math.pi / 2), rel=1e-14)
    # the O(s^{1+n}) correction, measured: 4.2e-7 (n = 0.05), 3.9e-10 (0.5), 5.4e-14 (0.95)
    assert float(linear.beta_hat(1e-6, n, 1.0)) == pytest.approx(binf, rel=2e-6)
    with mp.workdps(20):
        N = mp.mpf(n)
        C = float(mp.quad(lambda Q: mp_kernel(Q) * Q ** (N + 1) - Q**N / 2, [0, 0.5, 1, 4, 10, 40]))
    s = 1e-4
    slope = (float(linear.beta_hat(s, n, 1.0)) - binf) / s ** (1 + n)
    # the O(s) correction, measured: 1.8e-4 (n = 0.05), 2.5e-4 (0.5), 3.1e-4 (0.95)
    assert slope == pytest.approx(math.sin(n * math.pi / 2) / math.pi * C, rel=1e-3)


@pytest.mark.parametrize("s, n", [(1e-2, 0.25), (1.0, 0.75), (100.0, 0.25), (1e4, 0.9)])
def test_beta_hat_gradients_match_finite_differences(s, n):
    ds, dn = 1e-5 * s, 1e-5
    g_s = float(jax.grad(linear.beta_hat, argnums=0)(s, n, 1.0))
    g_n = float(jax.grad(linear.beta_hat, argnums=1)(s, n, 1.0))
    fd_s = float(linear.beta_hat(s + ds, n, 1.0) - linear.beta_hat(s - ds, n, 1.0)) / (2 * ds)
    fd_n = float(linear.beta_hat(s, n + dn, 1.0) - linear.beta_hat(s, n - dn, 1.0)) / (2 * dn)
    # measured: ≤ 1.3e-9 (∂/∂s), ≤ 2.1e-9 (∂/∂n): the central differences' truncation and round-off
    assert g_s == pytest.approx(fd_s, rel=1e-8)
    assert g_n == pytest.approx(fd_n, rel=1e-8)


@pytest.mark.parametrize("s", [1e-6, 1e-3, 1.0, 1e4, 1e6])
def test_surface_profile_at_zero_is_ridge_height(s):
    assert float(linear.surface_profile(0.0, s, 1.3)) == pytest.approx(float(linear.ridge_height(s, 1.3)), rel=1e-12)


@pytest.mark.parametrize("X, s", [(0.5, 1.0), (3.0, 0.01), (20.0, 100.0), (5.0, 1e4)])
def test_surface_profile_matches_mpmath(X, s):
    hr = float(linear.ridge_height(s, 1.0))
    got = float(linear.surface_profile(X, s, 1.0))
    assert abs(got - mp_profile(X, s)) < 1e-15 * hr  # measured: ≤ 1.5e-16


@pytest.mark.parametrize("X, s", [(1e-3, 1e-6), (0.3, 1e-6), (2.0, 1e-3)])
def test_surface_profile_thick_layer_small_X(X, s):
    hr = float(linear.ridge_height(s, 1.0))
    assert abs(float(linear.surface_profile(X, s, 1.0)) - mp_profile_ci(X, s)) < 1e-15 * hr  # measured: ≤ 1.3e-16


def test_surface_profile_vectorised_and_even():
    X = np.linspace(-60.0, 60.0, 241)
    h = np.asarray(linear.surface_profile(X, 1.0, 1.0))
    assert h.shape == X.shape and np.isfinite(h).all()
    np.testing.assert_array_equal(h, h[::-1])
    # far field small against the ridge: h(X) decays (the transform of a smooth F)
    assert abs(h[0]) < 1e-15 * h[120]  # measured: 1.1e-16
    g = float(jax.grad(linear.surface_profile, argnums=1)(2.0, 1.0, 1.0))
    fd = float(linear.surface_profile(2.0, 1.0 + 1e-6, 1.0) - linear.surface_profile(2.0, 1.0 - 1e-6, 1.0)) / 2e-6
    assert g == pytest.approx(fd, rel=5e-10)  # measured: 9.9e-11


@pytest.mark.parametrize("s", [1e-6, 1e6])
@pytest.mark.parametrize("n", [0.05, 0.95])
def test_extreme_s_finite(s, n):
    values = [linear.beta_hat(s, n, 1.0), linear.ridge_height(s, 1.0),
              jax.grad(linear.beta_hat, argnums=0)(s, n, 1.0), jax.grad(linear.beta_hat, argnums=1)(s, n, 1.0),
              linear.surface_profile(jnp.array([0.0, 1.0, 50.0 * max(1.0, s**0.25)]), s, 1.0)]
    for v in values:
        assert np.isfinite(np.asarray(v)).all()
    assert float(linear.beta_hat(s, n, 1.0)) > 0


def test_beta_hat_thousand_values_one_call(beta_refs):
    """One vectorised call over 1000 s gives mpmath's values at the grid points and the
    scalar calls' values elsewhere (its speed is measured in benchmarks/bench_linear.py,
    not asserted here: a wall-clock bound fails on a busy machine)."""
    s = np.concatenate([S_GRID, np.geomspace(1e-3, 1e4, 1000 - len(S_GRID))])
    b = np.asarray(linear.beta_hat(jnp.asarray(s), 0.25, 1.0))
    assert b.shape == (1000,) and np.isfinite(b).all()
    np.testing.assert_allclose(b[: len(S_GRID)], [beta_refs[(x, 0.25)] for x in S_GRID], rtol=5e-15)
    picks = np.arange(len(S_GRID), 1000, 97)
    np.testing.assert_allclose(b[picks], [float(linear.beta_hat(float(x), 0.25, 1.0)) for x in s[picks]], rtol=1e-14)


def test_input_validation():
    with pytest.raises(ValueError, match=r"^s must lie in \(0, 1e\+08\]; got -1$"):
        linear.beta_hat(-1.0, 0.5, 1.0)
    with pytest.raises(ValueError, match=r"^n must lie in \(0, 1\); got 1$"):
        linear.beta_hat(1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"^s must lie in \[1e-12, 1e\+16\]; got 0$"):
        linear.surface_profile(1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match=r"^gamma_ratio must lie in \(0, 2\]; got 2\.5$"):
        linear.beta_hat(1.0, 0.5, 2.5)
