"""softridge.data: the β-against-thickness CSV format — parsing, errors, round trips."""

import math

import numpy as np
import pytest

from softridge import data, units
from softridge.data import BetaData, load_beta_data, make_beta_data, save_beta_data

HEAD = "# softridge beta data v1\n"
SCENE = "# G: 1 kPa\n# gamma_s: 36 mN/m\n# theta_s: 120 deg\n"
GOOD = HEAD + SCENE + "H [um],beta,beta_err\n36,0.5,0.01\n5.0,0.52,0.02\n"


def write(tmp_path, text, name="beta.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# --------------------------------------------------------------------------- reading


def test_load_example(tmp_path):
    text = (HEAD + "# synthetic: true\n" + SCENE + "# model: gent\n# I_m: 10\n# n: 0.5\n"
            "# note: first note\n\n# note: second: with colon\n" "H [um],beta,beta_err\n36,0.5,0.01\n\n5.0,0.52,0.02\n")
    d = load_beta_data(write(tmp_path, text))
    assert isinstance(d, BetaData) and len(d) == 2
    np.testing.assert_allclose(d.s, [1.0, 7.2], rtol=1e-15)  # 0.036/(1e3 · 36e-6), 0.036/(1e3 · 5e-6)
    np.testing.assert_array_equal(d.beta, [0.5, 0.52])
    np.testing.assert_array_equal(d.beta_err, [0.01, 0.02])
    np.testing.assert_array_equal(d.H, [36e-6, 5e-6])
    assert (d.G, d.gamma_s, d.theta_s) == (1000.0, 0.036, 120.0)
    assert d.gamma == pytest.approx(0.036, rel=1e-14)
    assert d.synthetic is True and d.model == "gent" and d.I_m == 10.0 and d.n == 0.5
    assert d.notes == ("first note", "second: with colon")
    assert d.metadata["G"] == "1 kPa" and d.metadata["theta_s"] == "120 deg"
    assert d.source == str(tmp_path / "beta.csv") and d.thickness_unit == "um"


def test_defaults_and_column_order(tmp_path):
    d = load_beta_data(write(tmp_path, HEAD + SCENE + "beta, H [mm]\n0.3, 0.036\n0.1, 0.0036\n"))
    assert d.synthetic is False and d.beta_err is None and d.model is None and d.n is None and d.notes == ()
    np.testing.assert_allclose(d.s, [1.0, 10.0], rtol=1e-15)
    np.testing.assert_array_equal(d.beta, [0.3, 0.1])  # file order kept


@pytest.mark.parametrize(
    ("column", "value"),
    [("H [m]", "3.6e-5"), ("H [mm]", "0.036"), ("H [um]", "36"), ("H [\u00b5m]", "36"), ("H [\u03bcm]", "36"),
     ("H [nm]", "36000"), ("H[um]", "36")],
)
def test_thickness_units(tmp_path, column, value):
    d = load_beta_data(write(tmp_path, HEAD + SCENE + f"{column},beta\n{value},0.5\n"))
    assert d.s[0] == pytest.approx(1.0, rel=1e-15)
    assert d.H[0] == pytest.approx(36e-6, rel=1e-15)


def test_conversion_goes_through_units_surface_number(tmp_path, monkeypatch):
    seen = []
    real = units.surface_number

    def spy(G, gamma_s, H):
        seen.append((G, gamma_s, np.array(H)))
        return real(G, gamma_s, H)

    monkeypatch.setattr(units, "surface_number", spy)
    d = load_beta_data(write(tmp_path, GOOD))
    assert len(seen) == 1 and seen[0][:2] == (1000.0, 0.036)
    np.testing.assert_array_equal(seen[0][2], d.H)


def test_dimensionless_thickness(tmp_path):
    d = load_beta_data(write(tmp_path, HEAD + "# theta_s: 90 deg\nGH/gamma_s,beta\n0.5,0.1\n4,0.2\n"))
    np.testing.assert_array_equal(d.s, [2.0, 0.25])
    assert d.H is None and d.G is None and d.gamma_s is None and d.gamma is None
    assert d.theta_s == 90.0 and d.thickness_unit == "GH/gamma_s"
    d = load_beta_data(write(tmp_path, HEAD + SCENE + "GH/gamma_s,beta\n1,0.1\n"))
    assert d.H[0] == pytest.approx(36e-6, rel=1e-15)  # with G and γ_s, H is known too


def test_gamma_instead_of_theta(tmp_path):
    d = load_beta_data(write(tmp_path, HEAD + "# gamma_s: 36 mN/m\n# gamma: 36 mN/m\nGH/gamma_s,beta\n1,0.1\n"))
    assert d.theta_s == pytest.approx(120.0, rel=1e-14) and d.gamma == 0.036


# --------------------------------------------------------------------------- errors


BAD = [
    # (file text, regex the message must match after the file name)
    ("", r"empty file"),
    ("# softridge beta data v2\n" + SCENE + "H [um],beta\n1,1\n", r"line 1: expected the format line .*unsupported"),
    (SCENE + "H [um],beta\n1,1\n", r"line 1: expected the format line '# softridge beta data v1'"),
    (HEAD + SCENE, r"no column header"),
    (HEAD + SCENE + "H [um],beta_err\n1,1\n", r"line 5 \(column header\): missing required column 'beta'"),
    (HEAD + SCENE + "beta\n1\n", r"line 5 \(column header\): missing required column a thickness column"),
    (HEAD + SCENE + "H [furlong],beta\n1,1\n",
     r"line 5 \(column header\): unknown unit 'furlong' in column header 'H \[furlong\]'; known: m, mm, um"),
    (HEAD + SCENE + "H [um],beta,U\n1,1,1\n", r"line 5 \(column header\): unknown column 'U'"),
    (HEAD + SCENE + "H [um],GH/gamma_s,beta\n1,1,1\n", r"line 5 \(column header\): more than one thickness column"),
    (HEAD + SCENE + "H [um],beta,beta\n1,1,1\n", r"line 5 \(column header\): more than one 'beta' column"),
    (HEAD + SCENE + "H [um],beta\n", r"empty data: no data rows after the column header \(line 5\)"),
    (HEAD + SCENE + "H [um],beta\n\n\n", r"empty data"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n2,abc\n", r"data row 2 \(line 7\), column 'beta': not a number: 'abc'"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n2,\n", r"data row 2 \(line 7\), column 'beta': not a number: ''"),
    (HEAD + SCENE + "H [um],beta\nnan,0.5\n", r"data row 1 \(line 6\), column 'H \[um\]': must be finite"),
    (HEAD + SCENE + "H [um],beta\n1,inf\n", r"data row 1 \(line 6\), column 'beta': must be finite"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n0,0.5\n", r"data row 2 \(line 7\), column 'H \[um\]': thickness must be > 0"),
    (HEAD + SCENE + "GH/gamma_s,beta\n-1,0.5\n", r"data row 1 \(line 6\), column 'GH/gamma_s': thickness must be > 0"),
    (HEAD + SCENE + "H [um],beta\n1,-0.5\n", r"data row 1 \(line 6\), column 'beta': beta must be > 0, got '-0.5'"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n2,0\n", r"data row 2 \(line 7\), column 'beta': beta must be > 0, got '0'"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n2,-0.0\n", r"data row 2 \(line 7\), column 'beta': beta must be > 0"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n2,NaN\n", r"data row 2 \(line 7\), column 'beta': must be finite, got 'NaN'"),
    (HEAD + SCENE + "H [um],beta,beta_err\n1,0.5,0\n", r"data row 1 \(line 6\), column 'beta_err': .* must be > 0"),
    (HEAD + SCENE + "H [um],beta,beta_err\n1,0.5,-0.1\n", r"data row 1 \(line 6\), column 'beta_err'"),
    (HEAD + SCENE + "H [um],beta\n1,0.5,3\n", r"data row 1 \(line 6\): 3 cells, but the header has 2 columns"),
    (HEAD + SCENE + "H [um],beta\n1,0.5\n# G: 2 kPa\n", r"data row 2 \(line 7\): metadata/comment lines must come"),
    (HEAD + "# G: 1 kPa\n# gamma_s: 36 mN/m\nH [um],beta\n1,1\n", r"missing metadata field 'theta_s' \(or 'gamma'\)"),
    (HEAD + "# gamma_s: 36 mN/m\n# theta_s: 120 deg\nH [um],beta\n1,1\n",
     r"thickness column 'H \[um\]' has a unit, .*'G' and 'gamma_s' are needed .*\(missing: G\)"),
    (HEAD + "# G: 1 kPa\n# theta_s: 120 deg\nH [nm],beta\n1,1\n", r"\(missing: gamma_s\)"),
    (HEAD + "# theta_s: 120 deg\nH [m],beta\n1,1\n", r"\(missing: G, gamma_s\)"),
    (HEAD + SCENE + "# G: 2 kPa\nH [um],beta\n1,1\n", r"line 5: duplicate metadata key 'G' \(first on line 2\)"),
    (HEAD + SCENE + "# Theta: 120 deg\nH [um],beta\n1,1\n", r"line 5: unknown metadata key 'Theta'; known: synthetic"),
    (HEAD + SCENE + "# a free comment\nH [um],beta\n1,1\n", r"line 5: metadata lines must read '# key: value'"),
    (HEAD + SCENE + "# note:\nH [um],beta\n1,1\n", r"line 5, metadata field 'note': empty value"),
    (HEAD + "# G: -1 kPa\n# gamma_s: 36 mN/m\n# theta_s: 120 deg\nH [um],beta\n1,1\n",
     r"line 2, metadata field 'G': G \(shear modulus\) must be > 0 Pa"),
    (HEAD + "# G: 1 mN/m\n# gamma_s: 36 mN/m\n# theta_s: 120 deg\nH [um],beta\n1,1\n",
     r"line 2, metadata field 'G': unit 'mN/m' .* is not a pressure unit"),
    (HEAD + "# G: 1000\n# gamma_s: 36 mN/m\n# theta_s: 120 deg\nH [um],beta\n1,1\n",
     r"line 2, metadata field 'G': '1000' has no unit"),
    (HEAD + "# theta_s: 190 deg\nGH/gamma_s,beta\n1,1\n", r"line 2, metadata field 'theta_s': .*\(0, 180\)"),
    (HEAD + "# gamma: 50 mN/m\nGH/gamma_s,beta\n1,1\n", r"line 2, metadata field 'gamma': 'gamma' needs 'gamma_s'"),
    (HEAD + "# gamma_s: 20 mN/m\n# gamma: 50 mN/m\nGH/gamma_s,beta\n1,1\n",
     r"line 3, metadata field 'gamma': gamma .*\(0, 2 gamma_s\) = \(0, 0\.04\) N/m"),
    (HEAD + "# gamma_s: 36 mN/m\n# gamma: 30 mN/m\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n",
     r"line 3, metadata field 'gamma': give either theta_s or gamma, not both"),
    (HEAD + "# synthetic: maybe\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n",
     r"line 2, metadata field 'synthetic': must be 'true' or 'false'"),
    (HEAD + "# model: mooney\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n",
     r"line 2, metadata field 'model': must be one of neo-hookean, gent"),
    (HEAD + "# I_m: 10\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n",
     r"line 2, metadata field 'I_m': I_m applies only to model='gent'; leave it None for 'neo-hookean'"),
    (HEAD + "# model: gent\n# I_m: -3\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n",
     r"line 3, metadata field 'I_m': Gent's I_m must be finite and > 0"),
    (HEAD + "# n: 1.5\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n",
     r"line 2, metadata field 'n': .*open interval \(0, 1\)"),
    (HEAD + "# n: half\n# theta_s: 120 deg\nGH/gamma_s,beta\n1,1\n", r"line 2, metadata field 'n': must be a number"),
]


@pytest.mark.parametrize(("text", "match"), BAD)
def test_bad_files(tmp_path, text, match):
    path = write(tmp_path, text, name="bad_file.csv")
    with pytest.raises(ValueError, match=match) as info:
        load_beta_data(path)
    assert str(info.value).startswith(f"{path}: ")  # every message names the file first


def test_not_utf8(tmp_path):
    path = tmp_path / "latin1.csv"
    path.write_bytes((HEAD + SCENE + "H [\u00b5m],beta\n1,1\n").encode("latin-1"))
    with pytest.raises(ValueError, match=r"latin1\.csv: not UTF-8 text"):
        load_beta_data(path)


# --------------------------------------------------------------------------- building and saving


def _assert_same(a: BetaData, b: BetaData, rtol=1e-15):
    np.testing.assert_allclose(a.s, b.s, rtol=rtol)
    np.testing.assert_array_equal(a.beta, b.beta)
    if a.beta_err is None:
        assert b.beta_err is None
    else:
        np.testing.assert_array_equal(a.beta_err, b.beta_err)
    if a.H is None:
        assert b.H is None
    else:
        np.testing.assert_allclose(a.H, b.H, rtol=rtol)
    for name in ("theta_s", "G", "gamma_s", "gamma", "I_m", "n"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None and y is None) or x == pytest.approx(y, rel=1e-14), name
    for name in ("synthetic", "model", "notes"):
        assert getattr(a, name) == getattr(b, name), name


@pytest.mark.parametrize("unit", ["m", "mm", "um", "\u00b5m", "\u03bcm", "nm", "GH/gamma_s"])
def test_round_trip(tmp_path, unit):
    H = np.array([3.6e-6, 36e-6, 0.36e-3, 1.234567e-5])
    d = make_beta_data([0.7, 0.5, 0.31, 1e-3], H=H, beta_err=[0.01, 0.02, 0.03, 0.04], G=1e3, gamma_s=0.036,
                       theta_s=120.0, synthetic=True, model="gent", I_m=10.0, n=0.25,
                       notes=["made by softridge", "multi\nline"], thickness_unit=unit)
    np.testing.assert_allclose(d.s, [10.0, 1.0, 0.1, 0.036 / (1e3 * 1.234567e-5)], rtol=1e-15)
    assert d.notes == ("made by softridge", "multi line")  # one line each, as written
    path = save_beta_data(d, tmp_path / "rt.csv")
    back = load_beta_data(path)
    _assert_same(d, back, rtol=4e-16 if unit != "GH/gamma_s" else 1e-15)
    assert back.thickness_unit == unit and back.notes == ("made by softridge", "multi line")
    assert back.source == str(path)
    again = save_beta_data(back, tmp_path / "rt2.csv")
    assert again.read_text(encoding="utf-8") == path.read_text(encoding="utf-8")  # a fixed point


def test_round_trip_dimensionless_and_gamma(tmp_path):
    d = make_beta_data([0.1, 0.2], s=[0.5, 2.0], gamma=0.05, gamma_s=0.036)
    assert d.H is None and d.theta_s == pytest.approx(2 * math.degrees(math.acos(0.05 / 0.072)), rel=1e-14)
    text = save_beta_data(d, tmp_path / "g.csv").read_text(encoding="utf-8")
    assert "# gamma: 0.05 N/m\n" in text and "theta_s" not in text and "GH/gamma_s,beta\n2.0,0.1\n0.5,0.2\n" in text
    back = load_beta_data(tmp_path / "g.csv")
    _assert_same(d, back)
    assert back.gamma == 0.05


def test_save_loaded_file_in_other_unit(tmp_path):
    d = load_beta_data(write(tmp_path, GOOD))
    text = save_beta_data(d, tmp_path / "m.csv", thickness_unit="nm").read_text(encoding="utf-8")
    assert "H [nm],beta,beta_err\n36000.0,0.5,0.01\n5000.0,0.52,0.02\n" in text
    assert "# G: 1000.0 Pa\n# gamma_s: 0.036 N/m\n# theta_s: 120.0 deg\n" in text
    _assert_same(d, load_beta_data(tmp_path / "m.csv"))


def test_make_beta_data_accepts_pint(tmp_path):
    pint = pytest.importorskip("pint")
    Q = pint.UnitRegistry().Quantity
    d = make_beta_data([0.5], H=Q(np.array([36.0]), "um"), G=Q(1, "kPa"), gamma_s=Q(36, "mN/m"),
                       theta_s=Q(120, "deg"))
    assert d.s[0] == pytest.approx(1.0, rel=1e-14) and d.thickness_unit == "m"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"s": [1.0], "H": [1e-6]}, r"exactly one of s .* or H"),
        ({}, r"exactly one of s .* or H"),
        ({"H": [1e-6]}, r"H \(thickness, m\) needs G \(Pa\) and gamma_s"),
        ({"s": [1.0], "beta": [-0.1]}, r"beta\[0\] must be > 0"),
        ({"s": [1.0, 2.0], "beta": [0.1, 0.0]}, r"beta\[1\] must be > 0, got 0\.0"),
        ({"s": [1.0, 0.0], "beta": [0.1, 0.2]}, r"s\[1\] must be > 0"),
        ({"s": [1.0, math.nan], "beta": [0.1, 0.2]}, r"s\[1\] must be finite"),
        ({"s": [1.0, 2.0]}, r"beta has 1 values but s has 2"),
        ({"s": [1.0], "beta_err": [0.0]}, r"beta_err\[0\] must be > 0"),
        ({"s": [1.0], "beta": []}, r"beta must be a non-empty 1-D array"),
        ({"s": [1.0], "theta_s": None}, r"missing metadata field 'theta_s'"),
        ({"s": [1.0], "theta_s": 200.0}, r"^theta_s .*\(0, 180\)"),
        ({"s": [1.0], "theta_s": None, "gamma": 0.05}, r"^gamma: 'gamma' needs 'gamma_s'"),
        ({"s": [1.0], "thickness_unit": "um"}, r"thickness_unit 'um' needs G and gamma_s"),
        ({"s": [1.0], "thickness_unit": "km"}, r"unknown thickness_unit 'km'"),
        ({"s": [1.0], "model": "gent", "I_m": 0}, r"^I_m: Gent's I_m must be finite and > 0"),
        ({"s": [1.0], "n": 1.0}, r"^n: .*open interval \(0, 1\)"),
        ({"s": [1.0], "synthetic": "yes"}, r"synthetic must be True or False"),
        ({"s": [1.0], "notes": ["ok", "  "]}, r"notes must not be empty"),
    ],
)
def test_make_beta_data_errors(kwargs, match):
    args = {"beta": [0.5], "theta_s": 120.0} | kwargs
    with pytest.raises(ValueError, match=match):
        make_beta_data(**args)


def test_save_errors(tmp_path):
    d = make_beta_data([0.5], s=[1.0], theta_s=120.0)
    with pytest.raises(ValueError, match=r"thickness_unit 'um' needs H, i\.e\. G and gamma_s"):
        save_beta_data(d, tmp_path / "x.csv", thickness_unit="um")
    with pytest.raises(ValueError, match=r"unknown thickness_unit 'inch'"):
        save_beta_data(d, tmp_path / "x.csv", thickness_unit="inch")
    with pytest.raises(TypeError, match=r"data must be a BetaData"):
        save_beta_data({"s": [1.0]}, tmp_path / "x.csv")
    assert not (tmp_path / "x.csv").exists()


def test_documented_names():
    assert data.FORMAT_HEADER == "# softridge beta data v1"
    assert "GH/gamma_s" in data.THICKNESS_COLUMNS and "H [um]" in data.THICKNESS_COLUMNS
    for key in data.METADATA_KEYS:
        assert f"``{key}``" in data.__doc__ or f"  {key} " in data.__doc__


def test_beta_zero_is_refused_before_a_fit(tmp_path, monkeypatch, capsys):
    """A β = 0 row used to load and fail later in the fit without the file; now the loader
    names the file and row, and `softridge fit` exits 2 before any solve."""
    import softridge.fit
    from softridge.cli import main

    monkeypatch.setattr(softridge.fit, "fit_beta", lambda *a, **k: pytest.fail("fitted despite bad data"))
    path = write(tmp_path, HEAD + "# theta_s: 120 deg\nGH/gamma_s,beta\n1.0,0.3\n0.5,0\n", name="zero.csv")
    assert main(["fit", str(path), "--resolution", "coarse"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"softridge: error: {path}: data row 2 (line 5), column 'beta': beta must be > 0")
