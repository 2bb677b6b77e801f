"""Property-based fuzzing of every public entry point (issue 7, item 4).

The property, for random and adversarial inputs (NaN, ±inf, 0, negative, huge, tiny,
wrong types, numpy arrays where scalars go): a call either returns a finite result or
raises a library error with a clear message —

* ``ValueError`` whose message names the offending parameter,
* ``softridge.SolverError``,
* a ``TypeError`` the library raises deliberately ("<parameter> must be …"),

never a low-level exception from numpy/JAX/Python (ZeroDivisionError, IndexError,
AttributeError, OverflowError, a generic TypeError, …), never NaN, never a hang. The
command line exits with 0, 2 (bad input) or 3 (solver failure), never with a traceback.

Most tests corrupt one argument of a valid call at a time, so the error message must
name exactly that argument. To stay fast, validation-only tests replace the expensive
stage right after validation by a stand-in (`Reached` means "validation passed"); real
computes all use one coarse solution (s = 1, θ_S = 120°) or its own mesh.
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
import types

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import softridge
from softridge import asymptotics, differentiable, linear, units
from softridge.cli import main as cli_main
from softridge.data import METADATA_KEYS, load_beta_data
from softridge.dissipation import DEPTH_RANGE, Sampling, get_sampling, validate_n
from softridge.parameters import validate_parameters
from softridge.resolution import Resolution, get_resolution

BETA_MODULE = sys.modules["softridge.beta"]  # `softridge.beta` is the function
RIDGE_MODULE = sys.modules["softridge.ridge"]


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


def check(call, *names, result=lambda r: r):
    """Run ``call``. A library error must name one of ``names``; a return value, mapped by
    ``result`` to numbers, must be finite. Anything else propagates and fails the test."""
    try:
        out = call()
    except softridge.SolverError as err:
        assert str(err)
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


@pytest.fixture
def no_solves(monkeypatch, sol):
    """differentiable._solution without solving: the coarse (1, 120°) scene is the fixture's
    solution, any other scene fails (NaN inside failures_as_nan(), else SolverError)."""

    def fake(model, resolution, s, theta_s, I_m):
        p = validate_parameters(float(s), float(theta_s), model, None if model == "neo-hookean" else float(I_m))
        if (model, resolution, p.s, p.theta_s) == ("neo-hookean", "coarse", 1.0, 120.0):
            return sol
        if differentiable._FAIL_AS_NAN:
            return None
        raise softridge.SolverError("fuzz stand-in: scene not solved", {"suggestion": "none"})

    monkeypatch.setattr(differentiable, "_solution", fake)


# --------------------------------------------------------------------------- solve_ridge, resolve_ridge

SOLVE_BASE = ({"s": 1.0, "theta_s": 120.0, "model": "neo-hookean", "I_m": None, "resolution": "coarse"},
              {"s": 300.0, "theta_s": 100.0, "model": "gent", "I_m": 10.0, "resolution": "default"})


@fuzz(200)
@given(base=st.sampled_from(SOLVE_BASE), which=st.sampled_from(list(SOLVE_BASE[0]) + ["newton_options",
                                                                                    "continuation_options"]),
       value=adversarial())
def test_solve_ridge_validates_before_compute(monkeypatch, base, which, value):
    monkeypatch.setattr(RIDGE_MODULE, "scene_mesh", _reached)
    kwargs = dict(base, **{which: value})
    try:
        check(lambda: softridge.solve_ridge(**kwargs), which)
    except Reached:  # accepted: then every parameter is in range
        p = validate_parameters(kwargs["s"], kwargs["theta_s"], kwargs["model"], kwargs["I_m"])
        assert 1e-8 <= p.s <= 1e5 and 0 < p.theta_s < 180


@fuzz(3)
@given(theta=st.floats(120.0, 179.9))
def test_solve_ridge_coarse_results_are_finite(theta):
    """Real coarse solves, θ_S ≥ 120° at s = 1 (the fixture's mesh: no new compilation)."""
    res = check(lambda: softridge.solve_ridge(1.0, theta, resolution="coarse"), "theta_s",
                result=lambda r: (r.ridge_height, r.tip_angle, r.error_estimate, r.displacement, r.pressure))
    assert res is None or res.converged


RESOLVE_BASE = {"s": 1.0, "theta_s": 120.0, "I_m": None, "max_halvings": 8,
                "newton_options": softridge.NewtonOptions()}


@fuzz(120)
@given(which=st.sampled_from(list(RESOLVE_BASE) + ["solution"]), value=adversarial())
def test_resolve_ridge_validates_before_compute(monkeypatch, sol, which, value):
    monkeypatch.setattr(RIDGE_MODULE, "workspace", _reached)
    kwargs = dict(RESOLVE_BASE, solution=sol)
    kwargs[which] = value
    try:
        check(lambda: softridge.resolve_ridge(**kwargs), which)
    except Reached:
        pass


@fuzz(3)
@given(s=st.floats(0.95, 1.05), theta=st.floats(118.0, 122.0))
def test_resolve_ridge_small_steps_are_finite(sol, s, theta):
    check(lambda: softridge.resolve_ridge(sol, s=s, theta_s=theta), "s", "theta_s",
          result=lambda r: (r.ridge_height, r.tip_angle, r.displacement))


# --------------------------------------------------------------------------- β, fields, tip


BETA_BASE = {"s": 1.0, "theta_s": 120.0, "n": 0.25, "model": "neo-hookean", "I_m": None, "resolution": "coarse",
             "sampling": None}


def _validating_solve(s, theta_s, model="neo-hookean", I_m=None, resolution="default", **kwargs):
    validate_parameters(s, theta_s, model, I_m)
    get_resolution(resolution)
    raise Reached


@fuzz(120)
@given(which=st.sampled_from(list(BETA_BASE) + ["solution"]), value=adversarial(), given_solution=st.booleans(),
       several=st.booleans())
def test_beta(monkeypatch, sol, which, value, given_solution, several):
    """β from the coarse solution (real compute) or up to the solve (stand-in)."""
    monkeypatch.setattr(BETA_MODULE, "solve_ridge", _validating_solve)
    kwargs = dict(BETA_BASE, n=[0.25, 0.5] if several else 0.25)
    if given_solution:
        kwargs["solution"] = sol
    kwargs[which] = value
    try:
        res = check(lambda: softridge.beta(**kwargs), which,
                    result=lambda r: (r.beta, r.beta_linear, r.beta_hat_inf, r.error_estimate,
                                      [list(p.values()) for p in r.error_parts]))
    except Reached:
        return
    if res is not None:  # dissipation is positive, up to the discretisation error (n → 0: β → 0)
        assert len(res.beta) >= 1 and all(b > 0 or abs(b) <= e for b, e in zip(res.beta, res.error_estimate,
                                                                                  strict=True))


@fuzz(100)
@given(which=st.sampled_from(["s", "theta_s", "n", "I_m", "model", "resolution", "sampling"]), value=adversarial(),
       height=st.booleans())
def test_beta_value_and_ridge_height_value(no_solves, which, value, height):
    """beta_value / ridge_height_value: a scene other than the fixture's raises SolverError
    (as itself, not wrapped by jax.pure_callback); the fixture's scene is computed for real."""
    if height and which in ("n", "sampling"):
        which = "s"
    kwargs = {"s": 1.0, "theta_s": 120.0, "I_m": None, "model": None, "resolution": "coarse"}
    if not height:
        kwargs |= {"n": 0.25, "sampling": None}
    kwargs[which] = value
    fn = softridge.ridge_height_value if height else softridge.beta_value
    check(lambda: float(fn(**kwargs)), which)


@fuzz(40)
@given(which=st.sampled_from(["solution", "n", "depths", "sampling"]),
       value=st.one_of(adversarial(), st.lists(st.floats(DEPTH_RANGE[0], 1.0), min_size=1, max_size=2)),
       depths=st.one_of(st.none(), st.lists(st.floats(DEPTH_RANGE[0], 1.0), min_size=1, max_size=2)))
def test_dissipation_fields(sol, which, value, depths):
    kwargs = {"solution": sol, "n": 0.25, "depths": depths, "sampling": "coarse", which: value}
    if which == "depths" and isinstance(value, list) and len(value) > 2:
        kwargs["depths"] = value[:2]  # one compilation per line count: keep to 1 or 2 lines
    check(lambda: softridge.dissipation_fields(**kwargs), which,
          result=lambda f: (f.X, f.Y, f.power_density, f.stored_energy_rate, f.dissipation_density, f.n))


@pytest.mark.filterwarnings("ignore:Polyfit may be poorly conditioned")  # R drawn with repeated values
@fuzz(25)
@given(which=st.sampled_from(["solution", "n", "R", "Phi", "sampling"]),
       value=st.one_of(adversarial(), st.lists(st.floats(1e-3, 0.5), min_size=1, max_size=2)),
       Phi=st.floats(-3.0, -0.2))
def test_compare_tip(sol, which, value, Phi):
    kwargs = {"solution": sol, "n": 0.25, "R": [3e-3, 1e-2], "Phi": Phi, "sampling": "coarse", which: value}
    if isinstance(kwargs["R"], list) and len(kwargs["R"]) > 2:
        kwargs["R"] = kwargs["R"][:2]
    c = check(lambda: asymptotics.compare_tip(**kwargs), which,
              result=lambda c: (c.R, c.epsilon, c.epsilon_asymptotic, c.ratio, c.n))
    if c is not None and c.R.size > 1 and len(set(c.R.tolist())) > 1:
        assert math.isfinite(c.exponent)


# --------------------------------------------------------------------------- fit (validation only)


FIT_BASE = {"data": ([1.0, 2.0, 4.0], [0.3, 0.35, 0.4]), "fit": ("n",), "theta_s": 120.0, "model": None,
            "n": 0.5, "I_m": None, "amplitude": 1.0, "resolution": "coarse", "max_iterations": 5, "tol": 1e-6,
            "method": "levenberg-marquardt"}
EVALUATION_FAILED = "fit: the model cannot be evaluated"


def _data_values():
    arrays = st.one_of(adversarial(), st.lists(st.one_of(st.floats(), st.sampled_from(WRONG[:8])), max_size=3))
    return st.one_of(adversarial(), st.tuples(arrays, arrays), st.tuples(arrays, arrays, arrays),
                     st.tuples(st.just([1.0, 2.0]), st.just([0.3, 0.4]), arrays))


@fuzz(80)
@given(which=st.sampled_from(list(FIT_BASE)), value=adversarial(), data=_data_values())
def test_fit_beta_validates_arguments(no_solves, which, value, data):
    """No scene solves (stand-in): a valid call ends in 'the model cannot be evaluated'."""
    kwargs = dict(FIT_BASE, **{which: data if which == "data" else value})
    out = check(lambda: softridge.fit_beta(**kwargs), which, EVALUATION_FAILED)
    assert out is None  # nothing can be fitted without solves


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
    def beta_stub(s, theta_s, n, model="neo-hookean", I_m=None, *, resolution="default", **kwargs):
        validate_parameters(s, theta_s, model, I_m)
        get_resolution(resolution)
        validate_n(n)
        return types.SimpleNamespace(beta=(0.3,))

    monkeypatch.setattr(BETA_MODULE, "beta", beta_stub)
    kwargs = dict(EXPERIMENT, n=0.5, theta_s=120.0, resolution="coarse")
    kwargs[which] = value
    if which == "gamma" and value is not None:
        kwargs["theta_s"] = None  # one of the two
    names = (which, "s (= γ_s/(GH))", "U", "U_star") if which in EXPERIMENT else (which,)
    check(lambda: units.force_at(**kwargs), *names,
          result=lambda r: (r.beta, r.power, r.force, r.s, r.theta_s, r.U_star, r.n))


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


@fuzz(60)
@given(value=adversarial())
def test_preset_lookup(value):
    check(lambda: get_resolution(value), "resolution", result=lambda r: ())
    check(lambda: get_sampling(value), "sampling", result=lambda r: ())


# --------------------------------------------------------------------------- command line

_VALUE = st.one_of(st.sampled_from(["1", "120", "0.5", "0.25", "1e5", "1e-9", "0", "-1", "nan", "inf", "-inf", "1e400",
                                    "x", "", "neo-hookean", "gent", "coarse", "fine", "n,I_m", "n", "amplitude",
                                    "lbfgs", "3000"]),
                   st.floats(allow_nan=False, allow_infinity=False).map(repr))
_FLAGS = ("--s", "--theta", "--n", "--model", "--Im", "--resolution", "--fit", "--n0", "--Im0", "--method", "--bogus")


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

    def ridge_stub(s, theta_s, model="neo-hookean", I_m=None, resolution="default", **kwargs):
        p = validate_parameters(s, theta_s, model, I_m)
        get_resolution(resolution)
        if p.s > 1000:
            raise softridge.SolverError("fuzz stand-in failure", {"level": 0, "residual_history": [1.0]})
        return sol

    def beta_stub(s, theta_s, n, model="neo-hookean", I_m=None, *, resolution="default", **kwargs):
        ridge_stub(s, theta_s, model, I_m, resolution)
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
        if code == 3:
            assert "solver failed" in err, (argv, err)
        if code == 0 and not exited and "--json" in argv:
            json.loads(out.strip().splitlines()[-1])

    run()
