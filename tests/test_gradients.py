"""Implicit derivatives of β and h_r against central differences of converged re-solves."""

import importlib
import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import softridge
from softridge.dissipation import beta_from_displacement, line_sampling
from softridge.errors import SolverError
from softridge.ridge import solution_for
from softridge.scene import as_scene

SCENES = [  # (s, θ_S, n, model, I_m) of the finite-difference table
    (1.0, 120.0, 0.25, "neo-hookean", None),
    (100.0, 82.8, 0.5, "neo-hookean", None),
    (300.0, 120.0, 0.25, "gent", 10.0),
]
STEPS = {"s": 1e-4, "theta_s": 1e-3, "I_m": 1e-4}  # relative for s and I_m, degrees for θ_S
# implicit derivatives against the central differences of converged re-solves. Measured worst
# relative differences over the three scenes: ∂β 5.9e-9 (∂β/∂s at s = 100), ∂h_r 4.6e-9
GRAD_RTOL = 3e-8


def _beta(sol, ls, n):
    return float(beta_from_displacement(sol.displacement, ls, sol.s, sol.scene.gamma_ratio, n))


@pytest.mark.parametrize("s, theta, n, model, I_m", SCENES)
def test_gradients_match_central_differences(s, theta, n, model, I_m):
    args = (s, theta, n) + ((I_m,) if I_m is not None else ())
    argnums = tuple(range(len(args)))
    value, grads = jax.value_and_grad(softridge.beta_value, argnums=argnums)(*args, model=model, resolution="coarse")
    h_grads = jax.grad(softridge.ridge_height_value, argnums=(0, 1))(s, theta, I_m, model=model, resolution="coarse")
    sol, _ = solution_for(as_scene(s, theta, model=model, I_m=I_m), "coarse")
    ls = line_sampling(sol, "coarse")
    assert float(value) == pytest.approx(_beta(sol, ls, n), rel=1e-14)
    names = ["s", "theta_s", "n"] + (["I_m"] if I_m is not None else [])
    for name, g in zip(names, grads, strict=True):
        if name == "n":
            fd = (_beta(sol, ls, n + 1e-5) - _beta(sol, ls, n - 1e-5)) / 2e-5
        else:
            x = getattr(sol.scene, name)
            h = STEPS[name] * (x if name != "theta_s" else 1.0)
            plus = softridge.resolve_ridge(sol, **{name: x + h})
            minus = softridge.resolve_ridge(sol, **{name: x - h})
            fd = (_beta(plus, ls, n) - _beta(minus, ls, n)) / (2 * h)
            if name in ("s", "theta_s"):
                fd_h = (plus.ridge_height - minus.ridge_height) / (2 * h)
                assert float(h_grads[names.index(name)]) == pytest.approx(fd_h, rel=GRAD_RTOL), name
        assert float(g) == pytest.approx(fd, rel=GRAD_RTOL), name


def test_the_adjoint_stops_at_its_tolerance_above_the_round_off_floor():
    """On a thin Gent layer the exact Hessian-vector products leave a relative residual of
    a few 1e-12 that GMRES cannot go below: asked for 1e-12 it ground through its budget
    there (measured 25 iterations to 2.2e-12); at ADJOINT_RTOL the preconditioned solve
    is done in one (measured) and lands at the same floor."""
    from softridge import implicit, sensitivity

    sol, _ = solution_for(as_scene(300.0, 120.0, I_m=10.0), "coarse")
    disc, z, factor, hvp = sensitivity.adjoint_parts(sol, softridge.default_cache())
    tip = np.zeros(z.size)
    tip[int(disc.arrays.tip_uy)] = 1.0
    lam, stats = implicit.adjoint_solve(factor, hvp, tip)
    assert stats.krylov_iterations <= 3
    assert stats.relative_residual <= implicit.ADJOINT_RTOL  # measured: 2.2e-12
    tight, tight_stats = implicit.adjoint_solve(factor, hvp, tip, rtol=1e-12)
    assert tight_stats.krylov_iterations > 5 * max(stats.krylov_iterations, 1)  # the grind the default avoids
    assert np.linalg.norm(lam - tight) <= 1e-11 * np.linalg.norm(tight)  # measured: 1.3e-13


def test_warm_resolve_equals_cold_solve():
    """A re-solve on the same mesh reaches the discrete solution a cold solve finds."""
    cold = softridge.solve_ridge(300.0, 120.0, model="gent", I_m=12.0, resolution="coarse")
    warm = softridge.resolve_ridge(solution_for(as_scene(300.0, 120.0, I_m=10.0), "coarse")[0], I_m=12.0)
    assert warm.mesh.n_nodes == cold.mesh.n_nodes
    assert np.allclose(warm.mesh.nodes, cold.mesh.nodes)
    assert warm.ridge_height == pytest.approx(cold.ridge_height, rel=3e-14)  # measured: 5.0e-15
    assert np.max(np.abs(warm.displacement - cold.displacement)) < 1e-12  # measured: 1.5e-13


def test_jit_vmap_and_forward_mode():
    loss = jax.jit(lambda th, n: (softridge.beta_value(1.0, th, n, resolution="coarse") - 0.1) ** 2)
    g = jax.grad(loss, argnums=(0, 1))(120.0, 0.25)
    direct = jax.grad(lambda th, n: (softridge.beta_value(1.0, th, n, resolution="coarse") - 0.1) ** 2,
                      argnums=(0, 1))(120.0, 0.25)
    assert np.allclose(g, direct, rtol=1e-12)
    ns = jnp.array([0.25, 0.5])
    batched = jax.vmap(lambda n: softridge.beta_value(1.0, 120.0, n, resolution="coarse"))(ns)
    assert np.allclose(batched, [float(softridge.beta_value(1.0, 120.0, n, resolution="coarse")) for n in ns])
    with pytest.raises(TypeError, match="forward-mode"):
        jax.jvp(lambda n: softridge.beta_value(1.0, 120.0, n, resolution="coarse"), (0.3,), (1.0,))


@pytest.mark.parametrize("kwargs, match", [
    (dict(s=1.0, theta_s=190.0, n=0.3), r"^theta_s must lie in the open interval \(0°, 180°\), got 190\.0°$"),
    (dict(s=-1.0, theta_s=120.0, n=0.3), r"^s \(= γ_s/\(GH\)\) must lie in \[1e-08, 100000\] .*got -1\.0$"),
    (dict(s=1.0, theta_s=120.0, n=1.2), r"^n must lie in the open interval \(0, 1\), got 1\.2$"),
    (dict(s=1.0, theta_s=120.0, n=0.3, I_m=10.0, model="neo-hookean"),
     r"^I_m applies only to model='gent'; leave it None for 'neo-hookean'$"),
    (dict(s=1.0, theta_s=120.0, n=0.3, model="gent"), r"^model 'gent' needs I_m$"),
    (dict(s=1.0, theta_s=120.0, n=0.3, I_m=-2.0), r"^gent: I_m must be a finite number in \(0, ∞\), got -2\.0$"),
])
def test_bad_input_is_rejected_before_compute(kwargs, match):
    with pytest.raises(ValueError, match=match):
        softridge.beta_value(**kwargs)


@pytest.fixture(scope="module")
def synthetic():
    """Five thicknesses, Gent I_m = 10, n = 0.3, 2 % noise — generated by the library."""
    return softridge.synthetic_beta_data(np.logspace(0.0, 2.0, 5), 120.0, 0.3, 10.0, noise=0.02, seed=3,
                                         resolution="coarse")


FIT = dict(fit=("n", "I_m"), n=0.5, I_m=20.0, resolution="coarse")


@pytest.fixture(scope="module")
def two_thread_fit(synthetic):
    """The synthetic fit on two threads (the data generation's solutions in the default cache)."""
    return softridge.fit_beta(synthetic, **FIT, workers=2)


def test_fit_recovers_the_parameters_that_made_the_data(synthetic, two_thread_fit):
    res = two_thread_fit
    assert res.converged
    # the data generation solved these scenes: later points are warm re-solves, but for a
    # trust-region step to I_m ≈ 2 (measured) where the homotopy from I_m = 10 stalls at s = 100
    assert res.cold_solves <= 1 and res.warm_solves >= 4 * len(synthetic.s)
    # measured: n = 0.29970 ± 0.00210 (0.14 σ), I_m = 9.33 ± 1.92 (0.35 σ)
    for name, true in (("n", 0.3), ("I_m", 10.0)):
        assert abs(res.estimates[name] - true) <= 2.0 * res.standard_errors[name], name
        assert 0.0 < res.standard_errors[name] < 0.5 * true
    assert res.loss_history[-1] < 1e-3 * res.loss_history[0]
    assert res.evaluations < 20


@pytest.mark.parametrize("workers", [1, 2])
def test_the_fits_cold_solves_start_from_the_thicker_neighbour(workers):
    """Points the cache does not hold are solved in order of s (whatever the data's order),
    dealt to the threads in turn: each from the solution of its thread's previous (thicker)
    point (solve_ridge's initial_guess), and reach the discrete solution a solve from rest
    finds."""
    cache = softridge.SolverCache()
    s = np.array([1.9, 1.0, 2.6, 1.4])
    res = softridge.fit_beta((s, np.full(4, 0.1)), fit=("n",), theta_s=120.0, model="neo-hookean",
                             resolution="coarse", cache=cache, workers=workers)
    assert res.cold_solves == 4 and res.warm_solves == 0
    solutions = {key[0].s: sol for key, sol in cache.items("solution")}
    # the heads of the chains (1.0, 1.4, 1.9, 2.6), or (1.0, 1.9) and (1.4, 2.6)
    from_rest = {1: [1.0], 2: [1.0, 1.4]}[workers]
    assert sorted(x for x, sol in solutions.items() if not sol.timings["warm_start"]) == from_rest
    rest = softridge.solve_ridge(1.9, 120.0, resolution="coarse", cache=softridge.SolverCache())
    assert not rest.timings["warm_start"]
    assert solutions[1.9].ridge_height == pytest.approx(rest.ridge_height, rel=1e-11)  # the tolerance; measured 4.4e-16


def test_a_fit_on_two_threads_agrees_with_one(synthetic, two_thread_fit):
    """The estimates of two threads are those of one to the solver's tolerance (here one
    thread starts from rest, the two from the data generation's solutions)."""
    one = softridge.fit_beta(synthetic, **FIT, workers=1, cache=softridge.SolverCache())
    two = two_thread_fit
    assert two.evaluations == one.evaluations
    for name in ("n", "I_m"):  # measured: 7e-13 relative (I_m), 1e-14 (n)
        assert two.estimates[name] == pytest.approx(one.estimates[name], rel=1e-10, abs=0.0), name
        assert two.standard_errors[name] == pytest.approx(one.standard_errors[name], rel=1e-10), name
    np.testing.assert_allclose(two.beta_fit, one.beta_fit, rtol=1e-10)  # measured 7e-14


def test_a_fit_started_on_a_cheaper_mesh_reaches_the_same_optimum(synthetic, two_thread_fit):
    """Grid sequencing: converged first on the base mesh alone (no refinement; the coarse
    preset's name, so its sampling), the coarse fit from there finds the optimum the coarse
    fit from the far start finds, in fewer coarse evaluations."""
    from softridge.resolution import Resolution

    base = Resolution("coarse", 2, 2.0, 1.5, 16.0, 0)
    staged = softridge.fit_beta(synthetic, **FIT, start_resolution=base, workers=2)
    direct = two_thread_fit
    assert direct.start is None  # start_resolution "coarse" is the resolution itself: one stage
    first = staged.start
    assert first is not None and first.converged and first.resolution == "coarse"
    assert staged.converged and staged.resolution == "coarse" and staged.material.I_m == staged.estimates["I_m"]
    # measured: the base mesh's estimates 0.96 % (n) and 4.9 % (I_m) off the coarse ones; the
    # coarse fit from there agrees with the direct one to 7e-10 and 2.9e-8 (the fit's tol 1e-6)
    for name in ("n", "I_m"):
        assert first.estimates[name] != pytest.approx(direct.estimates[name], rel=1e-3), name
        assert staged.estimates[name] == pytest.approx(direct.estimates[name], rel=1e-6), name
    assert staged.evaluations < direct.evaluations  # measured: 4 against 8
    assert staged.wall_time >= first.wall_time
    assert staged.summary()["start"]["evaluations"] == first.evaluations


def test_a_start_mesh_that_cannot_solve_leaves_the_fit_at_its_resolution(monkeypatch):
    """A point the cheaper start mesh refuses: the fit runs at its resolution from the
    given values alone (no start recorded), as with start_resolution=None."""
    from softridge.resolution import Resolution

    fit_module = importlib.import_module("softridge.fit")
    base = Resolution("coarse", 2, 2.0, 1.5, 16.0, 0)
    asked = []

    def refuse_base(scene, res, *args, **kwargs):
        asked.append(res.refinements)
        if res == base:
            raise SolverError("stand-in refusal on the start mesh", {"scene": scene})
        return solution_for(scene, res, *args, **kwargs)

    monkeypatch.setattr(fit_module, "solution_for", refuse_base)
    data = (np.array([1.0, 1.4]), np.array([0.12, 0.1]))
    kw = dict(fit=("n",), theta_s=120.0, model="neo-hookean", resolution="coarse", workers=1)
    res = softridge.fit_beta(data, **kw, start_resolution=base, cache=softridge.SolverCache())
    alone = softridge.fit_beta(data, **kw, start_resolution=None, cache=softridge.SolverCache())
    assert asked[0] == 0 and set(asked[1:]) == {1}  # refused at the first point, then coarse only
    assert res.start is None and res.converged and res.summary()["start"] is None
    assert res.estimates["n"] == alone.estimates["n"] and res.evaluations == alone.evaluations


def test_a_failed_thread_stops_the_others(monkeypatch):
    """A point that cannot be solved ends the evaluation: the other thread finishes the point
    it is at and starts no other (thread 1 takes s = 1 and 3, thread 2 s = 2 and 4)."""
    import time

    fit_module = importlib.import_module("softridge.fit")
    started = []

    def refuse_s1(scene, *args, **kwargs):
        started.append(scene.s)
        if scene.s == 1.0:
            time.sleep(0.2)  # thread 2 has started its first point
            raise SolverError("stand-in refusal", {"scene": scene})
        time.sleep(0.5)  # thread 1 has failed by the time this point is done
        return solution_for(scene, *args, **kwargs)

    monkeypatch.setattr(fit_module, "solution_for", refuse_s1)
    s = np.array([1.0, 2.0, 3.0, 4.0])
    with pytest.raises(SolverError, match="stand-in refusal"):
        softridge.fit_beta((s, np.full(4, 0.1)), fit=("n",), theta_s=120.0, model="neo-hookean", resolution="coarse",
                           workers=2, cache=softridge.SolverCache())
    assert sorted(started) == [1.0, 2.0]


def test_beta_curve_is_beta_value_at_each_thickness(monkeypatch):
    """The curve of a fitted model (and the synthetic data, the command line's comparison):
    the scenes on two threads, each cold solve from its thread's previous point, give β of
    each scene solved alone."""
    from softridge.fit import beta_curve

    s = np.array([1.9, 1.0, 1.4])
    curve = beta_curve(s, 120.0, 0.3, resolution="coarse", cache=softridge.SolverCache(), workers=2)
    alone = [float(softridge.beta_value(x, 120.0, 0.3, resolution="coarse", cache=softridge.SolverCache())) for x in s]
    np.testing.assert_allclose(curve, alone, rtol=1e-12)  # measured 2.1e-14
    fit_module = importlib.import_module("softridge.fit")
    monkeypatch.setattr(fit_module, "solution_for", lambda *a, **k: pytest.fail("solved despite bad input"))
    with pytest.raises(ValueError, match="^s "):
        beta_curve([1.0, -1.0], 120.0, 0.3)
    with pytest.raises(ValueError, match="^workers must be an integer ≥ 1 or None, got 0$"):
        beta_curve([1.0], 120.0, 0.3, workers=0)
    assert beta_curve([], 120.0, 0.3).shape == (0,)


def test_fit_input_errors(synthetic):
    with pytest.raises(ValueError, match=r"^fit: unknown parameter 'I_m' for the neo-hookean law; "
                                         r"choose from \('n', 'amplitude'\)$"):
        softridge.fit_beta(synthetic, fit=("n", "I_m"), model="neo-hookean")
    with pytest.raises(ValueError, match=r"^fit: unknown parameter 'G' for the gent law; choose from \('n', 'I_m', "):
        softridge.fit_beta(synthetic, fit=("n", "G"))
    with pytest.raises(ValueError, match=r"^theta_s: give the solid angle \(degrees\) here or in the data file$"):
        softridge.fit_beta((synthetic.s, synthetic.beta), fit=("n",))


# ---------------------------------------------------------------------------- fits of data the fit did not make
# The fit solves coarse scenes that other tests solve through the `solve` fixture: `remember`
# hands those solutions to the fit's cache, so that these fits cost no new static solve.
LINEAR_THETA, LINEAR_S = 179.4, (0.01, 1.0, 100.0)  # solved coarse (test_ridge_physics), default (test_dissipation)


def _remember(solutions):
    from softridge.ridge import remember

    for sol in solutions:
        remember(sol)


def _within(res, true):
    """|estimate − truth| in units of the reported standard error."""
    return abs(res.estimates["n"] - true) / res.standard_errors["n"]


def test_fit_to_data_of_a_finer_resolution(solve):
    """β made on the default mesh, fitted on the coarse one. The coarse mesh's β is 0.03–0.19 %
    below the default mesh's (measured), so n comes out right, and the standard error is honest
    both with the data's σ = 2 % and from the residual scatter.

    The sampling of the travelling-wave integral is coarse in both: the coarse sampling's own
    bias (measured +0.7 … +3.3 % at 120°, s = 1 … 100, 3–8× its error estimate) would move n
    by 1.8 σ (σ = 2 %) or 3.4 σ (from the scatter) at 120° — a reported library issue, and a
    default-sampling data set costs a minute here."""
    s = np.array(LINEAR_S)
    data = np.array([softridge.beta(x, LINEAR_THETA, 0.3, solution=solve(x, LINEAR_THETA, resolution="default"),
                                    sampling="coarse").beta[0] for x in s])
    _remember(solve(x, LINEAR_THETA) for x in s)
    kw = dict(fit=("n",), theta_s=LINEAR_THETA, model="neo-hookean", n=0.5, resolution="coarse")
    with_sigma = softridge.fit_beta((s, data, 0.02 * data), **kw)
    from_scatter = softridge.fit_beta((s, data), **kw)
    for res in (with_sigma, from_scatter):
        assert res.converged and res.cold_solves == 0
        assert abs(res.estimates["n"] - 0.3) < 1e-3  # measured: +2.0e-4 (both)
    # measured: 0.30020 ± 0.00196 (0.1 σ) with σ = 2 %; 0.30020 ± 0.000081 (2.5 σ) from the scatter
    assert _within(with_sigma, 0.3) <= 0.5
    assert _within(from_scatter, 0.3) <= 3.0


def test_fit_linear_theory_with_the_large_deformation_model(solve):
    """Linear theory's β̂ (eq. beta_lin) fitted by the large-deformation β at θ_S = 179.4°,
    where the two agree within the coarse mesh's 0.5 %: the exponent that made β̂ comes out."""
    from softridge import linear

    s = np.array(LINEAR_S)
    data = np.asarray(linear.beta_hat(s, 0.3, 2.0 * np.cos(np.radians(LINEAR_THETA) / 2.0)))
    _remember(solve(x, LINEAR_THETA) for x in s)
    kw = dict(fit=("n",), theta_s=LINEAR_THETA, model="neo-hookean", n=0.5, resolution="coarse")
    with_sigma = softridge.fit_beta((s, data, 0.02 * data), **kw)
    from_scatter = softridge.fit_beta((s, data), **kw)
    for res in (with_sigma, from_scatter):
        assert res.converged and res.cold_solves == 0
        assert abs(res.estimates["n"] - 0.3) < 1e-3  # measured: −2.0e-4 (both)
        assert np.abs(res.beta_fit / data - 1.0).max() < 0.01  # measured: 0.55 %
    # measured: 0.29980 ± 0.00196 (0.1 σ) with σ = 2 %; 0.29980 ± 0.00050 (0.4 σ) from the scatter
    assert _within(with_sigma, 0.3) <= 0.5
    assert _within(from_scatter, 0.3) <= 2.0


def test_neo_hookean_data_fitted_with_gent(solve):
    """Neo-Hookean β (2 % noise) fitted with Gent's law: n comes out right, and I_m comes out
    large with a standard error larger still — the data do not bound I_m from above."""
    s = (10.0, 100.0, 316.0)  # the scenes of test_ridge_physics::test_gent_saturates_below_neo_hookean
    exact = np.array([softridge.beta(x, 120.0, 0.3, solution=solve(x, 120.0)).beta[0] for x in s])
    data = exact * (1.0 + 0.02 * np.random.default_rng(1).standard_normal(len(s)))
    _remember(solve(x, 120.0, model="gent", I_m=10.0) for x in s)  # warm starts for the Gent scenes
    res = softridge.fit_beta((np.array(s), data, 0.02 * exact), fit=("n", "I_m"), theta_s=120.0, n=0.5, I_m=20.0,
                             resolution="coarse", max_iterations=6)
    assert res.converged and res.model == "gent"
    # measured: n = 0.3018 ± 0.0026 (0.7 σ), I_m = 1358 ± 6709 (Gent's I_m = 10 lowers h_r by 15 % at s = 316)
    assert _within(res, 0.3) <= 3.0
    assert res.estimates["I_m"] > 100.0
    assert res.standard_errors["I_m"] > 0.5 * res.estimates["I_m"]


def test_cli_fit_writes_estimates_and_figure(synthetic, tmp_path, capsys):
    from softridge.cli import main

    path = softridge.save_beta_data(synthetic, tmp_path / "synthetic.csv")
    rc = main(["fit", str(path), "--fit", "n,I_m", "--Im0", "20", "--resolution", "coarse", "--json",
               "--out", str(tmp_path / "fit")])
    assert rc == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for key in ("n", "I_m", "n_err", "I_m_err", "loss", "evaluations"):
        assert np.isfinite(out[key]), key
    assert abs(out["n"] - 0.3) <= 2 * out["n_err"]
    assert (tmp_path / "fit.png").stat().st_size > 10_000


def test_cli_fit_reports_malformed_csv(tmp_path, capsys):
    from softridge.cli import main

    bad = tmp_path / "bad.csv"
    bad.write_text("# softridge beta data v1\n# theta_s: 120 deg\nGH/gamma_s,beta\n1.0,abc\n")
    assert main(["fit", str(bad)]) == 2
    assert "row 1" in capsys.readouterr().err


def test_shipped_synthetic_data_set_is_labelled_and_loads():
    from pathlib import Path

    path = Path(__file__).parents[1] / "examples" / "data" / "synthetic_beta_gent.csv"
    data = softridge.load_beta_data(path)
    assert data.synthetic
    assert "synthetic" in path.name
    assert any("SYNTHETIC" in note for note in data.notes)
    assert len(data) >= 8 and data.beta_err is not None
