"""Every example of examples/ runs in quick mode, writes its figure and numbers, opens as a
notebook, and its key numbers are those of the physics (not numbers copied from a run).

The examples are computed once per session, as notebooks (conftest.py's `example_notebook`,
whose kernels share a sweep cache as `softridge figures` does): the figure and numbers
checked here are what the notebook's state saves through `figures.save`, the last step of
each example's `main`. The runner and the command line (`figures.run_figures`,
`figures.cli`) run `main` itself for one figure.
"""

import json
import math
import re

import jupytext
import numpy as np
import pytest

from softridge import figures, linear

FIGURES = figures.registry()
BETA_DEFAULT_S1_120_N025 = 0.1394107718027856  # β(s = 1, 120°, n = 0.25), default resolution (test_regression)
EXAMPLES = dict(FIGURES) | dict(figures.user_examples())


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("figure_cache")


@pytest.fixture(scope="module")
def run(example_notebook):
    """run(name) → (output folder, key numbers) of the example in quick mode, as its notebook saved them."""

    def _run(name):
        ran = example_notebook(name)
        assert ran.saved is not None, f"{name}: the notebook left no `numbers` and figure to save"
        return ran.out, ran.saved

    return _run


def _leaves(value):
    if isinstance(value, dict):
        for v in value.values():
            yield from _leaves(v)
    elif isinstance(value, list):
        for v in value:
            yield from _leaves(v)
    else:
        yield value


def test_every_paper_figure_has_a_script():
    assert tuple(FIGURES) == figures.PAPER_FIGURES
    assert len({p.name for p in FIGURES.values()}) == len(FIGURES)  # one script per figure


# The \label{fig:…} of the paper's computed figures, in order, copied from
# shared/paper/wetting_ridge_dissipation.tex (md5 7b6ec662f939cb94c861adefb6bdc537; fig:sketch
# is a drawing): kept here so that the registry is compared with the paper on a clean clone too,
# where the paper's source is not beside the checkout.
PAPER_LABELS = ("beta_lec_exp", "schematic", "profiles", "hr", "dissipation", "dissipation2", "asymptotics",
                "beta_lec_n", "beta_min", "beta_lec", "hr_gent", "beta_gent")


def test_registry_matches_the_papers_labels():
    assert figures.PAPER_FIGURES == PAPER_LABELS
    assert tuple(FIGURES) == PAPER_LABELS  # every label has its script, found in the examples folder


def test_pinned_labels_are_the_papers():
    """Where the paper's source is beside this checkout, PAPER_LABELS is what it declares."""
    tex = (figures.examples_dir().parent / ".." / "shared" / "paper" / "wetting_ridge_dissipation.tex").resolve()
    if not tex.is_file():
        pytest.skip(f"the paper's source is not beside this checkout ({tex}); PAPER_LABELS is checked without it")
    labels = re.findall(r"\\label\{fig:(\w+)\}", tex.read_text())
    assert tuple(x for x in labels if x != "sketch") == PAPER_LABELS
    # one label per figure, the sketch first: the printed numbers figures.figure_number gives
    assert labels[0] == "sketch" and len(labels) == tex.read_text().count("\\begin{figure")
    assert [figures.figure_number(x) for x in PAPER_LABELS] == list(range(2, 2 + len(PAPER_LABELS)))


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_example_is_a_percent_notebook(name):
    path = EXAMPLES[name]
    nb = jupytext.read(path)
    assert nb.metadata["jupytext"]["text_representation"]["format_name"] == "percent"
    code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
    markdown = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    assert sum(c.cell_type == "code" for c in nb.cells) >= 2 and markdown.startswith("# ")
    assert "def main(" in code and "softridge.enable_x64()" in code and '__name__ == "__main__"' in code
    assert re.search(r"eq\. \(?\w+", markdown), "markdown cells should cite the paper's equations"
    if name in FIGURES:  # cited as the paper prints it, its label beside it for `softridge figures --only`
        assert markdown.startswith(f"# Fig. {figures.figure_number(name)} (`{name}`) — ")


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_example_writes_png_pdf_json(run, name):
    out, numbers = run(name)
    png, pdf, js = (out / f"{name}.{ext}" for ext in ("png", "pdf", "json"))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size < 300_000
    assert pdf.read_bytes()[:5] == b"%PDF-"
    saved = json.loads(js.read_text())
    assert set(saved) == set(numbers)
    values = [v for v in _leaves({k: v for k, v in saved.items() if k != "files"}) if not isinstance(v, str)]
    allowed_none = {"fitting"}  # fit_beta reports no standard error for parameters it did not fit
    assert name in allowed_none or None not in values, f"{name}: a NaN/inf number in its JSON"
    assert all(math.isfinite(v) for v in values if isinstance(v, float))


# ---------------------------------------------------------------------------- physics of each figure
def test_schematic_tip_obeys_neumann(run):
    _, r = run("schematic")
    assert r["tip_angle"] == pytest.approx(r["theta_s"], abs=0.02)  # measured: 0.0039°
    # the largest displacement is the contact line's (measured: equal to the last bit)
    assert 0.0 < r["ridge_height"] < 1.0 and r["max_displacement"] == pytest.approx(r["ridge_height"], rel=1e-9)


def test_beta_lec_exp_linear_theory(run, tmp_path):
    _, r = run("beta_lec_exp")
    assert r["beta_linear_positive"] and r["data_points"] == 0
    assert r["beta_linear_thick_over_inf"] == pytest.approx(1.0, abs=5e-4)  # β̂ → β̂_∞ for thick layers (−1.1e-4)
    assert 1e-3 < r["GH_over_gamma_s_at_min"] < 1.0 and r["beta_linear_min"] < r["beta_hat_inf"]
    data = figures.examples_dir() / "data" / "synthetic_beta_gent.csv"
    with_data = figures.load_example("beta_lec_exp").main(out=tmp_path, quick=True, cache_dir=tmp_path / "c", data=data)
    assert with_data["data_points"] == 10 and with_data["n"] == pytest.approx(0.3)  # n from the file's header


def test_profiles_collapse_for_thin_layers(run):
    _, r = run("profiles")
    assert np.all(np.diff(r["ridge_height"]) > 0)
    assert r["collapse_thin"] < 0.1 * r["collapse_thick"]  # measured: 0.038


def test_hr_thin_layer_exponent_and_linear_limit(run):
    _, r = run("hr")
    # quick mode: the slope over the last two s (1e2, 1e3), where linear theory's (eq.
    # lin_ridgeheight) is 0.271 on its way to 1/4; measured: 0.2709 (179.4°), 0.2697 (120°)
    s_pair = np.array(figures.S_QUICK[-2:])
    h_lin = np.asarray(linear.ridge_height(s_pair, 1.0))
    lin_slope = float(np.log(h_lin[1] / h_lin[0]) / np.log(s_pair[1] / s_pair[0]))
    for theta, slope in r["thin_slope"].items():
        assert slope == pytest.approx(lin_slope, abs=5e-3), theta
    assert np.allclose(r["thick_over_guide"], 1.0, atol=0.02)  # the x ln x law of thick layers (measured: ≤ 0.010)
    i = r["theta_s"].index(179.4)
    # small deformation = linear (measured: ≤ 5.8e-4)
    assert np.allclose(np.array(r["over_linear_theory"])[:, i], 1.0, atol=2e-3)


def test_dissipation_elastic_power_is_odd(run):
    _, r = run("dissipation")
    assert r["n=0"]["even_fraction"] < 0.01  # all stored energy is released again (measured: 0.0037)
    assert r["n=0.25"]["even_fraction"] > 10 * r["n=0"]["even_fraction"]
    assert r["n=0"]["stored_ahead"] > 0.0 and r["n=0.25"]["stored_ahead"] > 0.0


def test_dissipation2_tip_and_skew(run):
    _, r = run("dissipation2")
    assert 0.85 < r["tip_ratio_median"] < 1.15  # eq. epsilonasymptotic without fitted parameters (measured: 0.932)
    assert r["epsilon_centroid_X"] < 0.0  # skewed to where the contact line has passed
    assert r["stored_energy_rate_even_fraction"] > 0.05  # D𝒲/Dt is not left-right antisymmetric


def test_asymptotics_exponent(run):
    _, r = run("asymptotics")
    # measured: exponent −1.309 (−1.25), −1.520 (−1.5); median ratio 0.734, 0.786 (quick mesh:
    # the ridge approaches the fold-map law from below)
    for n in (0.25, 0.5):
        tip = r[f"n={n:g}"]
        assert tip["exponent"] == pytest.approx(tip["expected_exponent"], abs=0.12)
        assert 0.65 < tip["ratio_median_fit_range"] < 0.95
    # panel (b), polar cell means: the profile approaches eq. (34) as R falls (measured RMS
    # deviation 0.147, 0.093, 0.065 at R = 1e-2, 3e-3, 1e-3; point values: 0.252, 0.218, 0.174)
    rms = np.array(r["angular"]["rms_deviation"])
    assert np.all(np.diff(rms) < 0.0) and rms[-1] < 0.1


def test_beta_lec_n_matches_linear_theory_at_179_4(run):
    _, r = run("beta_lec_n")
    small = r["theta_s"]["179.4"]  # measured: within 0.0065 of 1 (both checks)
    assert np.allclose(small["beta_over_beta_hat_inf"][0], 1.0, atol=0.02)  # β → β̂_∞ for thick layers
    assert np.allclose(small["beta_over_linear"], 1.0, atol=0.02)  # the whole curve: a validation
    sharp = r["theta_s"]["120"]
    assert np.all(np.array(sharp["beta_over_beta_hat_inf"][0]) > 1.05)  # β_∞ departs from β̂_∞


def test_beta_min_deepens_for_sharp_ridges(run):
    _, r = run("beta_min")
    inf = np.array(r["beta_inf_over_beta_hat_inf"])
    i, j = r["theta_inf"].index(179.4), r["theta_inf"].index(120.0)
    assert np.allclose(inf[i], 1.0, atol=0.02) and np.all(inf[j] > 1.05) and np.all(np.diff(inf[j]) > 0)
    ratio = np.array(r["beta_min_over_linear_same_grid"])
    assert np.allclose(ratio[r["theta_min"].index(179.4)], 1.0, atol=0.015)  # measured: ≤ 0.0053
    assert np.all(ratio[r["theta_min"].index(120.0)] < 0.9)  # measured: 0.81, 0.69


def test_beta_lec_large_deformation_lowers_the_minimum(run):
    _, r = run("beta_lec")
    assert r["minimum_large_deformation"]["min"] < r["minimum_linear"]["min"] < 1.0


def test_hr_gent_saturates(run):
    _, r = run("hr_gent")
    for im, g in r["gent"].items():
        # the 1/4 law breaks down (measured: 0.102 against 0.264)
        assert g["thin_slope"] < r["thin_slope_neo_hookean"] - 0.1, im
        nh = r["neo_hookean"][r["s_neo_hookean"].index(r["s_gent"][1])]
        assert g["at_profile_s"] < nh


def test_beta_gent_vanishes_for_thin_layers(run):
    _, r = run("beta_gent")
    assert r["thin_slope_neo_hookean"] > 0.05  # Neo-Hookean: past its minimum, β rises again (measured: 0.133)
    for im, g in r["gent"].items():
        # eq. gent_beta_scaling bounds the fall (measured: −0.387 against −0.75 in quick mode)
        assert r["expected_slope"] - 0.05 < g["thin_slope"] < -0.2, im


def test_getting_started(run):
    _, r = run("getting_started")
    assert r["tip_angle"] == pytest.approx(120.0, abs=0.02)  # measured: 0.0039°
    assert 0.0 < r["beta_error"] < 0.05 * r["beta"]  # measured: 0.013
    # large deformation raises β above linear theory (measured: 1.096), and the quick value
    # meets the default resolution's (tests/test_regression.py) within its error estimate
    # (measured: 1.0e-3 against 1.8e-3)
    assert r["beta"] > 1.05 * r["beta_linear"]
    assert abs(r["beta"] - BETA_DEFAULT_S1_120_N025) <= r["beta_error"]


def test_gradients_agree_with_finite_differences(run):
    _, r = run("gradients")
    # measured: ≤ 1.4e-8 (∂β/∂s)
    assert all(v < 5e-8 for v in r["best_relative_difference"].values()), r["best_relative_difference"]


def test_fitting_recovers_the_synthetic_exponent(run):
    _, r = run("fitting")
    assert r["synthetic"] and r["converged"] and r["fitted"] == ["n"]
    # measured: 0.29655 ± 0.00208 (1.7 σ from the truth)
    assert r["n"] == pytest.approx(float(r["true"]["n"]), abs=0.01)
    assert abs(r["n"] - float(r["true"]["n"])) <= 3.0 * r["n_err"]


# ---------------------------------------------------------------------------- the runner and its command line
def test_run_figures_writes_summary_and_reuses_cache(tmp_path, cache):
    summary = figures.run_figures(tmp_path, quick=True, only=["beta_lec_exp"], cache_dir=cache)
    saved = json.loads((tmp_path / "figures.json").read_text())
    assert saved == summary and saved["quick"] is True and saved["failed"] == []
    assert saved["workers"] == 1  # one figure: this process, whatever the cores
    row = saved["figures"][0]
    assert row["name"] == "beta_lec_exp" and row["status"] == "ok" and row["seconds"] > 0
    assert {f"beta_lec_exp/beta_lec_exp.{e}" for e in ("png", "pdf", "json")} <= set(row["files"])
    assert row["numbers"]["beta_linear_positive"] is True
    assert figures.main(["--out", str(tmp_path), "--quick", "--only", "beta_lec_exp", "--cache-dir", str(cache)]) == 0


def test_run_figures_records_a_failing_figure(tmp_path, monkeypatch):
    class Broken:
        @staticmethod
        def main(**kwargs):
            raise RuntimeError("broken on purpose")

    monkeypatch.setattr(figures, "load_example", lambda name: Broken)
    summary = figures.run_figures(tmp_path, quick=True, only=["schematic", "hr"], workers=1)  # the patch is here
    assert summary["failed"] == ["schematic", "hr"]
    assert "broken on purpose" in summary["figures"][0]["error"]
    assert figures.main(["--out", str(tmp_path), "--quick", "--only", "hr"]) == 1


def test_figures_side_by_side_give_the_numbers_of_one_process(tmp_path, worker_compilation_cache):
    """Two figures on two spawned processes (their sweeps in the figure's process): the same
    rows and numbers as in this process, each from its own empty cache of solves."""
    only = ["beta_lec_exp", "schematic"]
    two = figures.run_figures(tmp_path / "two", quick=True, only=only, cache_dir=tmp_path / "c2", workers=2)
    one = figures.run_figures(tmp_path / "one", quick=True, only=only, cache_dir=tmp_path / "c1", workers=1)
    assert (two["workers"], one["workers"]) == (2, 1) and two["failed"] == one["failed"] == []
    assert [r["name"] for r in two["figures"]] == only  # the paper's order, whichever finished first
    for a, b in zip(two["figures"], one["figures"], strict=True):
        numbers = [{k: v for k, v in r["numbers"].items() if k != "files"} for r in (a, b)]  # paths differ
        assert numbers[0] and numbers[0] == numbers[1] and a["files"] == b["files"]
    assert two["wall_seconds"] > 0 and json.loads((tmp_path / "two" / "figures.json").read_text()) == two
    with pytest.raises(ValueError, match=r"^workers must be an integer ≥ 1 or None \(one per CPU core\), got 0$"):
        figures.run_figures(tmp_path, quick=True, only=only, workers=0)


def test_a_figure_whose_process_dies_is_a_failed_row(tmp_path, monkeypatch):
    """A process killed under a figure fails the figures it had not finished, with the cause;
    the run still writes its summary."""
    examples = tmp_path / "examples"
    examples.mkdir()
    (examples / "dies.py").write_text('FIGURE = "schematic"\n\n\ndef main(**kwargs):\n    import os\n\n'
                                      '    os._exit(3)\n')
    (examples / "lives.py").write_text('FIGURE = "beta_lec_exp"\n\n\ndef main(**kwargs):\n    return {"x": 1}\n')
    monkeypatch.setenv(figures.EXAMPLES_ENV, str(examples))
    summary = figures.run_figures(tmp_path / "out", quick=True, only=["beta_lec_exp", "schematic"], workers=2)
    row = {r["name"]: r for r in summary["figures"]}["schematic"]
    assert "schematic" in summary["failed"] and row["seconds"] is None
    assert row["error"].startswith("its worker process died (")
    assert json.loads((tmp_path / "out" / "figures.json").read_text())["failed"] == summary["failed"]


def test_runner_errors_are_clear(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match=r"^unknown figure\(s\) \['no_such_figure'\]; "
                                         r"choose from \['beta_lec_exp', 'schematic', "):
        figures.run_figures(tmp_path, only=["no_such_figure"])
    monkeypatch.setenv(figures.EXAMPLES_ENV, str(tmp_path))
    missing = (rf"^softridge figures: no example scripts declaring FIGURE = '<label>' in {re.escape(str(tmp_path))}\. "
               r"They are not installed with the package")
    with pytest.raises(FileNotFoundError, match=missing):
        figures.run_figures(tmp_path, quick=True)


def test_quick_default_and_example_command_line(tmp_path, monkeypatch, cache):
    monkeypatch.setenv(figures.QUICK_ENV, "1")
    assert figures.quick_default()
    monkeypatch.setenv(figures.QUICK_ENV, "0")
    assert not figures.quick_default()
    module = figures.load_example("beta_lec_exp")
    numbers = figures.cli(module.main, ["--out", str(tmp_path), "--quick", "--n", "0.5", "--theta-s", "150",
                                        "--cache-dir", str(cache)])
    assert numbers["n"] == 0.5 and numbers["theta_s"] == 150.0 and (tmp_path / "beta_lec_exp.png").is_file()


def test_a_process_that_drives_notebooks_is_not_one():
    """nbclient (as here) imports ipykernel; only a kernel's shell makes an example show
    instead of parse its command line (tests/test_notebooks.py runs them in real kernels)."""
    import ipykernel  # noqa: F401

    assert not figures.in_notebook()
