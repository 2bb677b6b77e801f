"""The line integral of β (eq. (29), beta_num) with the kernel as a sum of exponentials.

`PowerLaw(n)` (method "expsum") against product integration: the current exact pair
weights (``method="exact"``, 2×2 Gauss for well-separated pairs) and the same weights with
4×4 Gauss (``pair_weights(x, gauss_points=4)``, relative error ≲ 1e-12 per pair; 6×6
changes β by < 1e-14): the reference.
The measured numbers (printed as MEASURED) are in the comments.
"""

import functools
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from softridge.angles import solid_angle
from softridge.asymptotics import fold_map_metric
from softridge.dissipation import (
    _CONTRACT,
    Sampling,
    _components,
    _tip_limit,
    beta_from_displacement,
    beta_parts_of_fields,
    line_sampling,
    metric_on_lines,
)
from softridge.kernel import (
    METHODS,
    ExpSum,
    PowerLaw,
    as_kernel,
    band_line_sums,
    exponential_line_sums,
    span_for,
)

NS = (0.01, 0.25, 0.5, 0.75, 0.99)
SCENES = ((1.0, 120.0), (100.0, 82.8), (0.01, 179.4))  # the benchmark scenes
SMALL = Sampling(2, 60)  # coarse mesh and this sampling show what the default ones show, cheaply


def _geometric_line(x0, W, points):
    """A mirrored line like `line_sampling`'s: 0, then geometric from x0 to W."""
    half = np.concatenate([[0.0], x0 * (W / x0) ** (np.arange(points) / (points - 1))])
    return np.concatenate([-half[:0:-1], half])


def _smooth_increments(x, fields=2, components=3, seed=0):
    """Increments over the intervals of smooth functions that settle at both ends."""
    rng = np.random.default_rng(seed)
    W = x[-1]
    out = []
    for _ in range(2):
        a = rng.normal(size=(fields, components, 3))
        f = sum(a[..., k, None] * np.tanh((k + 1) * x / (0.05 * W)) / (k + 1) for k in range(3))
        f = f + np.exp(-(x / (0.1 * W)) ** 2) * rng.normal(size=(fields, components, 1))
        out.append(np.moveaxis(np.diff(f, axis=-1), 1, 2)[None])  # (1, F, M, C)
    return out


REF_GAUSS = 4


@functools.partial(jax.jit, static_argnames=("method", "span"))
def _lines(x, c, b, n, method="expsum", span=1e12):
    """PowerLaw(n, method).line_integrals, jitted (eager dispatch compiles op by op)."""
    return PowerLaw(n, method=method).line_integrals(x, c, b, span=span)


@jax.jit
def _reference_lines(x, c, b, n):
    """Σ c Ŵ b with the pair weights under 4×4 Gauss: exact to ~1e-12 (n a vector)."""
    def one(nv):
        k = PowerLaw(nv, method="exact")
        return jax.lax.map(lambda a: jnp.einsum("fmc,mk,fkc->f", a[1], k.pair_weights(a[0], REF_GAUSS), a[2]),
                           (x, c, b))
    return jnp.moveaxis(jax.vmap(one)(n), 0, -1)


def test_exponential_sum_follows_the_power_law():
    """Σ_j w_j e^{−r_j ξ} + tail = ξ^{−n} on [ξ_min, ξ_max] within 1e-9 for every n.

    Measured (range 1e8): 2.8e-13, 1.4e-11, 5.5e-11, 1.6e-10, 3.7e-10 for n = 0.01 … 0.99
    (the trapezoid's aliasing term 2|Γ(n + 2πi/h)|/Γ(n), largest as n → 1). The tail
    below r_lo carries 90 % of ξ^{−n} at n = 0.01 (ξ = 1) — it cannot be dropped.
    """
    xi_min, xi_max = 1e-6, 100.0
    xi = np.geomspace(xi_min, xi_max, 3001)
    rep = PowerLaw(0.5).expsum(xi_min, xi_max, span=1e8)
    assert bool(rep.valid)
    for n in (0.0,) + NS:
        err = np.max(np.abs(np.asarray(rep.evaluate(n, xi)) * xi**n - 1.0))
        print("MEASURED", "pointwise", n, err)
        assert err < 1e-9, (n, err)
    n = 0.01
    tail = float(np.sum(np.asarray(rep.tail(n)) * 1.0 ** np.arange(rep.degree)))
    print("MEASURED", "tail share n=0.01", tail)
    assert tail > 0.85


def test_recursion_is_the_exact_sum_over_far_pairs():
    """exponential_line_sums = Σ_{k ≥ m+2} c_m b_k Ŵ_r[m, k] from the dense closed form, for
    rates from r·|I| ≪ 1 (expm1) to r·|I| ≫ 700 (underflow to 0, no NaN): measured ≤ 3e-15
    relative to Σ|c_m Ŵ b_k| (the round-off scale; e^{−r|I|} keeps its relative accuracy
    where it is tiny, so T does too while it is a normal number)."""
    x = _geometric_line(1e-3, 5.0, 40)
    c, b = _smooth_increments(x)
    rates = np.geomspace(1e-4, 1e7, 12)
    T = np.asarray(exponential_line_sums(x[None], c, b, jnp.asarray(rates)))[0]  # (F, K)
    a, e = x[:-1], x[1:]
    h = e - a
    M = h.size
    dense, scale = np.zeros_like(T), np.zeros_like(T)
    for j, r in enumerate(rates):
        G = -np.expm1(-r * h) / (r * h)
        gap = a[None, :] - e[:, None]
        W = np.where(np.arange(M)[None, :] >= np.arange(M)[:, None] + 2,
                     np.exp(-r * np.maximum(gap, 0.0)) * G[:, None] * G[None, :], 0.0)
        dense[:, j] = np.einsum("fmc,mk,fkc->f", c[0], W, b[0])
        scale[:, j] = np.einsum("fmc,mk,fkc->f", np.abs(c[0]), W, np.abs(b[0]))
    err = np.max(np.abs(T - dense)[scale > 0] / scale[scale > 0])
    assert np.all(T[scale == 0] == 0.0)
    normal = np.abs(dense) > 1e-290
    rel = np.max(np.abs(T - dense)[normal] / np.abs(dense)[normal])
    print("MEASURED", "recursion", err, rel)
    assert np.all(np.isfinite(T)) and err < 1e-13 and rel < 1e-10


def test_polynomial_sums_are_exact_over_far_pairs():
    """The power kernels of exponential_line_sums(…, degree=4) = Σ_{k ≥ m+2} c_m b_k
    (1/|I_m||I_k|)∫∫(X̃ − X)^p, p = 0 … 3: measured ≤ 5e-15."""
    x = _geometric_line(1e-2, 3.0, 20)
    c, b = _smooth_increments(x, seed=1)
    Q = np.asarray(exponential_line_sums(x[None], c, b, jnp.ones(2), 4)[1])[0]
    a, e = x[:-1], x[1:]
    M = a.size
    t, w = np.polynomial.legendre.leggauss(4)  # exact for these cubics
    t, w = 0.5 * (t + 1), 0.5 * w
    X = a[:, None] + (e - a)[:, None] * t  # (M, 4)
    for p in range(4):
        pair = np.einsum("i,j,mkij->mk", w, w, (X[None, :, None, :] - X[:, None, :, None]) ** p)
        pair = np.where(np.arange(M)[None, :] >= np.arange(M)[:, None] + 2, pair, 0.0)
        dense = np.einsum("fmc,mk,fkc->f", c[0], pair, b[0])
        err = np.max(np.abs(Q[:, p] - dense)) / np.max(np.abs(dense))
        print("MEASURED", "poly", p, err)
        assert err < 1e-12


def test_band_is_the_exact_pair_weights_on_the_diagonals():
    x = _geometric_line(1e-3, 5.0, 30)
    c, b = _smooth_increments(x, seed=2)
    k = PowerLaw(0.3)
    W = np.asarray(k.pair_weights(jnp.asarray(x)))
    band = np.triu(np.tril(W, 1))
    dense = np.einsum("fmc,mk,fkc->f", c[0], band, b[0])
    got = np.asarray(band_line_sums(x[None], c, b, k.second_integral))[0]
    np.testing.assert_allclose(got, dense, rtol=1e-13)


def test_synthetic_lines_match_product_integration():
    """A sampling-like line (range 4e6), smooth fields: expsum vs the reference ≤ 1e-12
    (measured 3.1e-14 over n); the 2×2 Gauss exact weights differ by up to 5.3e-8 — their
    own error."""
    x = _geometric_line(1e-5, 20.0, 120)[None]
    c, b = _smooth_increments(x[0], seed=3)
    n = jnp.asarray(NS)
    ref = np.asarray(_reference_lines(x, c, b, n))
    fast = np.asarray(_lines(x, c, b, n, span=span_for(x)))
    exact = np.asarray(_lines(x, c, b, n, "exact"))
    e_fast = np.max(np.abs(fast - ref) / np.abs(ref))
    e_exact = np.max(np.abs(exact - ref) / np.abs(ref))
    print("MEASURED", "synthetic", e_fast, e_exact)
    assert e_fast < 1e-12
    assert e_exact < 1e-6


def _beta_of_lines(lines, fold, ls, s, gamma_ratio, n):
    """β from the line integrals (L,) + n.shape and the fold map's on the tip lines (T,) + n.shape,
    as `dissipation._beta_from_metric` forms it."""
    k = PowerLaw(n)
    d = ls.depths[ls.tip_lines].reshape((-1,) + (1,) * (lines.ndim - 1))
    pre = k.prefactor(s, gamma_ratio)
    B = pre * (jnp.tensordot(ls.y_weights, lines, axes=1) + k.above(lines[ls.tip_lines], d))
    return _tip_limit(B, lines[ls.tip_lines], fold, pre * k.above(fold, d), k.tip_exponent_at(d))[0]


def _reference_of_metric(X, C, Cinv, n):
    c = (jnp.diff(_components(C), axis=1) * _CONTRACT)[:, None]
    b = jnp.diff(_components(Cinv), axis=1)[:, None]
    return _reference_lines(X, c, b, n.reshape(-1))[:, 0].reshape(X.shape[:1] + n.shape)


def _beta_reference(u, ls, s, gamma_ratio, n):
    """β with the 4×4 Gauss pair weights (the reference), differentiable in u and n."""
    X, C, Cinv = metric_on_lines(u, ls)
    n = jnp.asarray(n)
    Xt = X[ls.tip_lines]
    fold_C, fold_Cinv = fold_map_metric(Xt, -ls.depths[ls.tip_lines][:, None], solid_angle(gamma_ratio))
    return _beta_of_lines(_reference_of_metric(X, C, Cinv, n), _reference_of_metric(Xt, fold_C, fold_Cinv, n),
                          ls, s, gamma_ratio, n)


@jax.jit
def _three_betas(u, ls, s, gamma_ratio, n):
    """β for an array n: expsum, exact (2×2 Gauss) and the reference — one compilation."""
    return (beta_from_displacement(u, ls, s, gamma_ratio, PowerLaw(n)),
            beta_from_displacement(u, ls, s, gamma_ratio, PowerLaw(n, method="exact")),
            _beta_reference(u, ls, s, gamma_ratio, n))


@pytest.mark.parametrize("scene", SCENES)
def test_beta_at_the_benchmark_scenes(solve, scene):
    """β(expsum) at the benchmark scenes, coarse mesh, small sampling, n = 0.01 … 0.99.

    Measured |β/β_ref − 1| here, and in parentheses at the default mesh and sampling
    (against 6×6 Gauss, a one-off run: too slow for the suite):
      s = 1, 120°:      expsum ≤ 5.4e-14 (1.0e-14); exact (2×2 Gauss) 2.2e-9 … 4.2e-8 (1.8e-9 … 2.6e-8)
      s = 100, 82.8°:   expsum ≤ 2.8e-13 (5.0e-13); exact 1.3e-10 … 4.5e-8 (1.6e-9 … 2.2e-8)
      s = 0.01, 179.4°: expsum ≤ 5.9e-14 (6.7e-15); exact 5.7e-12 … 1.6e-8 (1.0e-9 … 2.2e-8)
    so expsum − exact is the exact rule's own quadrature error (largest for small n): the
    1e-8 target holds against the reference, against the exact weights only to their 4.5e-8.
    """
    s, theta = scene
    sol = solve(s, theta, resolution="coarse")
    ls = line_sampling(sol, SMALL)
    fast, exact, ref = (np.asarray(x) for x in _three_betas(jnp.asarray(sol.displacement), ls, sol.s,
                                                              sol.scene.gamma_ratio, jnp.asarray(NS)))
    e_fast = np.abs(fast / ref - 1.0)
    e_exact = np.abs(exact / ref - 1.0)
    print("MEASURED", "scene", s, theta, "fast", e_fast, "exact", e_exact)
    assert np.all(e_fast < 1e-11), e_fast
    assert np.all(np.abs(fast / exact - 1.0) < 1e-7)
    # what separates expsum from the exact weights is the latter's error
    np.testing.assert_allclose(fast / exact - 1.0, ref / exact - 1.0, rtol=0, atol=1e-11)


def test_array_n_is_the_loop_over_n(solve):
    """One call with an array n = the calls per n (the exponential sums are shared)."""
    sol = solve(1.0, 120.0, resolution="coarse")
    ls = line_sampling(sol, "coarse")
    u = jnp.asarray(sol.displacement)[None]
    many = beta_parts_of_fields(u, ls, sol.s, 1.0, PowerLaw(jnp.asarray(NS)))
    assert many[0].shape == (1, len(NS)) and many[2].shape == (1, 4, len(NS))
    assert many[3].shape == (1, ls.depths.size, len(NS))
    for i, n in enumerate(NS):
        beta, tip, B, lines = (np.asarray(x) for x in beta_parts_of_fields(u, ls, sol.s, 1.0, n))
        for a, b in ((many[0], beta), (many[2], B), (many[3], lines)):
            np.testing.assert_allclose(np.asarray(a)[..., i], b, rtol=1e-13, atol=0)
        # the tip uncertainty is a difference of extrapolations: round-off of β (measured 2e-10 of itself)
        np.testing.assert_allclose(np.asarray(many[1])[..., i], tip, rtol=0, atol=1e-13 * abs(beta[0]))


def test_gradients_match_the_reference(solve):
    """jax.grad of β in u (all nodal displacements) and in n, n = 0.4, coarse.

    Measured (relative norm of the difference): expsum vs the reference 3.5e-12 (u) and
    2e-16 … 7e-16 (n); the exact 2×2 Gauss weights vs the reference 2.8e-8 (u) and 1.6e-8
    (n), the accuracy of their far pairs."""
    sol = solve(1.0, 120.0, resolution="coarse")
    ls = line_sampling(sol, SMALL)
    u = jnp.asarray(sol.displacement)
    n0 = 0.4

    def beta(u, n, method):
        return beta_from_displacement(u, ls, sol.s, 1.0, PowerLaw(n, method=method))

    # jitted: eager dispatch of a gradient compiles it op by op
    grad = jax.jit(jax.grad(beta, argnums=(0, 1)), static_argnums=2)
    grads = {m: grad(u, n0, m) for m in METHODS}
    grads["reference"] = jax.jit(jax.grad(_beta_reference, argnums=(0, 4)))(u, ls, sol.s, 1.0, n0)
    gu = {m: np.asarray(g[0]) for m, g in grads.items()}
    gn = {m: float(g[1]) for m, g in grads.items()}
    ref_u = np.linalg.norm(gu["reference"])
    err = {m: (np.linalg.norm(gu[m] - gu["reference"]) / ref_u, abs(gn[m] / gn["reference"] - 1.0)) for m in METHODS}
    print("MEASURED", "grad", err)
    assert err["expsum"][0] < 3e-11 and err["expsum"][1] < 1e-13
    assert err["exact"][0] < 1e-7 and err["exact"][1] < 1e-7


def test_elastic_kernel_is_the_tail_alone():
    """n = 0: w_j = 0 and the tail is the constant 1 — expsum = exact to round-off."""
    x = _geometric_line(1e-3, 5.0, 30)[None]
    c, b = _smooth_increments(x[0], seed=4)
    fast = _lines(x, c, b, 0.0, span=span_for(x))
    exact = _lines(x, c, b, 0.0, "exact")
    np.testing.assert_allclose(np.asarray(fast), np.asarray(exact), rtol=1e-12)


def test_span_guard_and_buckets():
    """span_for rounds the range up to a decade; lines beyond the span give NaN, not a wrong
    number; ExpSum nodes do not depend on n."""
    x = _geometric_line(1e-6, 10.0, 40)[None]
    assert span_for(x) == 10.0 ** math.ceil(math.log10((x[0, -1] - x[0, 0]) / np.diff(x).min()))
    c, b = _smooth_increments(x[0], seed=5)
    assert np.all(np.isnan(np.asarray(_lines(x, c, b, 0.5, span=1e4))))
    assert np.all(np.isfinite(np.asarray(_lines(x, c, b, 0.5, span=span_for(x)))))
    rep = ExpSum.covering(1e-6, 10.0, span=1e8)
    assert rep.weights(0.3).shape == rep.rates.shape == (rep.log_rates.size,)
    assert np.allclose(np.diff(np.asarray(rep.log_rates)), rep.step)


def test_kernel_pytree_and_method():
    """n is the only leaf (jax.grad differentiates in it); the method is static."""
    k = PowerLaw(0.25, method="exact")
    leaves, tree = jax.tree_util.tree_flatten(k)
    assert leaves == [0.25]
    assert jax.tree_util.tree_unflatten(tree, [0.5]) == PowerLaw(0.5, method="exact")
    assert PowerLaw(0.25).method == "expsum"
    with pytest.raises(ValueError, match="method"):
        PowerLaw(0.25, method="fast")
    assert as_kernel(k) is k
    np.testing.assert_array_equal(as_kernel([0.25, 0.5]).n, [0.25, 0.5])
    with pytest.raises(ValueError, match="n"):
        as_kernel([0.25, 1.5])
