"""softridge.sweep: only what is asked, one solve per scene for all n, continuation in s,
an on-disk cache that survives a kill and detects corruption, processes and Dask."""

import importlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import softridge
from softridge.errors import SolverError

sweep_module = importlib.import_module("softridge.sweep")  # the package's `sweep` is the function

S = [0.5, 2.0, 8.0]
THETA = 120.0
NS = [0.25, 0.5]


@pytest.fixture(scope="module")
def cached(tmp_path_factory):
    """One coarse sweep with a cache, shared by the tests that read it."""
    root = tmp_path_factory.mktemp("sweep-cache")
    ds = softridge.sweep(S, THETA, n=NS, outputs=("ridge_height", "tip_angle", "beta", "beta_linear", "profile"),
                         resolution="coarse", cache_dir=root, workers=1, progress=False)
    return root, ds


def test_values_are_those_of_single_solves(cached):
    _, ds = cached
    assert ds.beta.dims == ("s", "theta_s", "n") and ds.ridge_height.dims == ("s", "theta_s")
    assert ds.attrs["solved"] == len(S)  # one static solve per s, not per (s, n)
    assert ds.attrs["warm_starts"] == len(S) - 1  # each later s started from its neighbour
    for s in (S[0], S[-1]):
        res = softridge.beta(s, THETA, NS, resolution="coarse")
        got = ds.beta.sel(s=s, theta_s=THETA).values
        np.testing.assert_allclose(got, res.beta, rtol=1e-8)
        np.testing.assert_allclose(ds.beta_error.sel(s=s, theta_s=THETA).values, res.error_estimate, rtol=1e-4)
        assert ds.ridge_height.sel(s=s, theta_s=THETA).item() == pytest.approx(res.solution.ridge_height, rel=1e-9)
    lin = softridge.linear.beta_hat(np.array(S)[:, None], np.array(NS)[None, :], 1.0)
    np.testing.assert_allclose(ds.beta_linear.sel(theta_s=THETA).values, lin, rtol=1e-12)
    assert np.all(ds.converged.values == 1)


def test_profile_output_is_the_free_surface(cached):
    _, ds = cached
    y = ds.profile_y.sel(s=S[1], theta_s=THETA).values
    X = ds.profile_X.sel(s=S[1], theta_s=THETA).values
    assert X[0] == 0.0 and np.all(np.diff(X) > 0)
    assert y[0] - 1.0 == pytest.approx(ds.ridge_height.sel(s=S[1], theta_s=THETA).item(), rel=1e-12)
    assert abs(y[-1] - 1.0) < 1e-3  # back to the undeformed surface at the clamped wall


def test_rerun_comes_from_the_cache_and_a_new_n_reuses_the_solutions(cached):
    root, ds = cached
    again = softridge.sweep(S, THETA, n=NS, outputs=("ridge_height", "beta"), resolution="coarse", cache_dir=root,
                            workers=1, progress=False)
    assert again.attrs["solved"] == 0 and again.attrs["from_cache"] == len(S)
    np.testing.assert_array_equal(again.beta.values, ds.beta.values)
    more = softridge.sweep(S, THETA, n=[0.75], resolution="coarse", cache_dir=root, workers=1, progress=False)
    assert more.attrs["solved"] == 0  # β at a new n from the stored solutions
    assert np.all(np.isfinite(more.beta.values)) and np.all(more.beta.values > 0)


def test_ridge_height_alone_never_builds_the_dissipation_sampling(monkeypatch):
    beta_module = importlib.import_module("softridge.beta")  # the package's `beta` is the function

    def forbidden(*a, **k):
        raise AssertionError("the β sampling was built for an h_r-only sweep")

    monkeypatch.setattr(beta_module, "line_sampling", forbidden)
    ds = softridge.sweep([S[0]], THETA, outputs="ridge_height", resolution="coarse", workers=1, progress=False)
    assert "beta" not in ds and np.isfinite(ds.ridge_height.item())


def test_linear_outputs_need_no_solve(monkeypatch):
    def forbidden(*a, **k):
        raise AssertionError("a static solve ran for linear-theory outputs")

    monkeypatch.setattr(sweep_module, "run_scene", forbidden)
    ds = softridge.sweep(np.geomspace(1e-2, 1e2, 7), [120.0, 179.4], n=NS,
                         outputs=("beta_linear", "beta_hat_inf", "ridge_height_linear"), progress=False)
    assert ds.beta_linear.shape == (7, 2, 2) and ds.beta_hat_inf.shape == (2, 2)
    ratio = ds.beta_linear.sel(theta_s=179.4).isel(s=0) / ds.beta_hat_inf.sel(theta_s=179.4)
    np.testing.assert_allclose(ratio.values, 1.0, atol=0.05)  # β̂ → β̂_∞ for thick layers


def test_corrupt_entries_are_detected_and_recomputed(cached, tmp_path):
    import shutil

    root = tmp_path / "cache"
    shutil.copytree(cached[0], root)
    entries = sorted(root.glob("*.json"))
    assert len(entries) == len(S)
    entries[0].write_text(entries[0].read_text()[:-20] + "garbage")  # outputs no longer match their hash
    npz = entries[1].with_suffix(".npz")
    npz.write_bytes(npz.read_bytes()[: npz.stat().st_size // 2])  # a truncated solution file
    ds = softridge.sweep(S, THETA, n=NS + [0.6], resolution="coarse", cache_dir=root, workers=1, progress=False)
    # the first scene lost its outputs, the second its solution (needed for the new n): both re-solved
    assert ds.attrs["solved"] == 2
    np.testing.assert_allclose(ds.beta.sel(n=NS).values, cached[1].beta.values, rtol=1e-9)


def test_failures_are_recorded_or_raised_and_cached(monkeypatch, tmp_path):
    import softridge.ridge as ridge

    real, calls = ridge.solve_ridge, []

    def flaky(scene, *args, **kwargs):  # the sweep hands each scene over as a Scene
        calls.append(scene.s)
        if scene.s == S[1]:
            raise SolverError("synthetic failure", {"s": scene.s})
        return real(scene, *args, **kwargs)

    monkeypatch.setattr(ridge, "solve_ridge", flaky)
    ds = softridge.sweep(S[:2], THETA, outputs="ridge_height", resolution="coarse", workers=1, progress=False,
                         on_failure="record", cache_dir=tmp_path)
    assert list(ds.converged.values[:, 0]) == [1, 0]
    assert np.isnan(ds.ridge_height.values[1, 0]) and np.isfinite(ds.ridge_height.values[0, 0])
    assert "synthetic failure" in json.loads(ds.attrs["failures"])[0]["error"]
    assert calls == S[:2]
    # the failure is cached: a rerun raises (or records) it without solving again
    with pytest.raises(SolverError, match="1 scene.*synthetic failure"):
        softridge.sweep(S[:2], THETA, outputs="ridge_height", resolution="coarse", workers=1, progress=False,
                        cache_dir=tmp_path)
    assert calls == S[:2]
    assert softridge.cached_solution(S[0], THETA, resolution="coarse", cache_dir=tmp_path) is not None
    assert softridge.cached_solution(S[1], THETA, resolution="coarse", cache_dir=tmp_path) is None
    # retry_failed solves it again; now it converges and replaces the failure
    monkeypatch.setattr(ridge, "solve_ridge", real)
    ds = softridge.sweep(S[:2], THETA, outputs="ridge_height", resolution="coarse", workers=1, progress=False,
                         cache_dir=tmp_path, retry_failed=True)
    assert list(ds.converged.values[:, 0]) == [1, 1] and ds.attrs["solved"] == 1
    again = softridge.sweep(S[:2], THETA, outputs="ridge_height", resolution="coarse", workers=1, progress=False,
                            cache_dir=tmp_path)
    assert again.attrs["from_cache"] == 2 and again.attrs["failed"] == 0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(s=[1.0, 1e6], theta_s=120.0), "s .*must lie in"),
        (dict(s=[1.0, 1.0], theta_s=120.0), "s has repeated values"),
        (dict(s=1.0, theta_s=190.0), "theta_s"),
        (dict(s=1.0, theta_s=120.0, outputs=["beta"]), "need the exponents n"),
        (dict(s=1.0, theta_s=120.0, outputs=["height"]), "outputs must be"),
        (dict(s=1.0, theta_s=120.0, n=[1.5]), "n must"),
        (dict(s=1.0, theta_s=120.0, model="gent"), "I_m is required"),
        (dict(s=1.0, theta_s=120.0, I_m=[10.0]), "I_m applies only"),
        (dict(s=1.0, theta_s=120.0, workers=0), "workers must be"),
        (dict(s=1.0, theta_s=120.0, on_failure="ignore"), "on_failure"),
        (dict(s=1.0, theta_s=120.0, retry_failed="yes"), "retry_failed"),
        (dict(s=1.0, theta_s=120.0, resolution="medium"), "resolution must be"),
    ],
)
def test_bad_input_is_refused_before_any_compute(kwargs, match, monkeypatch):
    monkeypatch.setattr(sweep_module, "run_scene", lambda *a, **k: pytest.fail("computed despite bad input"))
    with pytest.raises(ValueError, match=match):
        softridge.sweep(**({"outputs": ("ridge_height",)} | kwargs), progress=False)


def test_netcdf_round_trip(cached, tmp_path):
    _, ds = cached
    path = softridge.save_sweep(ds, tmp_path / "sweep.nc")
    back = softridge.load_sweep(path)
    np.testing.assert_array_equal(back.beta.values, ds.beta.values)
    assert back.attrs["model"] == "neo-hookean" and back.beta.attrs["long_name"].startswith("dissipation factor")


_KILLED = """
import sys, softridge
softridge.enable_x64()
softridge.sweep({s}, 120.0, n=[0.25], resolution="coarse", cache_dir=sys.argv[1], workers=1, progress=False)
"""


def test_an_interrupted_sweep_resumes_without_recomputing(tmp_path):
    s = [0.5, 1.0, 2.0, 4.0, 8.0]
    root = tmp_path / "cache"
    proc = subprocess.Popen([sys.executable, "-c", _KILLED.format(s=s), str(root)])
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and len(list(root.glob("*.json"))) < 2 and proc.poll() is None:
            time.sleep(0.1)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finished = len(list(root.glob("*.json")))
    assert 2 <= finished < len(s), "the sweep should have been killed half-way"
    ds = softridge.sweep(s, 120.0, n=[0.25], resolution="coarse", cache_dir=root, workers=1, progress=False)
    assert ds.attrs["from_cache"] == finished and ds.attrs["solved"] == len(s) - finished
    assert np.all(ds.converged.values == 1) and np.all(np.isfinite(ds.beta.values))


def test_processes_and_a_dask_local_cluster_give_the_same_numbers(cached, tmp_path):
    distributed = pytest.importorskip("distributed")
    _, ds = cached
    two = softridge.sweep(S, THETA, n=NS, resolution="coarse", workers=2, progress=False)
    assert two.attrs["workers"] == 2 and two.attrs["solved"] == len(S)
    np.testing.assert_allclose(two.beta.values, ds.beta.values, rtol=1e-8)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as lc, \
            distributed.Client(lc) as client:
        viadask = softridge.sweep(S, THETA, n=NS, resolution="coarse", client=client, progress=False,
                                  cache_dir=tmp_path)
    assert viadask.attrs["workers"] == 2 and viadask.attrs["solved"] == len(S)
    np.testing.assert_allclose(viadask.beta.values, ds.beta.values, rtol=1e-8)
    assert len(list(Path(tmp_path).glob("*.npz"))) == len(S)  # the workers wrote to the shared cache


def test_config_file_and_command_line(tmp_path):
    from softridge.cli import main

    cfg = tmp_path / "sweep.toml"
    cfg.write_text('s = {geomspace = [1.0, 4.0, 2]}\ntheta_s = [120.0]\nn = [0.25]\nresolution = "coarse"\n'
                   'outputs = ["ridge_height", "beta"]\nworkers = 1\nout = "result.nc"\n')
    assert main(["sweep", str(cfg), "--quiet"]) == 0
    ds = softridge.load_sweep(tmp_path / "result.nc")
    assert list(ds.s.values) == [1.0, 4.0] and np.all(np.isfinite(ds.beta.values))
    assert (tmp_path / "sweep.cache").is_dir()
    bad = tmp_path / "bad.toml"
    bad.write_text('s = [1.0]\ntheta_s = [120.0]\nresolutoin = "coarse"\n')
    assert main(["sweep", str(bad)]) == 2  # a typo is an error naming the key
