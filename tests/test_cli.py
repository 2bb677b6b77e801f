"""The command line end to end: every subcommand's exit codes (0 success, 2 bad input before any
compute, 3 the solver refused), the JSON keys of ``--json``, and ``--help``."""

import importlib
import json
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import softridge
from softridge.cli import main
from softridge.errors import SolverError

SUBCOMMANDS = ("ridge", "beta", "linear", "fit", "sweep", "figures")
fit_module = importlib.import_module("softridge.fit")


def _json_line(text: str) -> dict:
    return json.loads(text.strip().splitlines()[-1])


# --------------------------------------------------------------------------- help


@pytest.mark.parametrize("command", [None, *SUBCOMMANDS])
def test_help_exits_0(command, capsys):
    with pytest.raises(SystemExit) as info:
        main(([command] if command else []) + ["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: softridge{' ' + command if command else ''}")
    if command is None:
        assert all(c in out for c in SUBCOMMANDS)


def test_the_installed_command_and_the_module_run():
    exe = shutil.which("softridge", path=str(Path(sys.executable).parent))
    cmd = [exe] if exe else [sys.executable, "-m", "softridge.cli"]  # the console script where installed
    proc = subprocess.run(cmd + ["--help"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stdout.startswith("usage: softridge") and not proc.stderr
    proc = subprocess.run([sys.executable, "-m", "softridge.cli"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "required: command" in proc.stderr and "Traceback" not in proc.stderr


# --------------------------------------------------------------------------- success and the JSON line


def test_linear_json(capsys):
    assert main(["linear", "--s", "0.5", "--n", "0.25", "--theta", "120", "--json"]) == 0
    data = _json_line(capsys.readouterr().out)
    assert set(data) == {"s", "theta_s_deg", "n", "gamma_ratio", "beta_hat", "beta_hat_inf", "ridge_height"}
    g = data["gamma_ratio"]
    assert g == pytest.approx(1.0, rel=1e-15)  # θ_S = 120°
    assert data["beta_hat"] == float(softridge.linear.beta_hat(0.5, 0.25, g))
    assert data["ridge_height"] == float(softridge.linear.ridge_height(0.5, g))


def test_beta_json_matches_the_api(solve, capsys):
    assert main(["beta", "--s", "1", "--theta", "120", "--n", "0.25", "0.5", "--resolution", "coarse", "--json"]) == 0
    data = _json_line(capsys.readouterr().out)
    assert {"beta", "beta_linear", "beta_hat_inf", "error_estimate", "wall_time_s", "ridge_height"} <= set(data)
    res = softridge.beta(1.0, 120.0, [0.25, 0.5], solution=solve(1.0, 120.0))
    np.testing.assert_allclose(data["beta"], res.beta, rtol=1e-10)
    np.testing.assert_allclose(data["beta_linear"], res.beta_linear, rtol=1e-14)
    assert data["ridge_height"] == pytest.approx(solve(1.0, 120.0).ridge_height, rel=1e-12)


_TOML = 's = [1.0]\ntheta_s = [120.0]\noutputs = ["ridge_height", "tip_angle"]\nresolution = "coarse"\nworkers = 1\n'
SWEEP_KEYS = {"model", "resolution", "sampling", "softridge_version", "scenes", "solved", "from_cache", "warm_starts",
              "failed", "workers", "wall_time_s", "out", "failures"}


def test_sweep_json_and_rerun_from_the_cache(solve, tmp_path, capsys):
    cfg = tmp_path / "one.toml"
    cfg.write_text(_TOML + 'out = "res/one.nc"\n')
    assert main(["sweep", str(cfg), "--quiet", "--json"]) == 0
    data = _json_line(capsys.readouterr().out)
    assert set(data) == SWEEP_KEYS
    assert (data["scenes"], data["solved"], data["from_cache"], data["failed"]) == (1, 1, 0, 0)
    assert data["out"] == str(tmp_path / "res" / "one.nc") and data["failures"] == []
    ds = softridge.load_sweep(data["out"])
    assert ds.ridge_height.item() == pytest.approx(solve(1.0, 120.0).ridge_height, rel=1e-12)
    assert ds.tip_angle.item() == pytest.approx(solve(1.0, 120.0).tip_angle, rel=1e-12)
    assert main(["sweep", str(cfg), "--quiet", "--json"]) == 0
    again = _json_line(capsys.readouterr().out)
    assert (again["solved"], again["from_cache"]) == (0, 1)  # one.cache/ next to the file


def test_fit_json_recovers_n_and_writes_its_files(tmp_path, capsys):
    """Two measurements at s = 1 made at n = 0.4 on the coarse mesh (one scene: cheap): the fit
    of n, started at 0.6, finds 0.4 again."""
    b = float(softridge.beta_value(1.0, 120.0, 0.4, resolution="coarse"))
    path = tmp_path / "two.csv"
    path.write_text(f"# softridge beta data v1\n# theta_s: 120 deg\nGH/gamma_s,beta\n1.0,{b!r}\n1.0,{b!r}\n")
    out = tmp_path / "plots" / "fit"
    assert main(["fit", str(path), "--fit", "n", "--n0", "0.6", "--resolution", "coarse", "--no-compare", "--json",
                 "--out", str(out)]) == 0
    data = _json_line(capsys.readouterr().out)
    assert {"n", "n_err", "loss", "evaluations", "fitted", "converged", "amplitude"} <= set(data)
    assert data["fitted"] == ["n"] and data["converged"] and data["evaluations"] >= 2
    assert data["n"] == pytest.approx(0.4, abs=1e-6) and data["loss"] < 1e-12
    assert (out.parent / "fit.png").stat().st_size > 1000
    assert json.loads((out.parent / "fit.json").read_text())["n"] == data["n"]


# --------------------------------------------------------------------------- bad input: exit 2, nothing computed


@pytest.fixture
def no_compute(monkeypatch):
    """Every solve fails the test: bad input must be refused before."""
    forbidden = {"solve_ridge": ("softridge", "softridge.ridge"),
                 "solution_for": ("softridge.fit", "softridge.differentiable"),
                 "run_scene": ("softridge.sweep",)}

    def fail(*a, **k):
        pytest.fail("computed despite bad input")

    for name, modules in forbidden.items():
        for module in modules:
            monkeypatch.setattr(importlib.import_module(module), name, fail)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["ridge", "--s", "-1", "--theta", "120"], r"s \(= γ_s/\(GH\)\) .*-1"),
        (["ridge", "--s", "1", "--theta", "180"], r"theta_s .*180"),
        (["ridge", "--s", "1", "--theta", "120", "--Im", "-2"], r"I_m .*-2"),
        (["ridge", "--s", "1", "--theta", "120", "--model", "gent"], r"(model|I_m)\b.*needs I_m|I_m is required"),
        (["beta", "--s", "1", "--theta", "120", "--n", "0.25", "1.5"], r"n\b.*1\.5"),
        (["linear", "--s", "1", "--n", "0.5", "--theta", "190"], r"theta_s .*190"),
        (["linear", "--s", "1", "--n", "0", "--theta", "120"], r"n\b.*\(0, 1\)"),
        (["fit", "MISSING.csv"], r"MISSING\.csv: No such file or directory$"),
        (["fit", "DATA", "--fit", "n,bogus"], r"fit: unknown parameter 'bogus'"),
        (["fit", "DATA", "--n0", "1.5"], r"n\b.*1\.5"),
        (["sweep", "MISSING.toml"], r"MISSING\.toml: No such file or directory$"),
        (["sweep", "CONFIG", "--workers", "0"], r"workers must be an integer ≥ 1"),
        (["sweep", "CONFIG", "--out", "x.txt"], r"--out must end in \.nc \(NetCDF\) or \.zarr"),
    ],
)
def test_bad_input_exits_2_before_any_compute(argv, message, no_compute, tmp_path, capsys):
    data = tmp_path / "d.csv"
    data.write_text("# softridge beta data v1\n# theta_s: 120 deg\nGH/gamma_s,beta\n1.0,0.3\n0.5,0.25\n")
    cfg = tmp_path / "c.toml"
    cfg.write_text(_TOML)
    argv = [{"DATA": str(data), "CONFIG": str(cfg)}.get(a, a) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("softridge: error: ") and re.search(message, err), err
    assert err.count("\n") == 1 and "Traceback" not in err  # one line


def test_usage_errors_exit_2(capsys):
    for argv in (["ridge", "--s", "abc", "--theta", "120"], ["ridge", "--theta", "120"], ["nosuch"],
                 ["ridge", "--s", "1", "--theta", "120", "--resolution", "ultra"], ["figures", "--only", "nosuch"]):
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2, argv
        assert "error:" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["ridge", "fit"])
def test_out_folder_is_made_before_the_work_or_refused(command, monkeypatch, tmp_path, capsys):
    seen = []

    def refuse(*args, **kwargs):  # the work: it finds the folder made, then the solver refuses
        seen.append((tmp_path / "new" / "deeper").is_dir())
        raise SolverError("stand-in refusal", {"suggestion": "none"})

    monkeypatch.setattr(softridge, "solve_ridge", refuse)
    monkeypatch.setattr(fit_module, "fit_beta", refuse)
    data = tmp_path / "d.csv"
    data.write_text("# softridge beta data v1\n# theta_s: 120 deg\nGH/gamma_s,beta\n1.0,0.3\n0.5,0.25\n")
    head = ["ridge", "--s", "1", "--theta", "120"] if command == "ridge" else ["fit", str(data), "--fit", "n"]
    assert main(head + ["--out", str(tmp_path / "new" / "deeper" / "r")]) == 3
    assert seen == [True]
    assert "softridge: solver failed: stand-in refusal" in capsys.readouterr().err
    (tmp_path / "afile").write_text("")
    assert main(head + ["--out", str(tmp_path / "afile" / "r")]) == 2
    assert seen == [True]  # not called: refused before the work
    assert f"--out: cannot write to the folder '{tmp_path / 'afile'}'" in capsys.readouterr().err


def test_figures_errors_exit_2(monkeypatch, capsys):
    figures = importlib.import_module("softridge.figures")

    def broken(*a, **k):
        raise ValueError("out: stand-in refusal")

    monkeypatch.setattr(figures, "run_figures", broken)
    assert main(["figures", "--out", "x", "--quick"]) == 2
    assert capsys.readouterr().err == "softridge: error: out: stand-in refusal\n"


# --------------------------------------------------------------------------- the solver refuses: exit 3

REFUSED = ["--s", "1", "--theta", "120", "--Im", "0.001", "--resolution", "coarse"]  # Gent I_m = 0.001


def test_a_real_solver_refusal_exits_3_with_diagnostics(capsys):
    """Gent with I_m = 0.001: the load continuation stalls near 6 % of the load on the coarse
    mesh (measured: ~3.6 s in a fresh process, JIT included)."""
    t0 = time.perf_counter()
    assert main(["ridge", *REFUSED, "--json"]) == 3
    assert time.perf_counter() - t0 < 60
    captured = capsys.readouterr()
    assert "{" not in captured.out  # no result line
    first, diag = captured.err.strip().splitlines()[-2:]
    assert first.startswith("softridge: solver failed: continuation in γ/γ_s stalled at ")
    diag = json.loads(diag)
    assert diag["load_reached"] < 0.5 * diag["target_load"] and diag["scene"]["I_m"] == 0.001
    assert "suggestion" in diag and "residual_history" not in diag


def test_a_refused_scene_in_a_sweep_exits_3_or_is_recorded(tmp_path, capsys):
    cfg = tmp_path / "gent.toml"
    cfg.write_text('s = [1.0]\ntheta_s = [120.0]\nmodel = "gent"\nI_m = [0.001]\noutputs = ["ridge_height"]\n'
                   'resolution = "coarse"\nworkers = 1\n')
    assert main(["sweep", str(cfg), "--quiet"]) == 3
    assert "softridge: solver failed: 1 scene(s) of the sweep failed; first at s=1.0, theta_s=120.0, I_m=0.001" \
        in capsys.readouterr().err
    cfg.write_text(cfg.read_text() + 'on_failure = "record"\n')
    assert main(["sweep", str(cfg), "--quiet", "--json"]) == 0  # the cached failure, recorded
    data = _json_line(capsys.readouterr().out)
    assert (data["failed"], data["solved"], data["from_cache"]) == (1, 0, 1)
    assert data["failures"][0]["error"].startswith("SolverError: continuation in γ/γ_s stalled")
    ds = softridge.load_sweep(data["out"])
    assert ds.converged.item() == 0 and np.isnan(ds.ridge_height.item())
