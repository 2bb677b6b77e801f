"""Linear rheologies of the substrate: Chasset–Thirion, Prony series, and one fitted to measurements.

The power density of a translated static ridge, eq. (18) of the paper (P_psi), holds for
any relaxation function ψ(t) = G + ψ₁(t). A rheology here is the static (equilibrium)
shear modulus G [Pa] and ψ₁, with the complex modulus G*(ω) = G + iω ∫₀^∞ ψ₁ e^{−iωt} dt:

* `ChassetThirion` (G, n, λ): ψ₁ = G (t/λ)^{−n}/Γ(1−n), G* = G[1 + (iωλ)^n] (eq. (23),
  CT_fourier);
* `Prony` (g_k, τ_k, G): ψ₁ = Σ_k g_k e^{−t/τ_k}, G* = G + Σ_k g_k iωτ_k/(1 + iωτ_k).

Each gives the memory kernel of the travelling-wave integral at layer thickness H and
speed U (`Rheology.line_kernel`, of `softridge.kernel`) and the factor that turns the
kernel's β into D/(γU) (`Rheology.speed_factor`). Both are frozen pytrees: `jax.grad`
differentiates in G, n, λ, g_k, τ_k. Construction does not validate (a pytree also
carries derivatives); `check_rheology` does, and every entry point calls it.

Measured data — a CSV file of ω, G′(ω), G″(ω) with units, format
``softridge rheology data v1`` (UTF-8)::

    # softridge rheology data v1
    # synthetic: true
    # note: Chasset–Thirion G = 1 kPa, n = 0.55, λ = 10 ms (a model, not a measurement)
    omega [rad/s],G' [Pa],G'' [Pa]
    0.01,1000.3,1.2
    0.1,1002.0,4.3

* **Line 1** (the first non-blank line) is exactly ``# softridge rheology data v1``.
* **Metadata**: then lines ``# key: value``: ``synthetic`` (``true``/``false``, default
  false: computed, not measured) at most once, ``note`` (free text) any number of times.
* **Column header** (the first line not starting with ``#``), comma separated, in any
  order: one frequency column — ``omega [rad/s]`` (angular frequency) or ``f [Hz]``
  (ω = 2πf) — and the two moduli ``G' [U]`` (storage) and ``G'' [U]`` (loss), U one of
  Pa, kPa, MPa (:data:`PRESSURE_UNITS`).
* **Data rows**: one number per column, finite; ω > 0, G′ > 0, G″ ≥ 0; at least two
  rows, distinct frequencies. Blank lines are ignored; no ``#`` lines after the header.

Every problem raises ``ValueError`` naming the file and the line (and the data row,
1-based, and the column). :func:`load_rheology_data` reads one into `RheologyData`,
:func:`save_rheology_data` writes one, :func:`synthetic_rheology_data` makes one from
a model (no invented measurements), and :func:`fit_prony` / :func:`from_measurements`
fit a non-negative Prony series to it (`scipy.optimize.nnls`).
"""

from __future__ import annotations

import csv
import dataclasses
import math
import os
import pathlib
import re
from types import MappingProxyType

import jax
import jax.numpy as jnp
import numpy as np

from .checks import finite_number, is_concrete, validate_n
from .kernel import STEP, PowerLaw, PronyKernel

FORMAT_HEADER = "# softridge rheology data v1"
PRESSURE_UNITS = MappingProxyType({"Pa": 1.0, "kPa": 1e3, "MPa": 1e6})  # factor to Pa
FREQUENCY_COLUMNS = MappingProxyType({"omega [rad/s]": 1.0, "f [Hz]": 2.0 * math.pi})  # factor to rad/s
FIT_RTOL = 0.01  # fit_prony: the RMS relative misfit of G* asked of the fewest terms (≈ rheometer precision)
FIT_MAX_TERMS = 24  # fit_prony: the most terms tried
FIT_MARGIN = 0.5  # decades of τ beyond 1/ω_max and 1/ω_min covered by the Prony grid


class Rheology:
    """A linear rheology: static modulus G [Pa] and relaxation function ψ₁ (see the module docstring).

    Subclasses define `modulus`, `relaxation`, `line_kernel` and `speed_factor`; the rest
    follows from G*(ω).
    """

    def modulus(self, omega):  # pragma: no cover - abstract
        raise NotImplementedError

    def storage(self, omega):
        """G′(ω) [Pa].

        Parameters
        ----------
        omega : array
            Angular frequency [rad/s].

        Returns
        -------
        jax.Array
        """
        return jnp.real(self.modulus(omega))

    def loss(self, omega):
        """G″(ω) [Pa].

        Parameters
        ----------
        omega : array
            Angular frequency [rad/s].

        Returns
        -------
        jax.Array
        """
        return jnp.imag(self.modulus(omega))

    def loss_ratio(self, omega):
        """G″(ω)/G: the factor of linear theory (`softridge.linear.dissipation_hat`).

        Parameters
        ----------
        omega : array
            Angular frequency [rad/s].

        Returns
        -------
        jax.Array
        """
        return self.loss(omega) / self.G

    def loss_tangent(self, omega):
        """tan δ = G″(ω)/G′(ω): the size of the viscous stress against the elastic one.

        Parameters
        ----------
        omega : array
            Angular frequency [rad/s].

        Returns
        -------
        jax.Array
        """
        Gs = self.modulus(omega)
        return jnp.imag(Gs) / jnp.real(Gs)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class ChassetThirion(Rheology):
    """G* = G[1 + (iωλ)^n], eq. (23) (CT_fourier); ψ₁(t) = G (t/λ)^{−n}/Γ(1−n).

    Parameters
    ----------
    n : float
        The exponent, 0 < n < 1.
    relaxation_time : float
        λ [s] > 0.
    G : float
        The static shear modulus [Pa] > 0 (the scene's G: s = γ_s/(GH)).

    Example
    -------
    >>> ct = ChassetThirion(0.5, 1.0, 1000.0)
    >>> round(float(ct.loss(1.0)), 6)  # G sin(nπ/2) at ωλ = 1
    707.106781
    """

    n: float
    relaxation_time: float
    G: float

    def modulus(self, omega):
        """G*(ω) = G[1 + (iωλ)^n] [Pa].

        Parameters
        ----------
        omega : array
            Angular frequency [rad/s], > 0.

        Returns
        -------
        jax.Array (complex)
        """
        w = jnp.asarray(omega, float) * self.relaxation_time
        return self.G * (1.0 + w**self.n * jnp.exp(0.5j * math.pi * self.n))

    def relaxation(self, t):
        """ψ₁(t) = G (t/λ)^{−n}/Γ(1−n) [Pa], t > 0 [s].

        Parameters
        ----------
        t : array

        Returns
        -------
        jax.Array
        """
        return self.G * (jnp.asarray(t, float) / self.relaxation_time) ** (-self.n) / jnp.exp(
            jax.lax.lgamma(1.0 - self.n))

    def line_kernel(self, speed):
        """The kernel of eq. (29) (beta_num): `PowerLaw` (n), the same for every speed.

        Parameters
        ----------
        speed : array (B,)
            U/H [1/s] (unused: the power law factors it out).

        Returns
        -------
        PowerLaw
        """
        return PowerLaw(self.n)

    def speed_factor(self, speed, s):
        """(U/U*)^n = (λU/(sH))^n: D/(γU) = β (U/U*)^n, eq. (1) (definitionbeta), U* = γ_s/(Gλ).

        Parameters
        ----------
        speed : array (B,)
            U/H [1/s].
        s : float
            γ_s/(GH).

        Returns
        -------
        jax.Array (B,)
        """
        return (jnp.asarray(speed, float) * self.relaxation_time / s) ** self.n

    def to_prony(self, tau_min, tau_max, step=STEP) -> "Prony":
        """The Prony series of ψ₁ on τ ∈ [τ_min, τ_max]: t^{−n}/Γ(1−n) = ∫ ρ^{n−1} e^{−ρt} dρ/(Γ(n)Γ(1−n)).

        The trapezoid rule in ln ρ (ρ = λ/τ), step h, gives g_j = G h (λ/τ_j)^n sin(nπ)/π
        (Γ(n)Γ(1−n) = π/sin nπ) — the nodes of `kernel.ExpSum`, with its relative error
        ≈ 2|Γ(n + 2πi/h)|/Γ(n) inside the range. The terms slower than τ_max (their sum, a
        geometric series) are lumped into the slowest term: a nearly constant kernel,
        which the translated ridge does not dissipate (the constant part of ψ, eq. (24)).
        Faster than τ_min the series is cut: ψ₁ saturates at times below about τ_min.

        Parameters
        ----------
        tau_min, tau_max : float
            [s], 0 < τ_min < τ_max.
        step : float
            h, in ln τ (default `kernel.STEP` = 0.4: about 5.8 terms per decade).

        Returns
        -------
        Prony

        Example
        -------
        >>> p = ChassetThirion(0.5, 1.0, 1.0).to_prony(1e-6, 1e6)
        >>> round(float(p.relaxation(1.0) / ChassetThirion(0.5, 1.0, 1.0).relaxation(1.0)), 6)
        1.0
        """
        tau_min = finite_number("tau_min", tau_min)
        tau_max = finite_number("tau_max", tau_max)
        if not 0.0 < tau_min < tau_max:
            raise ValueError(f"tau_min, tau_max must satisfy 0 < tau_min < tau_max, got {tau_min!r}, {tau_max!r}")
        K = int(math.ceil(math.log(tau_max / tau_min) / step)) + 1
        tau = tau_max * np.exp(-step * np.arange(K))[::-1]  # ascending, tau[-1] = tau_max
        n, lam = self.n, self.relaxation_time
        rho = lam / jnp.asarray(tau)
        g = self.G * step * rho**n * jnp.sin(math.pi * n) / math.pi
        # Σ_{j ≥ 1} of the slower nodes ρ_K e^{−jh}: g_K e^{−nh}/(1 − e^{−nh})
        g = g.at[-1].add(g[-1] * jnp.exp(-n * step) / (-jnp.expm1(-n * step)))
        return Prony(g, jnp.asarray(tau), self.G)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Prony(Rheology):
    """ψ₁(t) = Σ_k g_k e^{−t/τ_k}; G* = G + Σ_k g_k iωτ_k/(1 + iωτ_k) (the generalised Maxwell solid).

    Parameters
    ----------
    g : array (N,)
        g_k ≥ 0 [Pa].
    tau : array (N,)
        τ_k > 0 [s].
    G : float
        The static (equilibrium) shear modulus G = G′(0) [Pa] > 0.

    Example
    -------
    >>> p = Prony(np.array([1000.0]), np.array([1.0]), 1000.0)
    >>> round(float(p.storage(1.0)), 6), round(float(p.loss(1.0)), 6)  # G + g/2, g/2 at ωτ = 1
    (1500.0, 500.0)
    """

    g: jax.Array
    tau: jax.Array
    G: float

    def modulus(self, omega):
        """G*(ω) = G + Σ_k g_k iωτ_k/(1 + iωτ_k) [Pa].

        Parameters
        ----------
        omega : array
            Angular frequency [rad/s].

        Returns
        -------
        jax.Array (complex)
        """
        wt = jnp.asarray(omega, float)[..., None] * self.tau
        return self.G + jnp.sum(self.g * (wt**2 + 1j * wt) / (1.0 + wt**2), axis=-1)

    def relaxation(self, t):
        """ψ₁(t) = Σ_k g_k e^{−t/τ_k} [Pa].

        Parameters
        ----------
        t : array
            [s].

        Returns
        -------
        jax.Array
        """
        return jnp.sum(self.g * jnp.exp(-jnp.asarray(t, float)[..., None] / self.tau), axis=-1)

    def line_kernel(self, speed):
        """`PronyKernel` with a_k = g_k/G and r_k = H/(Uτ_k), one row of rates per speed.

        Parameters
        ----------
        speed : array (B,)
            U/H [1/s].

        Returns
        -------
        PronyKernel
            Its β-slot is D/(γU) (`PronyKernel.prefactor`).
        """
        speed = jnp.asarray(speed, float)
        return PronyKernel(self.g / self.G, 1.0 / (speed[..., None] * self.tau))

    def speed_factor(self, speed, s):
        """1: the kernel of a Prony series gives D/(γU) directly.

        Parameters
        ----------
        speed : array (B,)
        s : float

        Returns
        -------
        jax.Array (B,)
        """
        return jnp.ones(jnp.shape(speed))

    @property
    def terms(self) -> int:
        """The number of terms N."""
        return int(np.shape(self.g)[0])


def check_rheology(rheology) -> Rheology:
    """``rheology`` if it is a valid `ChassetThirion` or `Prony` (traced values pass unchecked).

    Parameters
    ----------
    rheology : Rheology

    Returns
    -------
    Rheology

    Raises
    ------
    ValueError
        Naming the field: G ≤ 0, n outside (0, 1), λ ≤ 0, g_k < 0, τ_k ≤ 0, g and τ of
        different lengths or empty, a non-finite value.
    TypeError
        For anything else than a Rheology.

    Example
    -------
    >>> check_rheology(Prony(np.array([-1.0]), np.array([1.0]), 1.0))
    Traceback (most recent call last):
    ...
    ValueError: Prony.g must be ≥ 0 [Pa] and finite, got [-1.]
    """
    if not isinstance(rheology, Rheology):
        raise TypeError(f"rheology must be a softridge ChassetThirion or Prony, got {type(rheology).__name__}")
    name = type(rheology).__name__
    if not all(is_concrete(x) for x in jax.tree_util.tree_leaves(rheology)):
        return rheology
    G = finite_number(f"{name}.G (static shear modulus, Pa)", rheology.G)
    if not G > 0.0:
        raise ValueError(f"{name}.G (static shear modulus) must be > 0 Pa, got {rheology.G!r}")
    if isinstance(rheology, ChassetThirion):
        validate_n(rheology.n)
        lam = finite_number("ChassetThirion.relaxation_time (λ, s)", rheology.relaxation_time)
        if not lam > 0.0:
            raise ValueError(f"ChassetThirion.relaxation_time (λ) must be > 0 s, got {rheology.relaxation_time!r}")
        return rheology
    g, tau = (np.asarray(v, dtype=float) for v in (rheology.g, rheology.tau))
    if g.ndim != 1 or g.shape != tau.shape or g.size == 0:
        raise ValueError(f"Prony.g and Prony.tau must be 1-D arrays of the same non-zero length, got shapes "
                         f"{g.shape} and {tau.shape}")
    if not np.all(np.isfinite(g) & (g >= 0.0)):
        raise ValueError(f"Prony.g must be ≥ 0 [Pa] and finite, got {g}")
    if not np.all(np.isfinite(tau) & (tau > 0.0)):
        raise ValueError(f"Prony.tau must be > 0 [s] and finite, got {tau}")
    return rheology


# --------------------------------------------------------------------------- measured data
@dataclasses.dataclass(frozen=True, eq=False)
class RheologyData:
    """G′(ω) and G″(ω) of one substrate, in SI units, in file order.

    Parameters
    ----------
    omega : ndarray (M,)
        Angular frequency [rad/s].
    storage, loss : ndarray (M,)
        G′ and G″ [Pa].
    synthetic : bool
        Computed from a model, not measured.
    notes : tuple of str
        The ``note`` lines.
    """

    omega: np.ndarray
    storage: np.ndarray
    loss: np.ndarray
    synthetic: bool = False
    notes: tuple = ()

    def __len__(self) -> int:
        return int(self.omega.size)


_COLUMN = re.compile(r"^(G''|G')\s*\[\s*(.*?)\s*\]$")


def _check_data(omega, storage, loss, where):
    """The data-row checks shared by files and arrays; ``where(i, column)`` names a place."""
    for i in range(omega.size):
        for col, v, ok, rule in (("frequency", omega[i], omega[i] > 0, "> 0"),
                                 ("G'", storage[i], storage[i] > 0, "> 0"),
                                 ("G''", loss[i], loss[i] >= 0, "≥ 0")):
            if not (math.isfinite(v) and ok):
                raise ValueError(f"{where(i, col)}: {col} must be finite and {rule}, got {v!r}")
    if omega.size < 2:
        raise ValueError(f"{where(None, None)}: at least two frequencies are needed, got {omega.size}")
    if np.unique(omega).size != omega.size:
        raise ValueError(f"{where(None, None)}: the frequencies must be distinct")


def make_rheology_data(omega, storage, loss, synthetic=False, notes=()) -> RheologyData:
    """A `RheologyData` from arrays in SI units (the checks of a file).

    Parameters
    ----------
    omega, storage, loss : array_like (M,)
        ω [rad/s] > 0, G′ [Pa] > 0, G″ [Pa] ≥ 0.
    synthetic : bool
    notes : sequence of str

    Returns
    -------
    RheologyData

    Raises
    ------
    ValueError
        Naming the argument and the index.
    """
    arrays = []
    for name, v in (("omega", omega), ("storage", storage), ("loss", loss)):
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a 1-D array of real numbers, got {v!r}") from None
        if a.ndim != 1:
            raise ValueError(f"{name} must be a 1-D array, got shape {a.shape}")
        arrays.append(a)
    if len({a.size for a in arrays}) != 1:
        raise ValueError(f"omega, storage, loss must have the same length, got {[a.size for a in arrays]}")
    names = {"frequency": "omega", "G'": "storage", "G''": "loss"}
    _check_data(*arrays, lambda i, col: "rheology data" if i is None else f"{names[col]}[{i}]")
    return RheologyData(*arrays, synthetic=bool(synthetic), notes=tuple(str(n) for n in notes))


def load_rheology_data(path) -> RheologyData:
    """Read a ``softridge rheology data v1`` CSV file (format in the module docstring).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    RheologyData

    Raises
    ------
    ValueError
        Naming the file, the line and (for data) the row and column.
    OSError
        When the file cannot be read.
    """
    source = os.fspath(path)
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{source}: not UTF-8 text ({exc})") from None
    lines = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines()) if ln.strip()]
    if not lines:
        raise ValueError(f"{source}: empty file; the first line must be {FORMAT_HEADER!r}")
    no, first = lines[0]
    if " ".join(first.lstrip("#").split()) != FORMAT_HEADER.lstrip("# ") or not first.startswith("#"):
        raise ValueError(f"{source}: line {no}: expected the format line {FORMAT_HEADER!r}, got {first!r}")
    synthetic, notes, seen, k = False, [], set(), 1
    while k < len(lines) and lines[k][1].startswith("#"):
        no, ln = lines[k]
        key, sep, value = (x.strip() for x in ln[1:].partition(":"))
        if not sep or key not in ("synthetic", "note"):
            raise ValueError(f"{source}: line {no}: metadata lines must read '# synthetic: true|false' or "
                             f"'# note: text', got {ln!r}")
        if key == "note":
            notes.append(value)
        else:
            if key in seen:
                raise ValueError(f"{source}: line {no}: metadata key 'synthetic' given twice")
            if value.lower() not in ("true", "false"):
                raise ValueError(f"{source}: line {no}: synthetic must be true or false, got {value!r}")
            synthetic = value.lower() == "true"
        seen.add(key)
        k += 1
    if k >= len(lines):
        raise ValueError(f"{source}: no column header after the metadata")
    no, header_line = lines[k]
    header = [h.strip() for h in next(csv.reader([header_line]))]
    freq = [i for i, h in enumerate(header) if h in FREQUENCY_COLUMNS]
    moduli = {}
    for i, h in enumerate(header):
        m = _COLUMN.match(h)
        if m:
            if m.group(2) not in PRESSURE_UNITS:
                raise ValueError(f"{source}: line {no}: column {h!r}: unit must be one of "
                                 f"{', '.join(PRESSURE_UNITS)}, got {m.group(2)!r}")
            if m.group(1) in moduli:
                raise ValueError(f"{source}: line {no}: column {m.group(1)} given twice")
            moduli[m.group(1)] = (i, PRESSURE_UNITS[m.group(2)])
        elif h not in FREQUENCY_COLUMNS:
            raise ValueError(f"{source}: line {no}: unknown column {h!r}; expected one of "
                             f"{', '.join(FREQUENCY_COLUMNS)}, \"G' [Pa]\", \"G'' [Pa]\" (Pa, kPa or MPa)")
    if len(freq) != 1 or set(moduli) != {"G'", "G''"}:
        raise ValueError(f"{source}: line {no}: the header needs one frequency column "
                         f"({' or '.join(FREQUENCY_COLUMNS)}) and the columns G' [unit] and G'' [unit], got {header}")
    rows, line_of = [], []
    for no, ln in lines[k + 1:]:
        if ln.startswith("#"):
            raise ValueError(f"{source}: line {no}: no '#' lines after the column header")
        cells = [c.strip() for c in next(csv.reader([ln]))]
        if len(cells) != len(header):
            raise ValueError(f"{source}: line {no} (data row {len(rows) + 1}): expected {len(header)} values, "
                             f"got {len(cells)}")
        try:
            values = [float(c) for c in cells]
        except ValueError:
            bad = next(c for c in cells if not _is_float(c))
            raise ValueError(f"{source}: line {no} (data row {len(rows) + 1}): not a number: {bad!r}") from None
        rows.append(values)
        line_of.append(no)
    if not rows:
        raise ValueError(f"{source}: no data rows after the column header")
    table = np.array(rows)
    omega = table[:, freq[0]] * FREQUENCY_COLUMNS[header[freq[0]]]
    storage = table[:, moduli["G'"][0]] * moduli["G'"][1]
    loss = table[:, moduli["G''"][0]] * moduli["G''"][1]

    def where(i, col):
        return source if i is None else f"{source}: line {line_of[i]} (data row {i + 1}), column {col}"

    _check_data(omega, storage, loss, where)
    return RheologyData(omega, storage, loss, synthetic, tuple(notes))


def _is_float(text) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def save_rheology_data(path, data: RheologyData) -> pathlib.Path:
    """Write ``data`` as a ``softridge rheology data v1`` file (ω [rad/s], G′ and G″ [Pa]).

    Parameters
    ----------
    path : str or Path
    data : RheologyData

    Returns
    -------
    Path
        ``load_rheology_data`` of it gives ``data`` back (17 significant digits).
    """
    path = pathlib.Path(path)
    lines = [FORMAT_HEADER, f"# synthetic: {'true' if data.synthetic else 'false'}"]
    lines += [f"# note: {n}" for n in data.notes]
    lines.append("omega [rad/s],G' [Pa],G'' [Pa]")
    lines += [f"{w!r},{a!r},{b!r}" for w, a, b in zip(map(float, data.omega), map(float, data.storage),
                                                        map(float, data.loss), strict=True)]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def synthetic_rheology_data(rheology: Rheology, omega, note=None) -> RheologyData:
    """G′(ω), G″(ω) of a model rheology as a data set (``synthetic: true``), no noise added.

    Parameters
    ----------
    rheology : Rheology
    omega : array_like (M,)
        [rad/s].
    note : str, optional
        Default: the model and its parameters.

    Returns
    -------
    RheologyData

    Example
    -------
    >>> d = synthetic_rheology_data(ChassetThirion(0.5, 1e-2, 1e3), np.logspace(-2, 2, 9))
    >>> d.synthetic, len(d)
    (True, 9)
    """
    check_rheology(rheology)
    omega = np.asarray(omega, dtype=float)
    if note is None:
        fields = ", ".join(f"{f.name} = {np.round(np.asarray(getattr(rheology, f.name)), 12).tolist()}"
                           for f in dataclasses.fields(rheology))
        note = f"{type(rheology).__name__}({fields}) — computed by softridge, not measured"
    return make_rheology_data(omega, np.asarray(rheology.storage(omega)), np.asarray(rheology.loss(omega)),
                              synthetic=True, notes=(note,))


# --------------------------------------------------------------------------- the Prony fit
@dataclasses.dataclass(frozen=True, eq=False)
class PronyFit:
    """A non-negative Prony series fitted to G′(ω), G″(ω), and how the number of terms was chosen.

    Parameters
    ----------
    rheology : Prony
        The fit (terms with g_k = 0 dropped).
    rms : float
        Its RMS relative misfit of G*: √(mean |G*_fit − G*_data|²/|G*_data|²).
    max_relative_error : float
        The largest |G*_fit − G*_data|/|G*_data| over the data.
    grid_terms : int
        The number of log-spaced τ of the chosen grid (≥ the terms kept).
    criterion : str
        How the grid was chosen.
    scan : tuple of (int, float)
        (grid terms, RMS misfit) of every grid tried.
    data : RheologyData
    """

    rheology: Prony
    rms: float
    max_relative_error: float
    grid_terms: int
    criterion: str
    scan: tuple
    data: RheologyData = dataclasses.field(repr=False)


def _nnls_fit(omega, storage, loss, tau):
    """NNLS of [G, g_k] ≥ 0 to G′, G″ weighted by 1/|G*|: (G, g, rms, max)."""
    from scipy.optimize import nnls

    wt = omega[:, None] * tau[None, :]
    scale = np.hypot(storage, loss)[:, None]
    A = np.vstack([np.hstack([np.ones((omega.size, 1)), wt**2 / (1 + wt**2)]) / scale,
                   np.hstack([np.zeros((omega.size, 1)), wt / (1 + wt**2)]) / scale])
    y = np.concatenate([storage / scale[:, 0], loss / scale[:, 0]])
    x, _ = nnls(A, y, maxiter=50 * A.shape[1])
    r = (A @ x - y).reshape(2, -1)
    err = np.hypot(r[0], r[1])
    return x[0], x[1:], float(np.sqrt(np.mean(err**2))), float(np.max(err))


def fit_prony(data, *, terms=None, rtol=FIT_RTOL, max_terms=FIT_MAX_TERMS) -> PronyFit:
    """Fit G* = G + Σ_k g_k iωτ_k/(1 + iωτ_k), G, g_k ≥ 0, to measured G′, G″ (`scipy.optimize.nnls`).

    The τ_k are log-spaced over [10^{−FIT_MARGIN}/ω_max, 10^{FIT_MARGIN}/ω_min]; the
    residuals are relative, (G*_fit − G*_data)/|G*_data| for G′ and G″ at every ω.
    Criterion for the number of terms: the fewest grid points N = 1 … ``max_terms`` whose
    RMS relative misfit is ≤ ``rtol`` (default 1 %, about a rheometer's precision); if no
    N reaches it, the N with the smallest misfit. NNLS leaves some g_k = 0: they are
    dropped, so the series may have fewer terms than its grid.

    Parameters
    ----------
    data : RheologyData, or str/Path of a rheology CSV file
    terms : int, optional
        A fixed grid size instead of the criterion.
    rtol : float
        The misfit asked of the criterion (> 0).
    max_terms : int
        The largest grid tried (≥ 1).

    Returns
    -------
    PronyFit

    Raises
    ------
    ValueError
        Naming ``terms``, ``rtol`` or ``max_terms`` when out of range; or from reading
        the file.

    Example
    -------
    >>> d = synthetic_rheology_data(ChassetThirion(0.5, 1e-2, 1e3), np.logspace(-1, 3, 21))
    >>> fit = fit_prony(d)
    >>> fit.rms <= FIT_RTOL
    True
    """
    if not isinstance(data, RheologyData):
        data = load_rheology_data(data)
    if terms is not None and (isinstance(terms, bool) or not isinstance(terms, int) or terms < 1):
        raise ValueError(f"terms must be an integer ≥ 1, got {terms!r}")
    if isinstance(max_terms, bool) or not isinstance(max_terms, int) or max_terms < 1:
        raise ValueError(f"max_terms must be an integer ≥ 1, got {max_terms!r}")
    rtol = finite_number("rtol", rtol)
    if not rtol > 0.0:
        raise ValueError(f"rtol must be > 0, got {rtol!r}")
    omega, storage, loss = data.omega, data.storage, data.loss
    lo = math.log10(1.0 / omega.max()) - FIT_MARGIN
    hi = math.log10(1.0 / omega.min()) + FIT_MARGIN

    def grid(N):
        return np.logspace(lo, hi, N) if N > 1 else np.array([10 ** (0.5 * (lo + hi))])

    candidates = [terms] if terms is not None else range(1, max_terms + 1)
    scan, fits = [], {}
    for N in candidates:
        fits[N] = (grid(N),) + _nnls_fit(omega, storage, loss, grid(N))
        scan.append((N, fits[N][3]))
        if terms is None and fits[N][3] <= rtol:
            break
    if terms is not None:
        chosen, criterion = terms, f"fixed grid of {terms} terms"
    elif scan[-1][1] <= rtol:
        chosen, criterion = scan[-1][0], f"fewest log-spaced terms with RMS relative misfit ≤ {rtol:g}"
    else:
        chosen = min(scan, key=lambda t: t[1])[0]
        criterion = f"no grid up to {max_terms} terms reached RMS ≤ {rtol:g}: the smallest misfit"
    tau, G, g, rms, mx = fits[chosen]
    keep = g > 0.0
    if not keep.any():
        keep[:] = True
    return PronyFit(Prony(jnp.asarray(g[keep]), jnp.asarray(tau[keep]), float(G)), rms, mx, int(chosen), criterion,
                    tuple(scan), data)


def from_measurements(data, **fit_options) -> Prony:
    """The Prony rheology of measured G′(ω), G″(ω): `fit_prony`'s series.

    Parameters
    ----------
    data : RheologyData, or str/Path of a ``softridge rheology data v1`` CSV file
    **fit_options
        ``terms``, ``rtol``, ``max_terms`` of `fit_prony`.

    Returns
    -------
    Prony

    Raises
    ------
    ValueError
        From reading the file or the fit options.

    Example
    -------
    >>> p = from_measurements("pdms.csv")        # doctest: +SKIP
    """
    fit = fit_prony(data, **fit_options)
    if fit.rms > 10 * fit_options.get("rtol", FIT_RTOL):
        import warnings

        warnings.warn(f"the Prony fit misfits the data by {fit.rms:.2g} RMS (relative)", stacklevel=2)
    return fit.rheology
