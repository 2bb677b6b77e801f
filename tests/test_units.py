"""softridge.units: conversions with hand-checked numbers, pint inputs, validation, force_at."""

import ast
import dataclasses
import decimal
import importlib
import math
import pathlib
import subprocess
import sys
import types

import numpy as np
import pytest

from softridge import units
from softridge.force import force_at
from softridge.units import (
    UNITS,
    Experiment,
    characteristic_speed,
    dissipated_power,
    dissipative_force,
    from_si,
    gamma_from_theta,
    parse_length,
    parse_quantity_string,
    surface_number,
    theta_from_gamma,
    thickness,
)

G, GAMMA_S, LAM = 1e3, 0.036, 1e-3  # 1 kPa, 36 mN/m, 1 ms


# --------------------------------------------------------------------------- conversions


def test_surface_number_hand_checked():
    assert surface_number(G, GAMMA_S, 36e-6) == pytest.approx(1.0, rel=1e-15)  # 0.036/(1e3 · 36e-6)
    assert surface_number(G, GAMMA_S, 5e-6) == pytest.approx(7.2, rel=1e-15)
    assert isinstance(surface_number(G, GAMMA_S, 36e-6), float)
    H = np.array([3.6e-6, 36e-6, 360e-6])
    np.testing.assert_allclose(surface_number(G, GAMMA_S, H), [10.0, 1.0, 0.1], rtol=1e-15)
    np.testing.assert_allclose(surface_number(np.array([1e3, 1e4]), GAMMA_S, 36e-6), [1.0, 0.1], rtol=1e-15)


def test_thickness_inverts_surface_number():
    assert thickness(G, GAMMA_S, 1.0) == pytest.approx(36e-6, rel=1e-15)
    s = np.geomspace(1e-3, 1e4, 9)
    np.testing.assert_allclose(surface_number(G, GAMMA_S, thickness(G, GAMMA_S, s)), s, rtol=1e-15)


def test_theta_gamma_hand_checked():
    assert theta_from_gamma(GAMMA_S, GAMMA_S) == pytest.approx(120.0, rel=1e-14)  # 2 arccos(1/2)
    assert gamma_from_theta(120.0, GAMMA_S) == pytest.approx(GAMMA_S, rel=1e-14)
    assert gamma_from_theta(60.0, GAMMA_S) == pytest.approx(math.sqrt(3.0) * GAMMA_S, rel=1e-14)
    assert theta_from_gamma(math.sqrt(2.0) * GAMMA_S, GAMMA_S) == pytest.approx(90.0, rel=1e-14)
    theta = np.linspace(1.0, 179.0, 11)
    np.testing.assert_allclose(theta_from_gamma(gamma_from_theta(theta, GAMMA_S), GAMMA_S), theta, rtol=1e-12)
    gamma = np.linspace(0.001, 0.071, 7)
    np.testing.assert_allclose(gamma_from_theta(theta_from_gamma(gamma, GAMMA_S), GAMMA_S), gamma, rtol=1e-12)


def test_characteristic_speed_power_force():
    U_star = characteristic_speed(G, GAMMA_S, LAM)
    assert U_star == pytest.approx(0.036, rel=1e-15)  # 0.036/(1e3 · 1e-3) m/s
    beta, gamma, U, n = 0.5, 0.05, 1e-6, 0.5
    D = 0.5 * 0.05 * 1e-6 * math.sqrt(1e-6 / 0.036)
    assert dissipated_power(beta, gamma, U, U_star, n) == pytest.approx(D, rel=1e-14)
    assert dissipative_force(beta, gamma, U, U_star, n) == pytest.approx(D / U, rel=1e-14)
    assert dissipated_power(beta, gamma, U, U_star, 0.0) == pytest.approx(beta * gamma * U, rel=1e-15)
    Us = np.array([1e-7, 1e-6, 1e-5])
    np.testing.assert_allclose(dissipative_force(beta, gamma, Us, U_star, n),
                               dissipated_power(beta, gamma, Us, U_star, n) / Us, rtol=1e-15)


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: surface_number(0.0, GAMMA_S, 1e-6), r"^G \(shear modulus\) must be > 0 Pa"),
        (lambda: surface_number(-1.0, GAMMA_S, 1e-6), r"^G .*allowed range \(0, inf\)"),
        (lambda: surface_number(math.nan, GAMMA_S, 1e-6), r"^G .*must be finite"),
        (lambda: surface_number(G, math.inf, 1e-6), r"^gamma_s .*must be finite"),
        (lambda: surface_number(G, -0.01, 1e-6), r"^gamma_s .*> 0 N/m"),
        (lambda: surface_number(G, GAMMA_S, np.array([1e-6, 0.0])), r"^H \(layer thickness\) must be > 0 m"),
        (lambda: surface_number(G, GAMMA_S, "thin"), r"^H .*must be a real number \(in m\)"),
        (lambda: thickness(G, GAMMA_S, 0.0), r"^s .*must be > 0"),
        (lambda: characteristic_speed(G, GAMMA_S, 0.0), r"^relaxation_time .*> 0 s"),
        (lambda: theta_from_gamma(0.0, GAMMA_S), r"^gamma .*open interval \(0, 2 gamma_s\) = \(0, 0\.072\) N/m"),
        (lambda: theta_from_gamma(0.072, GAMMA_S), r"^gamma .*\(0, 2 gamma_s\)"),
        (lambda: theta_from_gamma(0.08, GAMMA_S), r"^gamma .*\(0, 2 gamma_s\)"),
        (lambda: gamma_from_theta(0.0, GAMMA_S), r"^theta_s .*open interval \(0, 180\) degrees"),
        (lambda: gamma_from_theta(180.0, GAMMA_S), r"^theta_s .*\(0, 180\)"),
        (lambda: gamma_from_theta(np.array([90.0, 200.0]), GAMMA_S), r"^theta_s .*\(0, 180\)"),
        (lambda: dissipated_power(-0.1, 0.05, 1e-6, 0.036, 0.5), r"^beta .*>= 0"),
        (lambda: dissipated_power(0.5, 0.05, 0.0, 0.036, 0.5), r"^U \(contact-line speed\) must be > 0 m/s"),
        (lambda: dissipated_power(0.5, 0.05, 1e-6, -1.0, 0.5), r"^U_star .*> 0 m/s"),
        (lambda: dissipative_force(0.5, 0.05, 1e-6, 0.036, 1.0), r"^n .*\[0, 1\)"),
        (lambda: dissipative_force(0.5, math.nan, 1e-6, 0.036, 0.5), r"^gamma .*finite"),
    ],
)
def test_bad_inputs_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_units_module_imports_pint_only_inside_functions():
    tree = ast.parse(pathlib.Path(units.__file__).read_text(encoding="utf-8"))
    top = [a.name for node in tree.body if isinstance(node, ast.Import) for a in node.names]
    top += [node.module for node in tree.body if isinstance(node, ast.ImportFrom) and node.module]
    assert not any(name.split(".")[0] == "pint" for name in top)
    inner = [a.name for node in ast.walk(tree) if isinstance(node, ast.Import) for a in node.names]
    assert "pint" in inner  # the text parser and quantity inputs do use pint, lazily


def test_importing_units_does_not_import_pint():
    code = "import sys, softridge.units; print('pint' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip() == "False"


# --------------------------------------------------------------------------- pint


@pytest.fixture(scope="module")
def ureg():
    pint = pytest.importorskip("pint")
    return pint.UnitRegistry()


def test_pint_quantities_are_converted(ureg):
    Q = ureg.Quantity
    assert surface_number(Q(1, "kPa"), Q(36, "mN/m"), Q(36, "um")) == pytest.approx(1.0, rel=1e-14)
    assert surface_number(Q(1e-3, "MPa"), Q(0.036, "J/m^2"), Q(0.036, "mm")) == pytest.approx(1.0, rel=1e-14)
    H = Q(np.array([3.6, 36.0]), "um")
    np.testing.assert_allclose(surface_number(G, GAMMA_S, H), [10.0, 1.0], rtol=1e-14)
    assert characteristic_speed(G, GAMMA_S, Q(1, "ms")) == pytest.approx(0.036, rel=1e-14)
    assert gamma_from_theta(Q(120, "degree"), Q(36, "mN/m")) == pytest.approx(GAMMA_S, rel=1e-14)
    assert gamma_from_theta(Q(2 * math.pi / 3, "radian"), GAMMA_S) == pytest.approx(GAMMA_S, rel=1e-14)
    assert theta_from_gamma(Q(36, "mN/m"), Q(36, "mN/m")) == pytest.approx(120.0, rel=1e-14)
    D = dissipated_power(Q(0.5, "dimensionless"), Q(50, "mN/m"), Q(1, "um/s"), Q(36, "mm/s"), 0.5)
    assert D == pytest.approx(0.5 * 0.05 * 1e-6 * math.sqrt(1e-6 / 0.036), rel=1e-14)
    exp = Experiment(Q(1, "kPa"), Q(36, "mN/m"), Q(5, "um"), Q(1, "um/s"), Q(1, "ms"), theta_s=Q(120, "deg"))
    ref = Experiment(1e3, 0.036, 5e-6, 1e-6, 1e-3, theta_s=120.0)
    for f in dataclasses.fields(Experiment):
        assert getattr(exp, f.name) == pytest.approx(getattr(ref, f.name), rel=1e-14), f.name
    assert isinstance(exp.G, float)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda Q: surface_number(Q(1, "kPa"), GAMMA_S, Q(5, "s")), r"^H \(layer thickness\) must be convertible to m"),
        (lambda Q: surface_number(Q(1, "N/m"), GAMMA_S, 1e-6), r"^G .*convertible to Pa"),
        (lambda Q: surface_number(G, Q(1, "Pa"), 1e-6), r"^gamma_s .*convertible to N/m"),
        (lambda Q: characteristic_speed(G, GAMMA_S, Q(1, "m")), r"^relaxation_time .*convertible to s"),
        (lambda Q: gamma_from_theta(Q(1, "m"), GAMMA_S), r"^theta_s .*convertible to degree"),
        (lambda Q: dissipated_power(0.5, 0.05, Q(1, "m"), 0.036, 0.5), r"^U .*convertible to m/s"),
        (lambda Q: Experiment(G, GAMMA_S, 1e-6, 1e-6, LAM, gamma=Q(50, "Pa")), r"^gamma .*convertible to N/m"),
        (lambda Q: surface_number(Q(-1, "kPa"), GAMMA_S, 1e-6), r"^G .*must be > 0 Pa"),
    ],
)
def test_pint_wrong_dimension(ureg, call, match):
    with pytest.raises(ValueError, match=match):
        call(ureg.Quantity)


def test_pint_sub_units_are_correctly_rounded(ureg):
    Q = ureg.Quantity
    exp = Experiment(Q(1, "kPa"), Q(36, "mN/m"), Q(36, "um"), Q(1, "um/s"), Q(1, "ms"), gamma=Q(50, "mN/m"))
    assert (exp.G, exp.gamma_s, exp.H, exp.U, exp.relaxation_time, exp.gamma) == (1e3, 0.036, 36e-6, 1e-6, 1e-3, 0.05)
    assert units.magnitude("H", Q(np.array([36.0, 5.0]), "um")).tolist() == [36e-6, 5e-6]
    assert units.magnitude("theta_s", Q(math.pi / 2, "rad")) == pytest.approx(90.0, rel=1e-15)


def test_quantity_errors(ureg):
    Q = ureg.Quantity
    with pytest.raises(ValueError, match=r"^G \(shear modulus\) must be finite"):
        surface_number(Q(math.inf, "kPa"), GAMMA_S, 1e-6)
    with pytest.raises(ValueError, match=r"^G \(shear modulus\) must be finite, got .* = inf Pa"):
        surface_number(Q(1e308, "MPa"), GAMMA_S, 1e-6)  # finite magnitude, overflows in Pa
    with pytest.raises(ValueError, match=r"^H \(layer thickness\) must be convertible to m, got a quantity in "
                                         r"second \(\[time\]\)"):
        surface_number(G, GAMMA_S, Q(5, "s"))
    not_pint = types.SimpleNamespace(to=None, magnitude=1.0, units="furlong")  # duck-typed, but not pint's
    with pytest.raises(ValueError, match=r"^H \(layer thickness\) must be convertible to m, got a quantity in furlong"):
        surface_number(G, GAMMA_S, not_pint)


# --------------------------------------------------------------------------- Experiment


def test_experiment_derives_the_other_angle_quantity():
    a = Experiment(G, GAMMA_S, 36e-6, 1e-6, LAM, theta_s=120.0)
    assert a.gamma == pytest.approx(GAMMA_S, rel=1e-14)
    assert a.s == pytest.approx(1.0, rel=1e-15)
    assert a.U_star == pytest.approx(0.036, rel=1e-15)
    b = Experiment(G, GAMMA_S, 36e-6, 1e-6, LAM, gamma=0.036)
    assert b.theta_s == pytest.approx(120.0, rel=1e-14)
    assert b.gamma == 0.036
    D = 0.4 * GAMMA_S * 1e-6 * (1e-6 / 0.036) ** 0.25
    assert b.power(0.4, 0.25) == pytest.approx(D, rel=1e-14)
    assert b.force(0.4, 0.25) == pytest.approx(D / 1e-6, rel=1e-14)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.G = 2.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({}, r"exactly one of gamma .* or theta_s"),
        ({"gamma": 0.03, "theta_s": 120.0}, r"exactly one of gamma"),
        ({"theta_s": 180.0}, r"^theta_s .*\(0, 180\)"),
        ({"gamma": 0.1}, r"^gamma .*\(0, 2 gamma_s\)"),
        ({"theta_s": 120.0, "H": -1e-6}, r"^H .*> 0 m"),
        ({"theta_s": 120.0, "U": math.inf}, r"^U .*finite"),
        ({"theta_s": 120.0, "relaxation_time": 0.0}, r"^relaxation_time .*> 0 s"),
        ({"theta_s": 120.0, "H": np.array([1e-6, 2e-6])}, r"^H must be a scalar"),
    ],
)
def test_experiment_validation(kwargs, match):
    args = {"G": G, "gamma_s": GAMMA_S, "H": 5e-6, "U": 1e-6, "relaxation_time": LAM} | kwargs
    with pytest.raises(ValueError, match=match):
        Experiment(**args)


# --------------------------------------------------------------------------- force_at (β faked)


@pytest.fixture
def fake_beta(monkeypatch):
    calls = []

    def fake(scene, *, n, resolution="default", **kw):
        calls.append({"s": scene.s, "theta_s": scene.theta_s, "n": n, "model": scene.model, "I_m": scene.I_m,
                      "resolution": resolution})
        return types.SimpleNamespace(beta=(0.5,))

    monkeypatch.setattr(importlib.import_module("softridge.force"), "compute_beta", fake)
    return calls


def test_force_at_formula(fake_beta):
    res = force_at(1e3, 0.036, 5e-6, 1e-6, 1e-3, 0.25, gamma=0.05, resolution="coarse")
    U_star = 0.036 / (1e3 * 1e-3)
    D = 0.5 * 0.05 * 1e-6 * (1e-6 / U_star) ** 0.25
    assert res.beta == 0.5
    assert res.power == pytest.approx(D, rel=1e-14)
    assert res.force == pytest.approx(D / 1e-6, rel=1e-14)
    assert res.s == pytest.approx(7.2, rel=1e-15)
    assert res.theta_s == pytest.approx(2 * math.degrees(math.acos(0.05 / 0.072)), rel=1e-14)
    assert res.U_star == pytest.approx(U_star, rel=1e-15)
    assert res.n == 0.25
    assert res.experiment.gamma == 0.05
    assert fake_beta == [{"s": res.s, "theta_s": res.theta_s, "n": 0.25, "model": "neo-hookean", "I_m": None,
                          "resolution": "coarse"}]


def test_force_at_passes_model(fake_beta, ureg):
    Q = ureg.Quantity
    res = force_at(Q(1, "kPa"), Q(36, "mN/m"), Q(36, "um"), Q(1, "um/s"), Q(1, "ms"), 0.5, theta_s=Q(120, "deg"),
                   model="gent", I_m=10.0)
    assert res.s == pytest.approx(1.0, rel=1e-14)
    assert res.force == pytest.approx(0.5 * GAMMA_S * math.sqrt(1e-6 / 0.036), rel=1e-13)
    assert fake_beta[0]["model"] == "gent" and fake_beta[0]["I_m"] == 10.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"G": 0.0}, r"^G .*> 0 Pa"),
        ({"n": 0.0}, r"^n .*open interval \(0, 1\)"),
        ({"n": 1.2}, r"^n must lie in the open interval \(0, 1\)"),
        ({"theta_s": None}, r"exactly one of gamma"),
        ({"model": "gent"}, r"model 'gent' needs I_m"),
        ({"model": "mooney"}, r"model must be one of"),
    ],
)
def test_force_at_validates_before_computing(fake_beta, kwargs, match):
    args = {"G": G, "gamma_s": GAMMA_S, "H": 5e-6, "U": 1e-6, "relaxation_time": LAM, "n": 0.5,
            "theta_s": 120.0} | kwargs
    with pytest.raises(ValueError, match=match):
        force_at(**args)
    assert fake_beta == []


# --------------------------------------------------------------------------- text with units


@pytest.mark.parametrize(
    ("value", "unit", "metres"),
    [(2.0, "m", 2.0), (36.0, "mm", 0.036), (36.0, "um", 36e-6), (36.0, "\u00b5m", 36e-6),
     (36.0, "\u03bcm", 36e-6), (36.0, "nm", 36e-9), (36.0, " um ", 36e-6)],
)
def test_parse_length(value, unit, metres):
    assert parse_length(value, unit) == metres  # sub-units divide: correctly rounded
    np.testing.assert_array_equal(parse_length(np.array([value, 2 * value]), unit), [metres, 2 * metres])
    assert from_si(metres, UNITS["length"][unit.strip()]) == value
    assert parse_quantity_string(f"{value} {unit}", "length") == metres  # the same value through pint


def test_parse_length_unknown_unit():
    with pytest.raises(ValueError, match=r"unknown length unit 'km'; known: m, mm, um, µm, μm, nm"):
        parse_length(1.0, "km")


@pytest.mark.parametrize("value", [math.nan, math.inf, [1.0, -math.inf]])
def test_parse_length_not_finite(value):
    with pytest.raises(ValueError, match=r"^length value must be finite"):
        parse_length(value, "um")


def test_length_table_agrees_with_pint():
    for unit, factor in UNITS["length"].items():
        assert parse_quantity_string(f"1 {unit}", "length") == factor, unit


def test_from_si_round_trips():
    H = np.array([3.6e-6, 36e-6, 0.36e-3, 1.234567e-5])
    for unit, factor in UNITS["length"].items():
        np.testing.assert_array_equal(parse_length(from_si(H, factor), unit), H)
    assert from_si(3.6e-5, 1e-6) == 36.0 and isinstance(from_si(3.6e-5, 1e-6), float)


@pytest.mark.parametrize(
    ("text", "kind", "si"),
    [
        ("1000 Pa", "pressure", 1000.0), ("1 kPa", "pressure", 1000.0), ("2.5 MPa", None, 2.5e6),
        ("36 mN/m", "surface energy", 0.036), ("0.036 N/m", None, 0.036), ("0.036 J/m^2", None, 0.036),
        ("36 mJ/m^2", "surface energy", 0.036), ("1 ms", "time", 1e-3), ("2 s", "time", 2.0),
        ("1 um/s", "speed", 1e-6), ("1 µm/s", "speed", 1e-6), ("3 mm/s", "speed", 3e-3), ("0.1 m/s", None, 0.1),
        ("120 deg", "angle", 120.0), ("120°", "angle", 120.0), ("1.2e2deg", None, 120.0), ("  -5 Pa ", None, -5.0),
        ("5 um", "length", 5e-6),
        # micro: the micro sign U+00B5, the Greek mu U+03BC and "u"
        ("5 \u00b5m", "length", 5e-6), ("5 \u03bcm", "length", 5e-6), ("1 \u03bcm/s", "speed", 1e-6),
        ("36 \u00b5s", "time", 36e-6),
        # any unit pint knows, of the right dimension
        ("1 mPa", "pressure", 1e-3), ("0.3 kPa", None, 300.0), ("1 inch", "length", 0.0254), ("2 h", "time", 7200.0),
        ("1 dyn/cm", "surface energy", 1e-3), ("120 degree", "angle", 120.0), ("1 km", "length", 1000.0),
        (".5 s", None, 0.5), ("5. s", None, 5.0), ("1e-400 Pa", None, 0.0),
    ],
)
def test_parse_quantity_string(text, kind, si):
    assert parse_quantity_string(text, kind) == si
    assert isinstance(parse_quantity_string(text, kind), float)


def test_parse_angle_in_radians():
    assert parse_quantity_string(f"{math.pi / 3!r} rad", "angle") == pytest.approx(60.0, rel=1e-15)
    assert parse_quantity_string("0.25 turn", "angle") == pytest.approx(90.0, rel=1e-15)


def test_sub_units_are_exact():
    # pint's own conversion multiplies by 0.001 (36 mN/m → 0.036000000000000004);
    # the parser gives the float nearest to the exact decimal value
    assert parse_quantity_string("36 mN/m", "surface energy") == 0.036
    for k in range(1, 1000):
        assert parse_quantity_string(f"{k} mN/m", "surface energy") == k / 1000, k  # int/int: correctly rounded
        assert parse_quantity_string(f"{k} um", "length") == k / 10**6, k
        assert parse_quantity_string(f"{k} ms", "time") == k / 1000, k
    for text in ("1.234567", "0.1", "0.3", "7.77e-3", "-2.5", "123456.789"):
        want = float(decimal.Decimal(text) / 1000)
        assert parse_quantity_string(f"{text} mN/m", "surface energy") == want, text
        assert parse_quantity_string(f"{text} kPa", "pressure") == float(decimal.Decimal(text) * 1000), text


@pytest.mark.parametrize(
    ("text", "kind", "match"),
    [
        ("1000", "pressure", r"^'1000' has no unit; write e.g. '1000 Pa'$"),
        ("120", "angle", r"^'120' has no unit; write e.g. '120 deg'$"),
        ("1000", None, r"^'1000' has no unit; write e.g. '1000 Pa'$"),
        ("36 mN/m", "pressure", r"^unit 'mN/m' in '36 mN/m' is a surface energy unit \(\[mass\] / \[time\] \*\* 2\) "
                                r"and is not a pressure unit \(Pa, kPa, MPa\)$"),
        ("1 kPa", "surface energy", r"^unit 'kPa' in '1 kPa' is a pressure unit \(\[mass\] / \[length\] / \[time\] "
                                    r"\*\* 2\) and is not a surface energy unit"),
        ("1 deg", "pressure", r"^unit 'deg' in '1 deg' is an angle unit \(dimensionless\) and is not a pressure unit"),
        ("5 um", "speed", r"^unit 'um' in '5 um' is a length unit \(\[length\]\) and is not a speed unit"),
        ("3 N", "pressure", r"^unit 'N' in '3 N' has dimension \[\w+\] \* \[\w+\] / \[time\] \*\* 2 and is not "
                            r"a pressure unit"),
        ("3 N", None, r"^unit 'N' in '3 N' has dimension .* and is not a unit of pressure, surface energy, time, "
                      r"speed, length or angle"),
        ("3 percent", None, r"^unit 'percent' in '3 percent' is dimensionless and is not a unit of pressure"),
        ("5 sr", "angle", r"^unit 'sr' in '5 sr' is dimensionless and is not an angle unit \(deg, °, rad\)"),
        ("3 widget", None, r"^unknown unit 'widget' in '3 widget' \(.*\); expected a unit of pressure, .*e\.g\. Pa"),
        ("3 widget", "time", r"^unknown unit 'widget' in '3 widget' .*; expected a time unit \(s, ms\)$"),
        ("1 Pa)", None, r"^cannot read the unit 'Pa\)' in '1 Pa\)' \(TokenError: "),
        ("1 kPa 2", None, r"^cannot read the unit 'kPa 2' in '1 kPa 2' \(ValueError: "),
        ("abc Pa", None, r"^expected '<number> <unit>' \(e\.g\. '1000 Pa'\), got 'abc Pa'$"),
        ("Pa", "pressure", r"^expected '<number> <unit>'"),
        ("", None, r"^expected '<number> <unit>'"),
        (b"1 Pa", None, r"^expected '<number> <unit>' .*got b'1 Pa'"),
        (1000.0, "pressure", r"^expected '<number> <unit>' .*got 1000\.0$"),
        ("nan Pa", None, r"^'nan Pa' is not finite$"),
        ("-inf deg", "angle", r"^'-inf deg' is not finite$"),
        ("1e400 Pa", None, r"^'1e400 Pa' is not finite$"),
        ("1e308 MPa", "pressure", r"^'1e308 MPa' is not finite in Pa \(overflow\)$"),
        ("1 Pa", "force", r"^unknown kind 'force'; known: pressure, surface energy, time, speed, length, angle$"),
        ("1 Pa", ["pressure"], r"^unknown kind \['pressure'\]"),
    ],
)
def test_parse_quantity_string_errors(text, kind, match):
    with pytest.raises(ValueError, match=match):
        parse_quantity_string(text, kind)
