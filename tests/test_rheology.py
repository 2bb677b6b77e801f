"""Rheologies (Chasset–Thirion, Prony), the rheology CSV format, the NNLS Prony fit, the Prony
kernel and the linear theory for any G*(ω)."""

import math

import jax.numpy as jnp
import numpy as np
import pytest

from softridge import linear
from softridge.kernel import PowerLaw, PronyKernel
from softridge.rheology import (
    FIT_RTOL,
    ChassetThirion,
    Prony,
    check_rheology,
    fit_prony,
    from_measurements,
    load_rheology_data,
    make_rheology_data,
    save_rheology_data,
    synthetic_rheology_data,
)

PDMS = ChassetThirion(0.55, 1e-2, 1e3)  # the documented model of the example


def test_moduli_of_both_rheologies():
    ct = ChassetThirion(0.5, 1.0, 1000.0)
    assert complex(ct.modulus(1.0)) == pytest.approx(1000.0 * (1 + math.cos(math.pi / 4) + 1j * math.sin(math.pi / 4)))
    p = Prony(jnp.array([1000.0]), jnp.array([1.0]), 1000.0)
    assert float(p.storage(1.0)) == pytest.approx(1500.0) and float(p.loss(1.0)) == pytest.approx(500.0)
    assert float(p.loss_tangent(1.0)) == pytest.approx(1 / 3)
    assert float(p.relaxation(2.0)) == pytest.approx(1000.0 * math.exp(-2.0))


def test_chasset_thirion_as_a_prony_series():
    ct = ChassetThirion(0.5, 1.0, 1.0)
    p = ct.to_prony(1e-6, 1e6)
    t = np.logspace(-3, 1, 5)
    # measured: ≤ 2.0e-8 (the trapezoid rule of kernel.ExpSum; the lumped slow tail near τ_max)
    assert np.allclose(np.asarray(p.relaxation(t) / ct.relaxation(t)), 1.0, rtol=1e-7, atol=0)
    w = np.logspace(-3, 0, 4)
    assert np.allclose(np.asarray(p.modulus(w) / ct.modulus(w)), 1.0, rtol=1e-3)


def test_check_rheology_names_the_field():
    with pytest.raises(ValueError, match="Prony.tau"):
        check_rheology(Prony(np.array([1.0]), np.array([0.0]), 1.0))
    with pytest.raises(ValueError, match="same non-zero length"):
        check_rheology(Prony(np.array([1.0, 2.0]), np.array([1.0]), 1.0))
    with pytest.raises(ValueError, match="G"):
        check_rheology(ChassetThirion(0.5, 1.0, -1.0))
    with pytest.raises(ValueError, match="n must lie"):
        check_rheology(ChassetThirion(1.5, 1.0, 1.0))
    with pytest.raises(TypeError):
        check_rheology(0.5)


def test_csv_round_trip_and_units(tmp_path):
    d = synthetic_rheology_data(PDMS, np.logspace(-1, 3, 9))
    path = save_rheology_data(tmp_path / "r.csv", d)
    back = load_rheology_data(path)
    assert back.synthetic and np.array_equal(back.omega, d.omega) and np.array_equal(back.loss, d.loss)
    f = tmp_path / "hz.csv"
    f.write_text("# softridge rheology data v1\n# note: units\nf [Hz],G'' [kPa],G' [kPa]\n1,0.5,2\n2,0.6,2.1\n")
    r = load_rheology_data(f)
    assert r.omega[0] == pytest.approx(2 * math.pi) and r.storage[0] == 2000.0 and r.loss[1] == 600.0


@pytest.mark.parametrize("text, match", [
    ("omega [rad/s],G' [Pa],G'' [Pa]\n1,1,1\n", "line 1: expected the format line"),
    ("# softridge rheology data v1\nomega [rad/s],G' [psi],G'' [Pa]\n1,1,1\n2,1,1\n", "unit must be one of"),
    ("# softridge rheology data v1\nomega [rad/s],G' [Pa],G'' [Pa]\n1,1,1\n2,1,-1\n",
     r"line 4 \(data row 2\), column G'': G'' must be finite and ≥ 0"),
    ("# softridge rheology data v1\nomega [rad/s],G' [Pa],G'' [Pa]\n1,1,x\n", r"line 3 \(data row 1\): not a number"),
    ("# softridge rheology data v1\n# colour: red\nomega [rad/s],G' [Pa],G'' [Pa]\n1,1,1\n", "line 2: metadata"),
    ("# softridge rheology data v1\nomega [rad/s],G' [Pa]\n1,1\n", "needs one frequency column"),
    ("# softridge rheology data v1\nomega [rad/s],G' [Pa],G'' [Pa]\n1,1,1\n", "at least two frequencies"),
])
def test_malformed_files_name_the_place(tmp_path, text, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match=match) as err:
        load_rheology_data(f)
    assert str(f) in str(err.value)


def test_prony_fit_criterion_and_accuracy(tmp_path):
    d = synthetic_rheology_data(PDMS, np.logspace(-1, 3, 25))
    fit = fit_prony(d)
    # the fewest grid terms reaching the criterion: measured 7 terms, RMS 9.2e-3, max 3.0e-2
    assert fit.rms <= FIT_RTOL and fit.scan[-2][1] > FIT_RTOL and fit.grid_terms == len(fit.scan)
    assert fit.max_relative_error < 0.05
    Gs = np.asarray(fit.rheology.modulus(d.omega))
    assert np.sqrt(np.mean(np.abs(Gs - (d.storage + 1j * d.loss)) ** 2 / (d.storage**2 + d.loss**2))) == \
        pytest.approx(fit.rms, rel=1e-6)
    # a Prony series on the fit's own grid is recovered to round-off
    exact = Prony(fit.rheology.g, fit.rheology.tau, fit.rheology.G)
    again = fit_prony(synthetic_rheology_data(exact, d.omega), terms=fit.grid_terms)
    assert again.rms < 1e-10
    path = save_rheology_data(tmp_path / "pdms.csv", d)
    assert from_measurements(path).terms == fit.rheology.terms
    with pytest.raises(ValueError, match="terms"):
        fit_prony(d, terms=0)
    with pytest.raises(ValueError, match="rtol"):
        fit_prony(d, rtol=-1.0)
    with pytest.raises(ValueError, match=r"loss\[1\]"):
        make_rheology_data([1.0, 2.0], [1.0, 1.0], [1.0, -1.0])


def test_prony_kernel_against_the_power_law_and_its_batch():
    n = 0.4
    k = ChassetThirion(n, 1.0, 1.0).to_prony(1e-9, 1e7).line_kernel(1.0)  # ≈ ξ^{−n}/Γ(1−n), ξ in units of H
    rng = np.random.default_rng(0)
    x = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0, 1, 40)]))[None]
    c = np.diff(np.sin(3 * x))[:, None, :, None]  # increments of smooth fields ending where they start
    b = np.diff(np.cos(2 * x))[:, None, :, None]
    ref = float(PowerLaw(n).line_integrals(x, c, b, span=1e6)[0, 0]) / math.gamma(1 - n)
    got = float(k.line_integrals(x, c, b)[0, 0])
    assert got == pytest.approx(ref, rel=1e-5)  # measured 1.7e-6: ψ₁ saturates below τ_min
    kb = PronyKernel(k.weights, np.stack([k.rates, 2 * k.rates]))
    both = np.asarray(kb.line_integrals(x, c, b))[0, 0]
    assert both[0] == pytest.approx(got, rel=1e-13)
    assert both[1] == pytest.approx(float(PronyKernel(k.weights, 2 * k.rates).line_integrals(x, c, b)[0, 0]), rel=1e-13)
    # the tip law of a power-law-like spectrum is the power law's
    assert float(k.above(1.0, 1e-2)) == pytest.approx(float(PowerLaw(n).above(1.0, 1e-2)), rel=1e-3)  # 2.1e-4


@pytest.mark.parametrize("n", [0.25, 0.5, 0.9])
def test_linear_theory_for_any_modulus_reproduces_beta_hat(n):
    ct = ChassetThirion(n, 1.0, 1.0)
    for s in (1e-3, 1.0, 100.0):
        speed = np.array([1e-2, 1.0, 10.0])
        got = np.asarray(linear.dissipation_hat(s, 1.0, speed, ct.loss_ratio))
        ref = np.asarray(linear.beta_hat(s, n, 1.0)) * (speed / s) ** n
        assert np.allclose(got, ref, rtol=1e-12, atol=0)  # measured ≤ 3e-14
    with pytest.raises(ValueError, match="speed"):
        linear.dissipation_hat(1.0, 1.0, -1.0, ct.loss_ratio)
