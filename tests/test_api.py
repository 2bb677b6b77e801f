import json
import math
import subprocess
import sys

import numpy as np
import pytest

import softridge
from softridge import ContinuationOptions, NewtonOptions, SolverError


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(s=0.0, theta_s=120), "s"),
        (dict(s=-1.0, theta_s=120), "s"),
        (dict(s=math.nan, theta_s=120), "s"),
        (dict(s=1.0, theta_s=180.0), "theta_s"),
        (dict(s=1.0, theta_s=0.0), "theta_s"),
        (dict(s=1.0, theta_s=120, model="gent"), "I_m"),
        (dict(s=1.0, theta_s=120, model="gent", I_m=-2.0), "I_m"),
        (dict(s=1.0, theta_s=120, model="mooney"), "model"),
        (dict(s=1.0, theta_s=120, resolution="ultra"), "resolution"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        softridge.solve_ridge(**kwargs)


def test_non_convergence_raises_with_diagnostics():
    with pytest.raises(SolverError) as info:
        softridge.solve_ridge(
            1.0, 82.8, resolution="coarse",
            newton_options=NewtonOptions(max_iterations=1),
            continuation_options=ContinuationOptions(initial_step=1.0, min_step=0.5),
        )
    d = info.value.diagnostics
    assert d["load_reached"] < d["target_load"]
    assert d["residual_history"] and "suggestion" in d


def test_thin_layer_stall_suggests_a_denser_base_mesh(monkeypatch):
    """A stalled continuation at s ≳ 1e3 says what was measured to help (more base elements),
    and the error's text follows its diagnostics."""
    import softridge.ridge as ridge

    def stalled(*args, **kwargs):
        raise SolverError("continuation in γ/γ_s stalled", {"suggestion": "generic"})

    monkeypatch.setattr(ridge, "continuation", stalled)
    with pytest.raises(SolverError, match="stalled.*Suggestion: thin layers") as info:
        softridge.solve_ridge(2e3, 120.0, resolution="coarse")
    assert "elements per arm" in info.value.diagnostics["suggestion"]
    with pytest.raises(SolverError, match="Suggestion: generic"):
        softridge.solve_ridge(10.0, 120.0, resolution="coarse")


def test_solution_contents_and_save_load(solve, tmp_path):
    sol = solve(1.0, 120.0)
    assert sol.converged and sol.dofs > 0 and sol.newton_iterations > 0
    assert np.isfinite(sol.error_estimate) and sol.error_estimate < 1e-3
    prof = sol.surface_profile()
    assert prof["X"][0] == 0.0 and prof["y"][0] - 1.0 == pytest.approx(sol.ridge_height)
    # field evaluation at reference points: the tip moves by h_r; F is incompressible-ish
    assert sol.displacement_at([[0.0, 1.0]])[0, 1] == pytest.approx(sol.ridge_height)
    F = sol.deformation_gradient_at([[0.3, 0.5], [2.0, 0.2]])
    assert np.allclose(np.linalg.det(F), 1.0, atol=0.05)
    path = sol.save(tmp_path / "ridge")
    back = softridge.RidgeSolution.load(path)
    assert back.ridge_height == sol.ridge_height and back.tip_angle == sol.tip_angle
    assert np.array_equal(back.displacement, sol.displacement)
    assert np.allclose(back.deformation_gradient_at([[0.3, 0.5]]), F[:1])
    with pytest.raises(ValueError, match="outside"):
        sol.displacement_at([[-1.0, 0.5]])


def test_cli_json_line(tmp_path):
    out = tmp_path / "r"
    cmd = [sys.executable, "-m", "softridge.cli", "ridge", "--s", "1", "--theta", "120",
           "--resolution", "coarse", "--json", "--out", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
    data = json.loads(proc.stdout.strip().splitlines()[-1])
    for key in ("ridge_height", "tip_angle_deg", "dofs", "newton_iterations", "wall_time_s", "converged",
                "error_estimate"):
        assert key in data
    assert data["converged"] and abs(data["tip_angle_deg"] - 120) < 0.5
    assert (tmp_path / "r.png").stat().st_size > 1000 and (tmp_path / "r.npz").exists()
    saved = json.loads((tmp_path / "r.json").read_text())
    assert saved["ridge_height"] == data["ridge_height"]


def test_cli_bad_input_exit_code():
    cmd = [sys.executable, "-m", "softridge.cli", "ridge", "--s", "-1", "--theta", "120"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 2 and "s (= γ_s/(GH))" in proc.stderr


def test_load_names_the_file_that_is_not_a_solution(solve, tmp_path):
    good = solve(1.0, 120.0).save(tmp_path / "good")
    arrays = dict(np.load(good))
    text = tmp_path / "text.npz"
    text.write_text("hello")
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, a=np.arange(3))
    nometa = tmp_path / "nometa.npz"
    np.savez(nometa, **(arrays | {"meta": np.array("{oops")}))
    newer = tmp_path / "newer.npz"
    np.savez(newer, **(arrays | {"meta": np.array(json.dumps({"format_version": 99}))}))
    damaged = tmp_path / "damaged.npz"
    meta = json.loads(str(arrays["meta"]))
    del meta["ridge_height"]
    np.savez(damaged, **(arrays | {"meta": np.array(json.dumps(meta))}))
    single = tmp_path / "single.npy"
    np.save(single, np.arange(3))
    cases = [
        (text, r"not a softridge solution .*: ValueError: This file contains pickled"),
        (truncated, r"not a softridge solution .*: BadZipFile"),
        (foreign, r"not a softridge solution .*: missing meta, nodes, elements, surface_edges, displacement, "
                  r"pressure \(it holds a\)$"),
        (nometa, r"not a softridge solution .*: its header 'meta' is not JSON"),
        (newer, r"unsupported softridge file format 99"),
        (damaged, r"not a softridge solution .*: a damaged header or array \(KeyError: 'ridge_height'\)"),
        (single, r"not a softridge solution .*: a single \.npy array"),
    ]
    for path, match in cases:
        with pytest.raises(ValueError, match=match) as info:
            softridge.RidgeSolution.load(path)
        assert str(info.value).startswith(f"{path}: "), str(info.value)
    with pytest.raises(FileNotFoundError):
        softridge.RidgeSolution.load(tmp_path / "missing.npz")
    assert softridge.RidgeSolution.load(good).ridge_height == solve(1.0, 120.0).ridge_height
