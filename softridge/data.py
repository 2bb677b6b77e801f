"""Measured (or synthetic) β against layer thickness: a small documented CSV format.

Format ``softridge beta data v1`` (UTF-8 text)::

    # softridge beta data v1
    # synthetic: false
    # G: 1 kPa
    # gamma_s: 36 mN/m
    # theta_s: 120 deg
    # model: neo-hookean
    # n: 0.5
    # note: Essink et al., PDMS on glass
    H [um],beta,beta_err
    5.0,0.52,0.01
    36.0,0.31,0.02

* **Line 1** (the first non-blank line) is exactly ``# softridge beta data v1``.
* **Metadata**: then lines ``# key: value``, each key at most once (``note`` any number of
  times), all before the column header. Values with units are read by
  :func:`softridge.units.parse_quantity_string` (the unit is required):

  ============  ========================================================  ====================
  key           value                                                     required
  ============  ========================================================  ====================
  theta_s       solid angle θ_S ∈ (0, 180): ``120 deg`` (or ``120°``)     one of theta_s/gamma
  gamma         liquid surface tension, 0 < γ < 2γ_s: ``50 mN/m``         (gamma needs gamma_s)
  G             shear modulus: ``Pa``, ``kPa``, ``MPa``                   if H has a unit
  gamma_s       solid surface energy: ``N/m``, ``mN/m``, ``J/m^2``,       if H has a unit
                ``mJ/m^2``
  synthetic     ``true`` or ``false`` (default false): computed, not      no
                measured
  model         ``neo-hookean`` or ``gent``                               no
  I_m           Gent's I_m > 0 (only with ``model: gent``)                no
  n             Chasset–Thirion exponent n ∈ (0, 1) of the β values       no
  note          free text                                                 no
  ============  ========================================================  ====================

* **Column header** (the first line not starting with ``#``), comma separated, any order:
  one thickness column — ``H [m]``, ``H [mm]``, ``H [um]``, ``H [µm]``, ``H [μm]``,
  ``H [nm]``, or the dimensionless ``GH/gamma_s`` (= 1/s; then G and γ_s are optional) —
  ``beta`` (required, > 0: β = 0 is no measurement a power law can fit) and ``beta_err``
  (optional, the uncertainty, > 0).
* **Data rows**: one number per column, finite, thickness > 0; at least one row; no ``#``
  lines after the header. Blank lines are ignored everywhere.

s = γ_s/(G H) is computed with :func:`softridge.units.surface_number`; H [m] is kept when
G and γ_s are known (also for a dimensionless file). Every problem raises ``ValueError``
naming the file and the line, data row (1-based, counting data rows only) and column, or
the metadata field.

:func:`load_beta_data` reads a file into a :class:`BetaData`; :func:`make_beta_data`
builds one from arrays (same checks); :func:`save_beta_data` writes one (round trip).
"""

from __future__ import annotations

import csv
import dataclasses
import math
import os
import pathlib
import re
from types import MappingProxyType

import numpy as np

from . import units
from .materials import MODELS, as_material

__all__ = [
    "FORMAT_HEADER",
    "METADATA_KEYS",
    "THICKNESS_COLUMNS",
    "BetaData",
    "load_beta_data",
    "make_beta_data",
    "save_beta_data",
]

FORMAT_HEADER = "# softridge beta data v1"
METADATA_KEYS = ("synthetic", "G", "gamma_s", "theta_s", "gamma", "model", "I_m", "n", "note")
DIMENSIONLESS = "GH/gamma_s"
THICKNESS_COLUMNS = tuple(f"H [{u}]" for u in units.UNITS["length"]) + (DIMENSIONLESS,)
_H_COLUMN = re.compile(r"^H\s*\[\s*(.*?)\s*\]$")


@dataclasses.dataclass(frozen=True, eq=False)
class BetaData:
    """β against s = γ_s/(GH), in file order, with the scene it belongs to.

    ``H`` [m] is None when G or γ_s is unknown; ``gamma`` [N/m] is None when γ_s is unknown;
    ``metadata`` holds the header values as written (``note`` → list of str);
    ``thickness_unit`` is the thickness column's unit ("um", …) or "GH/gamma_s".
    """

    s: np.ndarray
    beta: np.ndarray
    beta_err: np.ndarray | None
    theta_s: float
    H: np.ndarray | None = None
    G: float | None = None
    gamma_s: float | None = None
    gamma: float | None = None
    synthetic: bool = False
    metadata: dict = dataclasses.field(default_factory=dict)
    source: str | None = None
    model: str | None = None
    I_m: float | None = None
    n: float | None = None
    thickness_unit: str = DIMENSIONLESS

    def __len__(self) -> int:
        return len(self.s)

    @property
    def notes(self) -> tuple:
        return tuple(self.metadata.get("note", ()))


# --------------------------------------------------------------------------- metadata values


def _parse_metadata(key: str, text: str):
    """One metadata value → its typed value (SI floats); ValueError without location."""
    if key == "synthetic":
        low = text.lower()
        if low not in ("true", "false"):
            raise ValueError(f"must be 'true' or 'false', got {text!r}")
        return low == "true"
    if key in ("G", "gamma_s", "gamma", "theta_s"):
        kind = {"G": "pressure", "gamma_s": "surface energy", "gamma": "surface energy", "theta_s": "angle"}[key]
        value = units.parse_quantity_string(text, kind)
        if key == "theta_s":
            return units.solid_angle_degrees(value)
        return units.positive(key, value)  # gamma's upper bound 2 gamma_s is checked once both are known
    if key == "model":
        if text not in MODELS:
            raise ValueError(f"must be one of {', '.join(MODELS)}, got {text!r}")
        return text
    if key in ("I_m", "n"):
        try:
            x = float(text)
        except ValueError:
            raise ValueError(f"must be a number, got {text!r}") from None
        if key == "I_m" and not (math.isfinite(x) and x > 0.0):
            raise ValueError(f"Gent's I_m must be finite and > 0, got {text!r}")
        if key == "n" and not (math.isfinite(x) and 0.0 < x < 1.0):
            raise ValueError(f"the Chasset–Thirion exponent n must lie in the open interval (0, 1), got {text!r}")
        return x
    return text  # note


def _scene(meta: dict, where, thickness_unit: str):
    """Cross-field checks; ``where(key)`` prefixes a message with its location."""
    G, gamma_s, theta, gamma = (meta.get(k) for k in ("G", "gamma_s", "theta_s", "gamma"))
    if theta is not None and gamma is not None:
        raise ValueError(f"{where('gamma')}give either theta_s or gamma, not both")
    if theta is None and gamma is None:
        raise ValueError(f"{where(None)}missing metadata field 'theta_s' (or 'gamma'): add e.g. '# theta_s: 120 deg'")
    if gamma is not None:
        if gamma_s is None:
            raise ValueError(f"{where('gamma')}'gamma' needs 'gamma_s' (to give theta_s = 2 arccos(gamma/(2 "
                             "gamma_s))); add '# gamma_s: ...' or give theta_s instead")
        try:
            theta = units.theta_from_gamma(gamma, gamma_s)
        except ValueError as exc:
            raise ValueError(f"{where('gamma')}{exc}") from None
    elif gamma_s is not None:
        try:
            gamma = units.gamma_from_theta(theta, gamma_s)
        except ValueError as exc:
            raise ValueError(f"{where('theta_s')}{exc}") from None
    if thickness_unit != DIMENSIONLESS:
        missing = [k for k, v in (("G", G), ("gamma_s", gamma_s)) if v is None]
        if missing:
            raise ValueError(f"{where(None)}thickness column 'H [{thickness_unit}]' has a unit, so metadata "
                             f"fields 'G' and 'gamma_s' are needed to compute s = gamma_s/(G H) "
                             f"(missing: {', '.join(missing)}); or use the dimensionless column '{DIMENSIONLESS}'")
    if meta.get("I_m") is not None or meta.get("model") is not None:
        try:  # the one rule of which law takes which parameter
            as_material(model=meta.get("model") or "neo-hookean", I_m=meta.get("I_m"))
        except ValueError as exc:
            raise ValueError(f"{where('I_m' if meta.get('I_m') is not None else 'model')}{exc}") from None
    return theta, gamma


def _thickness(G, gamma_s, thickness_unit, values):
    """(s, H or None) from the thickness column's values."""
    if thickness_unit == DIMENSIONLESS:
        s = units.checked_result("s", "1/(GH/gamma_s)", lambda: np.divide(1.0, values))
        H = units.thickness(G, gamma_s, s) if G is not None and gamma_s is not None else None
    else:
        H = np.asarray(units.parse_length(values, thickness_unit), dtype=float)
        s = units.surface_number(G, gamma_s, H)
    return np.asarray(s, dtype=float), (None if H is None else np.asarray(H, dtype=float))


# --------------------------------------------------------------------------- load


def _thickness_column(name: str):
    """The unit of a thickness column name, DIMENSIONLESS, or None (not a thickness column)."""
    if name == DIMENSIONLESS:
        return DIMENSIONLESS
    m = _H_COLUMN.match(name)
    if m is None:
        return None
    unit = m.group(1)
    if unit not in units.UNITS["length"]:
        raise ValueError(f"unknown unit {unit!r} in column header {name!r}; known: "
                         f"{', '.join(units.UNITS['length'])} (or the dimensionless column '{DIMENSIONLESS}')")
    return unit


def _cells(line: str, where: str) -> list:
    try:
        return [c.strip() for c in next(csv.reader([line]))]
    except csv.Error as exc:  # e.g. a field over csv.field_size_limit()
        raise ValueError(f"{where}: not a CSV line: {exc}") from None


def load_beta_data(path) -> BetaData:
    """Read a ``softridge beta data v1`` CSV file (format in the module docstring)."""
    source = os.fspath(path)
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{source}: not UTF-8 text ({exc})") from None
    lines = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines())]
    lines = [(i, ln) for i, ln in lines if ln]
    if not lines:
        raise ValueError(f"{source}: empty file; the first line must be {FORMAT_HEADER!r}")
    first_no, first = lines[0]
    body = " ".join(first.lstrip("#").split())
    if not first.startswith("#") or body != FORMAT_HEADER.lstrip("# "):
        hint = " (unsupported version)" if body.startswith("softridge beta data") else ""
        raise ValueError(f"{source}: line {first_no}: expected the format line {FORMAT_HEADER!r}{hint}, got {first!r}")

    meta_raw: dict = {}
    meta: dict = {}
    meta_line: dict = {}
    k = 1
    while k < len(lines) and lines[k][1].startswith("#"):
        no, ln = lines[k]
        body = ln[1:].strip()
        key, sep, value = body.partition(":")
        key, value = key.strip(), value.strip()
        if not sep or not key:
            raise ValueError(f"{source}: line {no}: metadata lines must read '# key: value' "
                             f"(free text goes in '# note: ...'), got {ln!r}")
        if key not in METADATA_KEYS:
            raise ValueError(f"{source}: line {no}: unknown metadata key {key!r}; known: {', '.join(METADATA_KEYS)}")
        if key in meta_line and key != "note":
            raise ValueError(f"{source}: line {no}: duplicate metadata key {key!r} (first on line {meta_line[key]})")
        if not value:
            raise ValueError(f"{source}: line {no}, metadata field {key!r}: empty value")
        try:
            typed = _parse_metadata(key, value)
        except ValueError as exc:
            raise ValueError(f"{source}: line {no}, metadata field {key!r}: {exc}") from None
        if key == "note":
            meta_raw.setdefault("note", []).append(value)
        else:
            meta_raw[key], meta[key] = value, typed
        meta_line.setdefault(key, no)
        k += 1

    if k >= len(lines):
        raise ValueError(f"{source}: no column header (e.g. 'H [um],beta,beta_err') after the metadata")
    header_no, header_line = lines[k]
    columns = _cells(header_line, f"{source}: line {header_no} (column header)")
    thickness_unit, col_index = None, {}
    for j, name in enumerate(columns):
        try:
            tu = _thickness_column(name)
        except ValueError as exc:
            raise ValueError(f"{source}: line {header_no} (column header): {exc}") from None
        key = "thickness" if tu is not None else name
        if key not in ("thickness", "beta", "beta_err"):
            raise ValueError(f"{source}: line {header_no} (column header): unknown column {name!r}; known: a "
                             f"thickness column ({', '.join(THICKNESS_COLUMNS)}), 'beta', 'beta_err'")
        if key in col_index:
            raise ValueError(f"{source}: line {header_no} (column header): more than one "
                             f"{'thickness' if key == 'thickness' else repr(key)} column")
        col_index[key] = j
        if tu is not None:
            thickness_unit = tu
    for key, what in (("thickness", f"a thickness column ({', '.join(THICKNESS_COLUMNS)})"), ("beta", "'beta'")):
        if key not in col_index:
            raise ValueError(f"{source}: line {header_no} (column header): missing required column {what}; "
                             f"got {columns}")

    def where(key):
        if key is None:
            return f"{source}: "
        return f"{source}: line {meta_line[key]}, metadata field {key!r}: "

    theta, gamma = _scene(meta, where, thickness_unit)

    rows = lines[k + 1:]
    if not rows:
        raise ValueError(f"{source}: empty data: no data rows after the column header (line {header_no})")
    values = {key: np.empty(len(rows)) for key in col_index}
    for r, (no, ln) in enumerate(rows, start=1):
        loc = f"{source}: data row {r} (line {no})"
        if ln.startswith("#"):
            raise ValueError(f"{loc}: metadata/comment lines must come before the column header")
        cells = _cells(ln, loc)
        if len(cells) != len(columns):
            raise ValueError(f"{loc}: {len(cells)} cells, but the header has {len(columns)} columns {columns}")
        for key, j in col_index.items():
            cell, col = cells[j], columns[j]
            try:
                x = float(cell)
            except ValueError:
                raise ValueError(f"{loc}, column {col!r}: not a number: {cell!r}") from None
            if not math.isfinite(x):
                raise ValueError(f"{loc}, column {col!r}: must be finite, got {cell!r}")
            if key == "thickness" and x <= 0.0:
                raise ValueError(f"{loc}, column {col!r}: thickness must be > 0, got {cell!r}")
            if key == "beta" and x <= 0.0:
                raise ValueError(f"{loc}, column {col!r}: beta must be > 0, got {cell!r}")
            if key == "beta_err" and x <= 0.0:
                raise ValueError(f"{loc}, column {col!r}: the uncertainty beta_err must be > 0, got {cell!r}")
            values[key][r - 1] = x

    try:
        s, H = _thickness(meta.get("G"), meta.get("gamma_s"), thickness_unit, values["thickness"])
    except ValueError as exc:
        raise ValueError(f"{source}: column {columns[col_index['thickness']]!r}: {exc}") from None
    return BetaData(s=s, beta=values["beta"], beta_err=values.get("beta_err"), theta_s=float(theta), H=H,
                    G=meta.get("G"), gamma_s=meta.get("gamma_s"), gamma=None if gamma is None else float(gamma),
                    synthetic=meta.get("synthetic", False), metadata=meta_raw, source=source,
                    model=meta.get("model"), I_m=meta.get("I_m"), n=meta.get("n"), thickness_unit=thickness_unit)


# --------------------------------------------------------------------------- build / save


def _column(name: str, values, *, positive: bool, allow_zero: bool = False):
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be an array of real numbers") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array, got shape {arr.shape}")
    for i, x in enumerate(arr):
        if not math.isfinite(x):
            raise ValueError(f"{name}[{i}] must be finite, got {x}")
        if positive and not (x > 0.0 or (allow_zero and x == 0.0)):
            raise ValueError(f"{name}[{i}] must be {'>= 0' if allow_zero else '> 0'}, got {x}")
    return arr


def make_beta_data(beta, *, s=None, H=None, beta_err=None, theta_s=None, gamma=None, G=None, gamma_s=None,
                   synthetic=False, model=None, I_m=None, n=None, notes=(), thickness_unit=None,
                   source=None) -> BetaData:
    """A :class:`BetaData` from arrays, with the checks of :func:`load_beta_data`.

    Give exactly one of ``s`` or ``H`` [m] (H needs G [Pa] and γ_s [N/m]), and one of
    ``theta_s`` [deg] or ``gamma`` [N/m] (γ needs γ_s). Scalars may be pint quantities.
    ``thickness_unit`` is the column :func:`save_beta_data` writes by default ("m" when H
    is given, else "GH/gamma_s").
    """
    if (s is None) == (H is None):
        raise ValueError("give exactly one of s (= gamma_s/(G H)) or H (thickness, m)")
    beta = _column("beta", beta, positive=True)
    meta: dict = {}
    if synthetic not in (True, False):
        raise ValueError(f"synthetic must be True or False, got {synthetic!r}")
    meta["synthetic"] = bool(synthetic)
    for key, value in (("G", G), ("gamma_s", gamma_s), ("gamma", gamma)):
        if value is not None:
            meta[key] = units.scalar(key, units.positive(key, value))
    if theta_s is not None:
        meta["theta_s"] = units.scalar("theta_s", units.solid_angle_degrees(theta_s))
    for key, value in (("model", model), ("I_m", I_m), ("n", n)):
        if value is not None:
            try:
                meta[key] = _parse_metadata(key, str(value))
            except ValueError as exc:
                raise ValueError(f"{key}: {exc}") from None
    if thickness_unit is None:
        thickness_unit = "m" if H is not None else DIMENSIONLESS
    if thickness_unit != DIMENSIONLESS and thickness_unit not in units.UNITS["length"]:
        raise ValueError(f"unknown thickness_unit {thickness_unit!r}; known: {', '.join(units.UNITS['length'])}, "
                         f"{DIMENSIONLESS}")
    if H is not None:
        if meta.get("G") is None or meta.get("gamma_s") is None:
            raise ValueError("H (thickness, m) needs G (Pa) and gamma_s (N/m) to compute s = gamma_s/(G H)")
        H = _column("H", units.magnitude("H", H), positive=True)
        s = units.surface_number(meta["G"], meta["gamma_s"], H)
    s = _column("s", s, positive=True)
    if H is None and meta.get("G") is not None and meta.get("gamma_s") is not None:
        H = units.thickness(meta["G"], meta["gamma_s"], s)
    for name, arr in (("beta", beta), ("H", H)):
        if arr is not None and len(arr) != len(s):
            raise ValueError(f"{name} has {len(arr)} values but s has {len(s)}")
    if beta_err is not None:
        beta_err = _column("beta_err", beta_err, positive=True)
        if len(beta_err) != len(s):
            raise ValueError(f"beta_err has {len(beta_err)} values but s has {len(s)}")

    def where(key):
        return "" if key is None else f"{key}: "

    # the check for a unit-carrying column is the saver's business here: a DIMENSIONLESS stand-in
    theta, gamma = _scene(meta, where, DIMENSIONLESS)
    if thickness_unit != DIMENSIONLESS and H is None:
        raise ValueError(f"thickness_unit {thickness_unit!r} needs G and gamma_s (to write H); "
                         f"use {DIMENSIONLESS!r}")
    notes = [" ".join(str(t).split()) for t in ([notes] if isinstance(notes, str) else notes)]  # one line each
    if not all(notes):
        raise ValueError("notes must not be empty")
    raw = {"synthetic": "true" if synthetic else "false"}
    for key in ("G", "gamma_s"):
        if key in meta:
            raw[key] = _with_unit(key, meta[key])
    if "gamma" in meta:
        raw["gamma"] = _with_unit("gamma", meta["gamma"])
    else:
        raw["theta_s"] = _with_unit("theta_s", theta)
    for key in ("model", "I_m", "n"):
        if key in meta:
            raw[key] = str(meta[key])
    if notes:
        raw["note"] = notes
    return BetaData(s=s, beta=beta, beta_err=beta_err, theta_s=float(theta), H=H, G=meta.get("G"),
                    gamma_s=meta.get("gamma_s"), gamma=None if gamma is None else float(gamma),
                    synthetic=bool(synthetic), metadata=raw, source=source, model=meta.get("model"),
                    I_m=meta.get("I_m"), n=meta.get("n"), thickness_unit=thickness_unit)


_SI_WRITE = MappingProxyType({"G": "Pa", "gamma_s": "N/m", "gamma": "N/m", "theta_s": "deg"})


def _with_unit(key: str, value: float) -> str:
    return f"{float(value)!r} {_SI_WRITE[key]}"


def save_beta_data(data: BetaData, path, *, thickness_unit: str | None = None) -> pathlib.Path:
    """Write ``data`` as a ``softridge beta data v1`` file (SI metadata, shortest round-trip floats).

    ``thickness_unit`` ("m", "um", …, or "GH/gamma_s") defaults to ``data.thickness_unit``;
    a unit needs ``data.H`` (i.e. G and γ_s). θ_S is written, or γ when the data were given by γ.
    """
    if not isinstance(data, BetaData):
        raise TypeError(f"data must be a BetaData (see make_beta_data), got {type(data).__name__}")
    unit = data.thickness_unit if thickness_unit is None else thickness_unit
    if unit == DIMENSIONLESS:
        column, thick = DIMENSIONLESS, 1.0 / np.asarray(data.s, dtype=float)
    elif unit in units.UNITS["length"]:
        if data.H is None:
            raise ValueError(f"thickness_unit {unit!r} needs H, i.e. G and gamma_s; use {DIMENSIONLESS!r}")
        column, thick = f"H [{unit}]", units.from_si(np.asarray(data.H, dtype=float), units.UNITS["length"][unit])
    else:
        raise ValueError(f"unknown thickness_unit {unit!r}; known: {', '.join(units.UNITS['length'])}, "
                         f"{DIMENSIONLESS}")
    out = [FORMAT_HEADER, f"# synthetic: {'true' if data.synthetic else 'false'}"]
    for key in ("G", "gamma_s"):
        value = getattr(data, key)
        if value is not None:
            out.append(f"# {key}: {_with_unit(key, value)}")
    by_gamma = "gamma" in data.metadata and "theta_s" not in data.metadata and data.gamma is not None
    out.append(f"# gamma: {_with_unit('gamma', data.gamma)}" if by_gamma
               else f"# theta_s: {_with_unit('theta_s', data.theta_s)}")
    for key in ("model", "I_m", "n"):
        value = getattr(data, key)
        if value is not None:
            out.append(f"# {key}: {value!r}" if key != "model" else f"# model: {value}")
    for note in data.notes:
        out.append(f"# note: {' '.join(str(note).split())}")
    cols = [column, "beta"] + (["beta_err"] if data.beta_err is not None else [])
    out.append(",".join(cols))
    arrays = [thick, np.asarray(data.beta, dtype=float)]
    if data.beta_err is not None:
        arrays.append(np.asarray(data.beta_err, dtype=float))
    for row in zip(*arrays, strict=True):
        out.append(",".join(repr(float(x)) for x in row))
    path = pathlib.Path(path)
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path
