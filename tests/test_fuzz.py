"""Property-based fuzzing of every public entry point (issue 7, item 4).

The property, for random and adversarial inputs (NaN, ±inf, 0, negative, huge, tiny,
wrong types, numpy arrays where scalars go): a call either returns a finite result or
raises a library error with a clear message —

* ``ValueError`` whose message names the offending parameter,
* ``softridge.SolverError`` — only where the input makes it expected: a stand-in solve
  raised it, or a scene lies where the solver is known to stop,
* a ``TypeError`` the library raises deliberately ("<parameter> must be …"),

never a low-level exception from numpy/JAX/Python (ZeroDivisionError, IndexError,
AttributeError, OverflowError, a generic TypeError, …), never NaN, never a hang. The
command line exits with 0, 2 (bad input) or 3 (solver failure), never with a traceback.

Most tests corrupt one argument of a valid call at a time, so the error message must
name exactly that argument. To stay fast, validation-only tests replace the expensive
stage right after validation by a stand-in (`Reached` means "validation passed"; then
every argument must indeed be valid); real computes all use one coarse solution
(s = 1, θ_S = 120°) or its own mesh, and a real coarse solve in that range must converge.
"""

from __future__ import annotations

import importlib
import json
import math
import numbers
import os
import re
import types

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import softridge
from softridge import asymptotics, differentiable, fit, linear, units
from softridge.checks import validate_n
from softridge.cli import main as cli_main
from softridge.data import METADATA_KEYS, load_beta_data
from softridge.dissipation import DEPTH_RANGE, Sampling, get_sampling
from softridge.fit import LOSSES, METHODS, N_BOUNDS
from softridge.materials import FORMULATIONS, MODELS, Gent, Material, NeoHookean, as_material
from softridge.resolution import PRESETS, Resolution, get_resolution
from softridge.scene import S_RANGE, Scene, as_scene, check_s, check_theta
from softridge.solution import RidgeSolution
from softridge.solver_cache import resolve_cache
from softridge.tip import compare_tip

BETA_MODULE = importlib.import_module("softridge.beta")  # `softridge.beta` is the function
RIDGE_MODULE = importlib.import_module("softridge.ridge")
FORCE_MODULE = importlib.import_module("softridge.force")  # `softridge.force_at` is the function


SCALE = int(os.environ.get("SOFTRIDGE_FUZZ_SCALE", "1"))  # e.g. 10 for a deeper (slower) run


def fuzz(max_examples: int):
    return settings(max_examples=max_examples * SCALE, deadline=None, database=None, print_blob=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                           HealthCheck.data_too_large, HealthCheck.filter_too_much])


# --------------------------------------------------------------------------- adversarial values


class _Opaque:
    """An object neither float() nor numpy can make a number of."""

    def __repr__(self):
        return "<opaque>"


SPECIAL = (math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1.0, 0.5, 2.0, 120.0, 179.9, 1e-8, 1e5, 1e300, -1e300,
           1e-300, 5e-324, 1e308, 1e-12)
WRONG = (None, "", "x", "1.0", "nan", [], [0.5], [0.5, 0.7], (), {}, {"s": 1.0}, 1j, 0.5 + 1j,
         np.complex128(0.5 + 1j), True, False, 10**400, -(10**400), np.array([]), np.array([0.5, 0.7]),
         np.array(0.5), np.array([[0.5]]), np.float32(0.5), np.int64(3), np.array(["a"]), _Opaque())


def adversarial():
    return st.one_of(st.sampled_from(SPECIAL), st.sampled_from(WRONG), st.floats(allow_nan=True, allow_infinity=True),
                     st.integers(-10**6, 10**6), st.text(max_size=4))


def _names(message: str, names) -> bool:
    return any(re.search(rf"(?<!\w){re.escape(n)}(?!\w)", message) for n in names)


def check(call, *names, result=lambda r: r, solver_error=None):
    """Run ``call``. A library error must name one of ``names``; a return value, mapped by
    ``result`` to numbers, must be finite. A `SolverError` is accepted only where
    ``solver_error(err)`` says it is expected (by default never). Anything else propagates
    and fails the test."""
    try:
        out = call()
    except softridge.SolverError as err:
        if solver_error is None:
            raise
        assert str(err) and solver_error(err), f"unexpected SolverError: {err}"
        return None
    except ValueError as err:
        assert _names(str(err), names), f"ValueError that names none of {names}: {err}"
        return None
    except TypeError as err:
        assert _names(str(err), names) and "must be" in str(err), f"not a deliberate TypeError: {err!r}"
        return None
    values = result(out)
    for v in values if isinstance(values, (tuple, list)) else (values,):
        arr = np.asarray(v, dtype=float)
        assert np.all(np.isfinite(arr)), f"non-finite result {arr!r}"
    return out


class Reached(Exception):
    """Raised by stand-ins for the compute after validation: the inputs were accepted."""


def _reached(*args, **kwargs):
    raise Reached


@pytest.fixture(scope="module")
def sol(solve):
    return solve(1.0, 120.0, resolution="coarse")


STAND_IN = "fuzz stand-in"  # the messages of the stand-ins' SolverErrors start with it


def _from_stand_in(err) -> bool:
    return str(err).startswith(STAND_IN)


class SolutionStandIn:
    """`ridge.solution_for` without solving: the coarse (1, 120°, Neo-Hookean) scene is the
    fixture's solution, any other scene fails with a SolverError. It records the scenes asked
    for, which must be validated `Scene`s (the entry points validate before any solve)."""

    def __init__(self, sol):
        self.sol = sol
        self.reset()

    def reset(self):
        """Forget the calls (the fixture is shared by a test's examples: call this first)."""
        self.calls, self.failed = [], []

    def __call__(self, scene, resolution="default", cache=None, neighbour=None):
        assert isinstance(scene, Scene), f"solution_for got {scene!r}, not a Scene"
        assert neighbour is None or isinstance(neighbour, RidgeSolution)
        res = get_resolution(resolution)
        resolve_cache(cache)
        self.calls.append(scene)
        if scene == self.sol.scene and res == PRESETS["coarse"]:
            return self.sol, "cached"
        self.failed.append(scene)
        raise softridge.SolverError(f"{STAND_IN}: scene not solved", {"suggestion": "none"})


@pytest.fixture
def no_solves(monkeypatch, sol):
    """The stand-in on every module that looks solutions up (differentiable, fit)."""
    stand_in = SolutionStandIn(sol)
    monkeypatch.setattr(differentiable, "solution_for", stand_in)
    monkeypatch.setattr(fit, "solution_for", stand_in)
    return stand_in


def _material_names(value):
    """The names a bad material argument may be reported under: a number there is Gent's
    I_m (beta_value's slot), a string is the law's name (as ``model``)."""
    return ("material", "I_m", "model") if isinstance(value, str) else ("material", "I_m")


def _names_for(which, value):
    return _material_names(value) if which == "material" else (which,)


# --------------------------------------------------------------------------- solve_ridge, resolve_ridge

SOLVE_BASE = ({"s": 1.0, "theta_s": 120.0, "material": None, "model": "neo-hookean", "I_m": None,
               "resolution": "coarse"},
              {"s": 300.0, "theta_s": 100.0, "material": None, "model": "gent", "I_m": 10.0,
               "resolution": "default"},
              {"s": 1e-3, "theta_s": 60.0, "material": Gent(10.0, formulation="paper"), "model": None, "I_m": None,
               "resolution": "fine"})


@fuzz(200)
@given(base=st.sampled_from(SOLVE_BASE), which=st.sampled_from(list(SOLVE_BASE[0]) + [
    "newton_options", "continuation_options", "initial_guess", "cache"]), value=adversarial())
def test_solve_ridge_validates_before_compute(monkeypatch, base, which, value):
    monkeypatch.setattr(RIDGE_MODULE, "scene_mesh", _reached)
    kwargs = dict(base, **{which: value})
    try:
        check(lambda: softridge.solve_ridge(**kwargs), *_names_for(which, value))
    except Reached:  # accepted: then every parameter is valid
        p = as_scene(kwargs["s"], kwargs["theta_s"], kwargs["material"], model=kwargs["model"], I_m=kwargs["I_m"])
        assert S_RANGE[0] <= p.s <= S_RANGE[1] and 0 < p.theta_s < 180 and isinstance(p.material, Material)
        get_resolution(kwargs["resolution"])
        assert isinstance(kwargs.get("newton_options", softridge.NewtonOptions()), softridge.NewtonOptions)
        assert isinstance(kwargs.get("continuation_options", softridge.ContinuationOptions()),
                          softridge.ContinuationOptions)
        assert kwargs.get("initial_guess") is None or isinstance(kwargs["initial_guess"], RidgeSolution)
        resolve_cache(kwargs.get("cache"))


@fuzz(3)
@given(theta=st.floats(120.0, 179.9))
def test_solve_ridge_coarse_results_are_finite(theta):
    """Real coarse solves, θ_S ≥ 120° at s = 1 (the fixture's mesh: no new compilation):
    each must converge (no SolverError accepted) to finite fields."""
    res = check(lambda: softridge.solve_ridge(1.0, theta, resolution="coarse"), "theta_s",
                result=lambda r: (r.ridge_height, r.tip_angle, r.error_estimate, r.displacement, r.pressure))
    assert res is not None and res.converged and res.theta_s == theta and res.resolution == "coarse"


RESOLVE_BASE = {"s": 1.0, "theta_s": 120.0, "material": None, "I_m": None, "max_halvings": 8,
                "newton_options": softridge.NewtonOptions(), "cache": None}


@fuzz(120)
@given(which=st.sampled_from(list(RESOLVE_BASE) + ["solution"]), value=adversarial())
def test_resolve_ridge_validates_before_compute(monkeypatch, sol, which, value):
    monkeypatch.setattr(RIDGE_MODULE, "workspace", _reached)
    kwargs = dict(RESOLVE_BASE, solution=sol)
    kwargs[which] = value
    try:
        check(lambda: softridge.resolve_ridge(**kwargs), *_names_for(which, value))
    except Reached:  # accepted: then every parameter is valid (the fixture is Neo-Hookean: no I_m)
        assert kwargs["s"] is None or check_s(kwargs["s"]) > 0
        assert kwargs["theta_s"] is None or 0 < check_theta(kwargs["theta_s"]) < 180
        assert kwargs["I_m"] is None
        assert kwargs["material"] is None or isinstance(as_material(kwargs["material"]), NeoHookean)
        assert isinstance(kwargs["newton_options"], softridge.NewtonOptions)
        assert isinstance(kwargs["max_halvings"], numbers.Integral) and kwargs["max_halvings"] >= 0
        resolve_cache(kwargs["cache"])


@fuzz(3)
@given(s=st.floats(0.95, 1.05), theta=st.floats(118.0, 122.0))
def test_resolve_ridge_small_steps_are_finite(sol, s, theta):
    """Small warm steps from the fixture must converge (no SolverError accepted)."""
    r = check(lambda: softridge.resolve_ridge(sol, s=s, theta_s=theta), "s", "theta_s",
              result=lambda r: (r.ridge_height, r.tip_angle, r.displacement))
    assert r is not None and r.converged and (r.s, r.theta_s) == (s, theta) and r.mesh is sol.mesh


# --------------------------------------------------------------------------- β, fields, tip


BETA_BASE = {"s": 1.0, "theta_s": 120.0, "n": 0.25, "material": None, "model": "neo-hookean", "I_m": None,
             "resolution": "coarse", "sampling": None, "cache": None}


def _validating_solve(scene, resolution="default", cache=None):
    """Stand-in of `solve_ridge` as `beta` calls it: a validated Scene, then the solve's own checks."""
    assert isinstance(scene, Scene), f"beta passed {scene!r}, not a Scene"
    get_resolution(resolution)
    resolve_cache(cache)
    raise Reached


@fuzz(120)
@given(which=st.sampled_from(list(BETA_BASE) + ["solution"]), value=adversarial(), given_solution=st.booleans(),
       several=st.booleans())
def test_beta(monkeypatch, sol, which, value, given_solution, several):
    """β from the coarse solution (real compute) or up to the solve (stand-in)."""
    monkeypatch.setattr(RIDGE_MODULE, "solve_ridge", _validating_solve)  # what ridge.solved calls
    kwargs = dict(BETA_BASE, n=[0.25, 0.5] if several else 0.25)
    if given_solution:
        kwargs["solution"] = sol
    kwargs[which] = value
    try:
        res = check(lambda: softridge.beta(**kwargs), *_names_for(which, value),
                    result=lambda r: (r.beta, r.beta_linear, r.beta_hat_inf, r.error_estimate,
                                      [list(p.values()) for p in r.error_parts]))
    except Reached:  # accepted up to the solve: then every argument is valid
        assert kwargs.get("solution") is None
        as_scene(kwargs["s"], kwargs["theta_s"], kwargs["material"], model=kwargs["model"], I_m=kwargs["I_m"])
        assert all(0 < validate_n(v) < 1 for v in np.atleast_1d(np.asarray(kwargs["n"], dtype=object)))
        assert kwargs["sampling"] is None or get_sampling(kwargs["sampling"])
        return
    if res is not None:  # dissipation is positive, up to the discretisation error (n → 0: β → 0)
        assert len(res.beta) >= 1 and all(b > 0 or abs(b) <= e for b, e in zip(res.beta, res.error_estimate,
                                                                                  strict=True))


@fuzz(100)
@given(which=st.sampled_from(["s", "theta_s", "n", "material", "I_m", "model", "resolution", "sampling", "cache"]),
       value=adversarial(), height=st.booleans())
def test_beta_value_and_ridge_height_value(no_solves, which, value, height):
    """beta_value / ridge_height_value: a scene other than the fixture's raises the stand-in's
    SolverError (as itself, not wrapped by jax.pure_callback); the fixture's scene is computed
    for real. A bad argument is rejected before any solve."""
    no_solves.reset()
    if height and which in ("n", "sampling"):
        which = "s"
    kwargs = {"s": 1.0, "theta_s": 120.0, "material": None, "I_m": None, "model": None, "resolution": "coarse",
              "cache": None}
    if not height:
        kwargs |= {"n": 0.25, "sampling": None}
    kwargs[which] = value
    fn = softridge.ridge_height_value if height else softridge.beta_value
    raised = []
    out = check(lambda: float(fn(**kwargs)), *_names_for(which, value),
                solver_error=lambda err: raised.append(err) or _from_stand_in(err))
    if out is not None:  # computed: from the fixture's solution
        assert no_solves.calls and not no_solves.failed
    elif raised:  # the stand-in refused a scene the call had validated
        assert no_solves.failed and no_solves.failed[-1] != no_solves.sol.scene
    else:  # rejected: before any solve
        assert not no_solves.calls


@fuzz(40)
@given(which=st.sampled_from(["solution", "n", "depths", "sampling", "cache"]),
       value=st.one_of(adversarial(), st.lists(st.floats(DEPTH_RANGE[0], 1.0), min_size=1, max_size=2)),
       depths=st.one_of(st.none(), st.lists(st.floats(DEPTH_RANGE[0], 1.0), min_size=1, max_size=2)))
def test_dissipation_fields(sol, which, value, depths):
    kwargs = {"solution": sol, "n": 0.25, "depths": depths, "sampling": "coarse", "cache": None, which: value}
    if which == "depths" and isinstance(value, list) and len(value) > 2:
        kwargs["depths"] = value[:2]  # one compilation per line count: keep to 1 or 2 lines
    check(lambda: softridge.dissipation_fields(**kwargs), which,
          result=lambda f: (f.X, f.Y, f.power_density, f.stored_energy_rate, f.dissipation_density, f.n))


@pytest.mark.filterwarnings("ignore:Polyfit may be poorly conditioned")  # R drawn with repeated values
@fuzz(25)
@given(which=st.sampled_from(["solution", "n", "R", "Phi", "sampling", "cache"]),
       value=st.one_of(adversarial(), st.lists(st.floats(1e-3, 0.5), min_size=1, max_size=2)),
       Phi=st.floats(-3.0, -0.2))
def test_compare_tip(sol, which, value, Phi):
    kwargs = {"solution": sol, "n": 0.25, "R": [3e-3, 1e-2], "Phi": Phi, "sampling": "coarse", "cache": None,
              which: value}
    if isinstance(kwargs["R"], list) and len(kwargs["R"]) > 2:
        kwargs["R"] = kwargs["R"][:2]
    c = check(lambda: compare_tip(**kwargs), which,
              result=lambda c: (c.R, c.epsilon, c.epsilon_asymptotic, c.ratio, c.n))
    if c is not None and c.R.size > 1 and len(set(c.R.tolist())) > 1:
        assert math.isfinite(c.exponent)


# --------------------------------------------------------------------------- fit (validation only)


FIT_BASE = {"data": ([2.0, 4.0, 8.0], [0.3, 0.35, 0.4]), "fit": ("n",), "theta_s": 120.0, "material": None,
            "model": None, "n": 0.5, "I_m": None, "amplitude": 1.0, "resolution": "coarse",
            "start_resolution": "coarse", "max_iterations": 5,
            "tol": 1e-6, "loss": "linear", "f_scale": 1.0, "method": "trf", "cache": None}


def _data_values():
    arrays = st.one_of(adversarial(), st.lists(st.one_of(st.floats(), st.sampled_from(WRONG[:8])), max_size=3))
    return st.one_of(adversarial(), st.tuples(arrays, arrays), st.tuples(arrays, arrays, arrays),
                     st.tuples(st.just([1.0, 2.0]), st.just([0.3, 0.4]), arrays))


def _fit_names(which, value):
    if which == "data":  # messages name the data ("data: …", "data row 3: beta …")
        return ("data",)
    return _names_for(which, value)


@fuzz(80)
@given(which=st.sampled_from(list(FIT_BASE)), value=adversarial(), data=_data_values())
def test_fit_beta_validates_arguments(no_solves, which, value, data):
    """No scene other than the fixture's solves (stand-in). A bad argument is rejected,
    naming it, before any solve; a valid call reaches the solves and the stand-in's
    SolverError at the starting values propagates as itself (a fit from the fixture's
    scene alone must return finite estimates)."""
    no_solves.reset()
    kwargs = dict(FIT_BASE, **{which: data if which == "data" else value})
    raised = []
    out = check(lambda: softridge.fit_beta(**kwargs), *_fit_names(which, value),
                solver_error=lambda err: raised.append(err) or _from_stand_in(err),
                result=lambda r: (list(r.estimates.values()), r.loss, r.beta_fit))
    if not no_solves.calls:  # rejected before any solve
        assert out is None and not raised
        return
    # reached the solves: every argument was valid
    scene = no_solves.calls[0]
    assert scene.theta_s == check_theta(kwargs["theta_s"]) and S_RANGE[0] <= scene.s <= S_RANGE[1]
    assert kwargs["method"] in METHODS and kwargs["loss"] in LOSSES and get_resolution(kwargs["resolution"])
    assert 0 < validate_n(kwargs["n"]) < 1
    if raised:  # at the starting values, by the stand-in, for a scene it does not solve
        assert out is None and no_solves.failed and no_solves.failed[-1] != no_solves.sol.scene
    else:  # every data point is the fixture's scene
        assert out is not None and not no_solves.failed and set(no_solves.calls) == {no_solves.sol.scene}
        assert N_BOUNDS[0] <= out.estimates["n"] <= N_BOUNDS[1]


@fuzz(3)
@given(beta=st.lists(st.floats(0.05, 2.0), min_size=2, max_size=3), with_err=st.booleans(),
       which=st.sampled_from(["n", "amplitude"]), loss=st.sampled_from(LOSSES), method=st.sampled_from(METHODS),
       n=st.floats(0.1, 0.9))
def test_fit_beta_runs_on_the_fixture_scene(no_solves, beta, with_err, which, loss, method, n):
    """Every data point at the fixture's scene: the stand-in serves the solution, the fit
    runs for real (β and its exact Jacobian) and must return finite, in-bound estimates."""
    no_solves.reset()
    data = ([1.0] * len(beta), beta) + (([0.1 * b for b in beta],) if with_err else ())
    r = check(lambda: softridge.fit_beta(data, fit=(which,), theta_s=120.0, n=n, resolution="coarse",
                                         max_iterations=3, loss=loss, method=method), "fit",
              result=lambda r: (list(r.estimates.values()), r.loss, r.beta_fit, list(r.standard_errors.values())))
    assert r is not None and r.fitted == (which,) and r.model == "neo-hookean" and r.robust_loss == loss
    assert not no_solves.failed and set(no_solves.calls) == {no_solves.sol.scene}
    assert N_BOUNDS[0] <= r.estimates["n"] <= N_BOUNDS[1] and r.estimates["amplitude"] > 0
    assert (which == "n" or r.estimates["n"] == n) and (which == "amplitude" or r.estimates["amplitude"] == 1.0)
    assert r.evaluations >= 1 and r.cold_solves == r.warm_solves == 0
    assert r.beta_fit.shape == (len(beta),) and np.all(r.beta_fit > 0)


# --------------------------------------------------------------------------- linear theory, tip asymptotics

LINEAR = {
    "beta_hat": (linear.beta_hat, {"s": 1.0, "n": 0.5, "gamma_ratio": 1.0}),
    "beta_hat_inf": (linear.beta_hat_inf, {"n": 0.5, "gamma_ratio": 1.0}),
    "ridge_height": (linear.ridge_height, {"s": 1.0, "gamma_ratio": 1.0}),
    "surface_profile": (linear.surface_profile, {"X": 0.5, "s": 1.0, "gamma_ratio": 1.0}),
}


@fuzz(200)
@given(name=st.sampled_from(list(LINEAR)), data=st.data(),
       value=st.one_of(adversarial(), st.lists(st.floats(1e-3, 1.0), min_size=1, max_size=2).map(np.array)))
def test_linear(name, data, value):
    fn, base = LINEAR[name]
    which = data.draw(st.sampled_from(list(base)))
    kwargs = dict(base, **{which: value})
    check(lambda: np.asarray(fn(**kwargs)), which)


EPS_BASE = {"R": 0.01, "Phi": -2.0, "theta_s_deg": 120.0, "n": 0.5, "s": 1.0}


@fuzz(200)
@given(which=st.sampled_from(list(EPS_BASE)), value=adversarial())
def test_epsilon_asymptotic(which, value):
    kwargs = dict(EPS_BASE, **{which: value})
    check(lambda: np.asarray(asymptotics.epsilon_asymptotic(**kwargs)), which)


# --------------------------------------------------------------------------- units

UNIT_FUNCTIONS = {
    "surface_number": (units.surface_number, {"G": 1e3, "gamma_s": 0.036, "H": 36e-6}),
    "thickness": (units.thickness, {"G": 1e3, "gamma_s": 0.036, "s": 1.0}),
    "theta_from_gamma": (units.theta_from_gamma, {"gamma": 0.05, "gamma_s": 0.036}),
    "gamma_from_theta": (units.gamma_from_theta, {"theta_s_deg": 120.0, "gamma_s": 0.036}),
    "characteristic_speed": (units.characteristic_speed, {"G": 1e3, "gamma_s": 0.036, "relaxation_time": 1e-3}),
    "dissipated_power": (units.dissipated_power, {"beta": 0.3, "gamma": 0.05, "U": 1e-6, "U_star": 0.036, "n": 0.5}),
    "dissipative_force": (units.dissipative_force, {"beta": 0.3, "gamma": 0.05, "U": 1e-6, "U_star": 0.036,
                                                    "n": 0.5}),
}
UNIT_NAMES = {"theta_s_deg": "theta_s"}  # the name a message uses for an argument


@fuzz(200)
@given(name=st.sampled_from(list(UNIT_FUNCTIONS)), data=st.data(), value=adversarial())
def test_unit_conversions(name, data, value):
    fn, base = UNIT_FUNCTIONS[name]
    which = data.draw(st.sampled_from(list(base)))
    kwargs = dict(base, **{which: value})
    check(lambda: fn(**kwargs), UNIT_NAMES.get(which, which))


EXPERIMENT = {"G": 1e3, "gamma_s": 0.036, "H": 36e-6, "U": 1e-6, "relaxation_time": 1e-3}


@fuzz(150)
@given(which=st.sampled_from(list(EXPERIMENT) + ["gamma", "theta_s"]), value=adversarial(), by_gamma=st.booleans())
def test_experiment(which, value, by_gamma):
    kwargs = dict(EXPERIMENT, **({"gamma": 0.05} if by_gamma else {"theta_s": 120.0}))
    kwargs[which] = value

    def run():
        e = units.Experiment(**kwargs)
        return e.s, e.U_star, e.gamma, e.theta_s, e.power(0.3, 0.5), e.force(0.3, 0.5)

    # power/force overflow names the quantities of D = β γ U (U/U*)^n
    check(run, which, "U", "U_star")


@fuzz(150)
@given(which=st.sampled_from(list(EXPERIMENT) + ["n", "gamma", "theta_s", "model", "I_m", "resolution"]),
       value=adversarial())
def test_force_at(monkeypatch, which, value):
    calls = []

    def beta_stub(scene, n=None, resolution="default", **kwargs):  # as force_at calls `beta`
        assert isinstance(scene, Scene), f"force_at passed {scene!r}, not a Scene"
        get_resolution(resolution)
        calls.append((scene, validate_n(n)))
        return types.SimpleNamespace(beta=(0.3,))

    monkeypatch.setattr(FORCE_MODULE, "compute_beta", beta_stub)
    kwargs = dict(EXPERIMENT, n=0.5, theta_s=120.0, resolution="coarse")
    kwargs[which] = value
    if which == "gamma" and value is not None:
        kwargs["theta_s"] = None  # one of the two
    names = (which, "s (= γ_s/(GH))", "U", "U_star") if which in EXPERIMENT else (which,)
    r = check(lambda: softridge.force_at(**kwargs), *names,
              result=lambda r: (r.beta, r.power, r.force, r.s, r.theta_s, r.U_star, r.n))
    if r is not None:  # β of the experiment's scene, and D = β γ U (U/U*)^n from it
        (scene, n), = calls
        assert (scene.s, scene.theta_s, n) == (r.s, r.theta_s, r.n) and r.beta == 0.3
        assert r.power == r.experiment.power(0.3, n) and r.force == r.experiment.force(0.3, n)


@fuzz(100)
@given(value=adversarial(), unit=st.one_of(st.sampled_from(["m", "mm", "um", "µm", "nm", " m "]), adversarial()),
       text=st.one_of(st.text(max_size=12), st.sampled_from(["1 kPa", "36 mN/m", "1e400 Pa", "1e-400 Pa", "-1 Pa",
                                                             "120 deg", "1 um/s", "3", "nan Pa", "1 xPa"])),
       kind=st.one_of(st.none(), st.sampled_from(["pressure", "angle", "speed", "x"]), adversarial()))
def test_unit_parsers(value, unit, text, kind):
    check(lambda: units.parse_length(value, unit), "length", "length unit")
    check(lambda: units.parse_quantity_string(text, kind), "kind", "unit", "expected", "no unit", "is not finite")


# --------------------------------------------------------------------------- data files

_FORMAT = st.sampled_from(["# softridge beta data v1", "#softridge   beta data v1", "# softridge beta data v2",
                           "softridge beta data v1", "# something else", ""])
_META_VALUE = st.one_of(
    st.sampled_from(["1 kPa", "1000 Pa", "36 mN/m", "0.036 N/m", "120 deg", "120°", "50 mN/m", "true", "false",
                     "gent", "neo-hookean", "10", "0.5", "nan Pa", "inf deg", "-1 kPa", "0 Pa", "1e-300 Pa",
                     "1e300 MPa", "1e400 Pa", "180 deg", "0 deg", "x", "", "1e-320 N/m", "200 mN/m", "1e300 N/m"]),
    st.text(max_size=8))
_META_LINE = st.builds(lambda k, sep, v: f"# {k}{sep} {v}", st.sampled_from(METADATA_KEYS + ("foo", "", "theta")),
                       st.sampled_from([":", ":", "", "="]), _META_VALUE)
_SCENES = st.sampled_from([[], ["# G: 1 kPa", "# gamma_s: 36 mN/m", "# theta_s: 120 deg"], ["# theta_s: 90 deg"],
                           ["# G: 1 kPa", "# gamma_s: 36 mN/m", "# gamma: 50 mN/m"],
                           ["# G: 1e-300 Pa", "# gamma_s: 1e300 N/m", "# theta_s: 120 deg"]])
_HEADER = st.sampled_from(["H [um],beta,beta_err", "H [m],beta", "GH/gamma_s,beta", "beta, H [mm]", "H [nm],beta",
                           "H [um],beta,beta_err,extra", "H [furlong],beta", "beta", "H [um],H [m],beta",
                           "H [um],beta,beta", '"H [um]",beta', "H [um];beta", "", "GH/gamma_s,beta,beta_err"])
_NUMBER = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.floats(1e-3, 1e3).map(str),
                    st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e-320", "5e-324", "1e308", "1e-308", "1e400",
                                     "x", "", " 1 ", '"3"', "1e-310"]))
_ROW = st.lists(_NUMBER, min_size=1, max_size=4).map(",".join)
_GARBAGE = st.one_of(st.text(max_size=20), st.sampled_from(["#", "# note", "#:", "\x00", '"unterminated, 1',
                                                            "x" * 200_000, "1," * 5000]))


@st.composite
def _csv_text(draw):
    lines = [draw(_FORMAT)] + draw(_SCENES) + draw(st.lists(_META_LINE, max_size=3))
    lines += [draw(_HEADER)] + draw(st.lists(_ROW, max_size=4))
    for _ in range(draw(st.integers(0, 2))):
        lines.insert(draw(st.integers(0, len(lines))), draw(_GARBAGE))
    return draw(st.sampled_from(["\n", "\r\n"])).join(lines)


@pytest.fixture(scope="module")
def csv_path(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz") / "beta.csv"


def _check_loaded(path):
    try:
        d = load_beta_data(path)
    except ValueError as err:
        assert str(err).startswith(str(path)), f"the message does not name the file: {err}"
        return None
    assert len(d) >= 1 and np.all(np.isfinite(d.s)) and np.all(d.s > 0)
    assert np.all(np.isfinite(d.beta)) and np.all(d.beta >= 0)
    assert d.beta_err is None or (np.all(np.isfinite(d.beta_err)) and np.all(d.beta_err > 0))
    assert d.H is None or (np.all(np.isfinite(d.H)) and np.all(d.H > 0))
    assert 0 < d.theta_s < 180 and (d.gamma is None or 0 < d.gamma < math.inf)
    return d


@pytest.mark.filterwarnings("ignore:Generating overly large repr")
@fuzz(200)
@given(text=_csv_text())
def test_load_beta_data_text(csv_path, text):
    csv_path.write_text(text, encoding="utf-8", errors="surrogatepass")
    _check_loaded(csv_path)


@fuzz(30)
@given(raw=st.binary(max_size=200))
def test_load_beta_data_bytes(csv_path, raw):
    csv_path.write_bytes(b"# softridge beta data v1\n" + raw)
    _check_loaded(csv_path)


# --------------------------------------------------------------------------- constructors

SAMPLING_BASE = {"lines_per_octave": 4, "points": 160, "first_depth": 4.0}
RESOLUTION_BASE = {"name": "r", "elements_per_arm": 2, "ring_ratio": 2.0, "column_growth": 1.5, "width_factor": 16.0,
                   "refinements": 1, "tip_fraction": 1e-4}


@fuzz(150)
@given(which=st.sampled_from(list(SAMPLING_BASE)), value=adversarial())
def test_sampling_constructor(which, value):
    s = check(lambda: Sampling(**dict(SAMPLING_BASE, **{which: value})), which, result=lambda s: ())
    if s is not None:
        assert s.lines_per_octave >= 2 and s.lines_per_octave % 2 == 0 and s.points >= 8
        assert 0 < s.first_depth < math.inf


@fuzz(200)
@given(which=st.sampled_from(list(RESOLUTION_BASE)), value=adversarial())
def test_resolution_constructor(which, value):
    r = check(lambda: Resolution(**dict(RESOLUTION_BASE, **{which: value})), which, result=lambda r: ())
    if r is not None:
        assert r.elements_per_arm >= 1 and r.refinements >= 0 and r.ring_ratio > 1 and r.column_growth > 1
        assert 0 < r.width_factor < math.inf and 0 < r.tip_fraction < 1 and get_resolution(r) is r


MATERIAL_BASE = ({"material": None, "model": "gent", "I_m": 10.0, "formulation": "isochoric"},
                 {"material": None, "model": None, "I_m": None, "formulation": "paper"},
                 {"material": "gent", "model": None, "I_m": 3.0, "formulation": None},
                 {"material": NeoHookean(), "model": None, "I_m": None, "formulation": "paper"})


def _law(kwargs):
    """The law a valid as_material call means."""
    m, model = kwargs["material"], kwargs["model"]
    if isinstance(m, Material):
        return type(m)
    name = m if isinstance(m, str) else model
    return softridge.materials.MATERIALS[name or ("gent" if kwargs["I_m"] is not None else "neo-hookean")]


CONSTRUCTOR_ARGUMENTS = {"as_material": ("material", "model", "I_m", "formulation"),
                         "as_scene": ("s", "theta_s", "material", "model", "I_m", "formulation"),
                         "Scene": ("s", "theta_s", "I_m", "formulation")}  # the law built from I_m, formulation


@fuzz(200)
@given(base=st.sampled_from(MATERIAL_BASE), via=st.sampled_from(list(CONSTRUCTOR_ARGUMENTS)), data=st.data(),
       value=adversarial())
def test_material_and_scene_constructors(base, via, data, value):
    """as_material, as_scene and Scene (a law constructed unchecked, then validated by the
    Scene) name the offending argument; a value they return is a checked material."""
    which = data.draw(st.sampled_from(CONSTRUCTOR_ARGUMENTS[via]))
    kwargs = dict(base, s=1.0, theta_s=120.0)
    kwargs[which] = value
    names = _names_for(which, value)
    if via == "as_material":
        m = check(lambda: as_material(kwargs["material"], model=kwargs["model"], I_m=kwargs["I_m"],
                                      formulation=kwargs["formulation"]), *names,
                  result=lambda m: list(m.parameters.values()))
    else:
        if via == "as_scene":
            def build():
                return as_scene(kwargs["s"], kwargs["theta_s"], kwargs["material"], model=kwargs["model"],
                                I_m=kwargs["I_m"], formulation=kwargs["formulation"])
        else:
            law = Gent(kwargs["I_m"]) if kwargs["I_m"] is not None else NeoHookean()
            if kwargs["formulation"] is not None:
                law = type(law)(**law.parameters, formulation=kwargs["formulation"])

            def build():
                return Scene(kwargs["s"], kwargs["theta_s"], law)
        sc = check(build, *names,
                   result=lambda sc: (sc.s, sc.theta_s, sc.gamma_ratio, list(sc.material.parameters.values())))
        if sc is None:
            return
        assert S_RANGE[0] <= sc.s <= S_RANGE[1] and 0 < sc.theta_s < 180 and sc.model in MODELS
        assert Scene.from_dict(sc.to_dict()) == sc  # a checked scene reads back
        m = sc.material
    if m is not None:
        assert isinstance(m, Material) and m.formulation in FORMULATIONS and m.checked() == m
        assert all(isinstance(v, float) and 0 < v < math.inf for v in m.parameters.values())
        assert kwargs["formulation"] is None or m.formulation == kwargs["formulation"]
        if via != "Scene":
            assert isinstance(m, _law(kwargs))


@fuzz(60)
@given(value=adversarial())
def test_preset_lookup(value):
    check(lambda: get_resolution(value), "resolution", result=lambda r: ())
    check(lambda: get_sampling(value), "sampling", result=lambda r: ())


# --------------------------------------------------------------------------- command line

_VALUE = st.one_of(st.sampled_from(["1", "120", "0.5", "0.25", "1e5", "1e-9", "0", "-1", "nan", "inf", "-inf", "1e400",
                                    "x", "", "neo-hookean", "gent", "coarse", "fine", "n,I_m", "n", "amplitude",
                                    "lbfgs", "levenberg-marquardt", "trf", "dogbox", "huber", "soft_l1",
                                    "3000"]),
                   st.floats(allow_nan=False, allow_infinity=False).map(repr))
_FLAGS = ("--s", "--theta", "--n", "--model", "--Im", "--resolution", "--fit", "--n0", "--Im0", "--method", "--loss",
          "--bogus")


@st.composite
def _argv(draw, files, out_under_file):
    command = draw(st.sampled_from(["ridge", "beta", "linear", "fit", "bogus", None]))
    argv = [] if command is None else [command]
    valid = st.sampled_from(["1", "1.0", "3000"])  # the stand-in solver fails for s > 1000 (exit 3)
    if command in ("ridge", "beta", "linear"):
        argv += ["--s", draw(st.one_of(valid, _VALUE)), "--theta", draw(st.one_of(st.just("120"), _VALUE))]
    if command in ("beta", "linear"):
        argv += ["--n"] + draw(st.lists(st.one_of(st.just("0.25"), _VALUE), min_size=1,
                                        max_size=2 if command == "beta" else 1))
    if command == "fit":
        argv.append(draw(st.sampled_from(files)))
    if command in ("ridge", "beta") and draw(st.booleans()):
        argv += ["--resolution", "coarse"]
    for flag in draw(st.lists(st.sampled_from(_FLAGS), max_size=2)):
        argv += [flag, draw(_VALUE)]
    if draw(st.booleans()):
        argv.append("--json")
    if command == "ridge" and draw(st.integers(0, 4)) == 0:
        argv += ["--out", out_under_file]
    if draw(st.integers(0, 30)) == 0:
        argv.append("--help")
    return argv


@pytest.fixture(scope="module")
def cli_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli")
    good = d / "good.csv"
    good.write_text("# softridge beta data v1\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,0.3\n0.5,0.35\n0.25,0.4\n")
    bad = d / "bad.csv"
    bad.write_text("not a data file\n")
    blocker = d / "plain_file"
    blocker.write_text("")
    return [str(good), str(bad), str(d / "missing.csv"), str(d)], str(blocker / "sub" / "ridge")


@pytest.fixture(scope="module")
def beta_result(sol):
    return softridge.beta(1.0, 120.0, 0.25, solution=sol, sampling="coarse")


def test_cli_fuzz(monkeypatch, capsys, sol, beta_result, cli_files, no_solves):
    files, out_under_file = cli_files

    def ridge_stub(scene, resolution="default", **kwargs):  # as the command line calls them: a Scene
        assert isinstance(scene, Scene), f"the command line passed {scene!r}, not a Scene"
        get_resolution(resolution)
        if scene.s > 1000:
            raise softridge.SolverError(f"{STAND_IN} failure", {"level": 0, "residual_history": [1.0]})
        return sol

    def beta_stub(scene, n=None, resolution="default", **kwargs):
        ridge_stub(scene, resolution)
        [validate_n(v) for v in np.atleast_1d(n)]
        return beta_result

    monkeypatch.setattr(softridge, "solve_ridge", ridge_stub)
    monkeypatch.setattr(BETA_MODULE, "beta", beta_stub)

    @fuzz(120)
    @given(argv=_argv(files, out_under_file))
    def run(argv):
        try:
            code = cli_main(argv)
            exited = False
        except SystemExit as exc:  # argparse: usage error (2) or --help (0)
            code, exited = exc.code, True
        out, err = capsys.readouterr()
        assert code in (0, 2, 3), (argv, code, err)
        assert "Traceback" not in err and "Traceback" not in out, (argv, err)
        if code == 2 and not exited:
            assert err.startswith("softridge: error: "), (argv, err)
        if code == 3:  # only where a stand-in refused the scene
            assert "solver failed" in err and STAND_IN in err, (argv, err)
        if code == 0 and not exited and "--json" in argv:
            json.loads(out.strip().splitlines()[-1])

    run()


# --------------------------------------------------------------------------- findings

FIT_DATA = ([2.0, 4.0], [0.3, 0.4])
ARRAY = np.array([0.5, 0.7])  # `==` against a name is elementwise: its truth value is ambiguous
FINDINGS = {  # inputs the properties above found to escape as low-level errors (the library must reject them)
    "I_m an int beyond the float range": (lambda: as_material(I_m=10**400), ("I_m",)),
    "formulation an array": (lambda: as_material(formulation=ARRAY), ("formulation",)),
    "formulation an array for a material": (lambda: as_material(NeoHookean(), formulation=ARRAY), ("formulation",)),
    "model an array beside a material name": (lambda: as_material("gent", model=ARRAY, I_m=10.0),
                                              ("model", "material")),
    "fit: model an array": (lambda: softridge.fit_beta(FIT_DATA, fit=("n",), theta_s=120.0, model=ARRAY),
                            ("model",)),
    "fit: loss an array": (lambda: softridge.fit_beta(FIT_DATA, fit=("n",), theta_s=120.0, loss=ARRAY), ("loss",)),
    "fit: method an array": (lambda: softridge.fit_beta(FIT_DATA, fit=("n",), theta_s=120.0, method=ARRAY),
                             ("method",)),
    "fit: n in (0, 1) outside the fit's bounds": (
        lambda: softridge.fit_beta(FIT_DATA, fit=("n",), theta_s=120.0, n=1e-8, resolution="coarse"), ("n",)),
    "fit: tol below the machine epsilon": (
        lambda: softridge.fit_beta(FIT_DATA, fit=("n",), theta_s=120.0, tol=1e-300, resolution="coarse"), ("tol",)),
}


@pytest.mark.parametrize("name", list(FINDINGS))
def test_fuzz_findings(no_solves, name):
    """Each a minimal reproducer of a failure the fuzzing found: rejected naming the
    argument (or, for a fit, accepted up to the stand-in's SolverError)."""
    no_solves.reset()
    call, names = FINDINGS[name]
    check(call, *names, solver_error=_from_stand_in)
