"""softridge.sweep: only what is asked, one solve per scene for all n, continuation in s,
an on-disk cache that survives a kill and detects corruption, processes and Dask."""

import dataclasses
import importlib
import importlib.util
import json
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import softridge
from softridge.errors import SolverError

sweep_module = importlib.import_module("softridge.sweep")  # the package's `sweep` is the function
ridge_module = importlib.import_module("softridge.ridge")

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


def test_dissipation_over_a_speed_dimension_from_the_stored_solutions(cached):
    """D(U) of a Prony rheology: a U dimension, no new static solve, the values of
    dissipation_force on the same solutions, and a new speed computes only that speed."""
    import jax.numpy as jnp

    root, _ = cached
    rheology = softridge.Prony(jnp.array([3000.0, 1000.0, 300.0]), jnp.array([1e-4, 1e-2, 1.0]), 1000.0)
    U, H = [1e-6, 1e-5, 1e-4], 1e-4
    kw = dict(outputs="dissipation", rheology=rheology, H=H, resolution="coarse", cache_dir=root, workers=1,
              progress=False)
    ds = softridge.sweep(S, THETA, U=U, **kw)
    assert ds.attrs["solved"] == 0 and ds.dissipation.dims == ("s", "theta_s", "U")
    for s in (S[0], S[-1]):
        sol = softridge.cached_solution(s, THETA, resolution="coarse", cache_dir=root)
        fv = softridge.dissipation_force(sol.scene, rheology, U, H=H, solution=sol)
        # measured: equal to 3e-14 (the same computation, the speeds in another batch)
        np.testing.assert_allclose(ds.dissipation.sel(s=s, theta_s=THETA).values, fv.dissipation, rtol=1e-12)
        np.testing.assert_allclose(ds.delta_cos.sel(s=s, theta_s=THETA).values, fv.delta_cos, rtol=1e-12)
        np.testing.assert_allclose(ds.loss_tangent.sel(s=s, theta_s=THETA).values, fv.loss_tangent, rtol=1e-12)
    more = softridge.sweep(S, THETA, U=U + [1e-3], **kw)
    assert more.attrs["solved"] == 0
    np.testing.assert_array_equal(more.dissipation.sel(U=U).values, ds.dissipation.values)  # from the cache
    assert np.all(np.diff(more.dissipation.values, axis=-1) > 0)  # D grows with U


@pytest.mark.parametrize("kwargs, match", [
    (dict(U=[-1.0]), r"^U \(contact-line speed\) must be finite and > 0"),
    (dict(U=[1e-6, 1e-6]), r"^U has repeated values"),
    (dict(H=0.0), r"^H \(the layer thickness, m\) must be a finite number > 0"),
    (dict(rheology=None), r"^output 'dissipation' needs rheology="),
    (dict(outputs="ridge_height"), r"^rheology, U and H apply only to the output 'dissipation'"),
])
def test_bad_dissipation_input_is_refused_before_any_compute(kwargs, match, monkeypatch):
    monkeypatch.setattr(ridge_module, "solve_ridge", lambda *a, **k: pytest.fail("solved before refusing"))
    kw = dict(outputs="dissipation", rheology=softridge.ChassetThirion(0.5, 1e-2, 1e3), U=[1e-6], H=1e-4,
              progress=False, workers=1) | kwargs
    with pytest.raises(ValueError, match=match):
        softridge.sweep([1.0], THETA, **kw)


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
        (dict(s=1.0, theta_s=120.0, outputs=5), r"^outputs must be one of .* got 5$"),
        (dict(s=1.0, theta_s=120.0, outputs=None), r"^outputs must be one of .* got None$"),
        (dict(s=1.0, theta_s=120.0, outputs=["ridge_height", 5]), r"^outputs must be one of .*, 5\)$"),
        (dict(s=1.0, theta_s=120.0, cache_dir=5), r"^cache_dir must be a non-empty path .* got 5$"),
        (dict(s=1.0, theta_s=120.0, cache_dir=""), r"^cache_dir must be a non-empty path"),
        (dict(s=[True], theta_s=120.0), r"^s \(= γ_s/\(GH\)\) must be a real number, got True"),
        (dict(s=["a"], theta_s=120.0), r"^s \(= γ_s/\(GH\)\) must be a real number, got 'a'"),
        (dict(s=1.0, theta_s=[True]), r"^theta_s .*must be a real number, got True"),
    ],
)
def test_bad_input_is_refused_before_any_compute(kwargs, match, monkeypatch):
    monkeypatch.setattr(sweep_module, "run_scene", lambda *a, **k: pytest.fail("computed despite bad input"))
    with pytest.raises(ValueError, match=match):
        softridge.sweep(**({"outputs": ("ridge_height",)} | kwargs), progress=False)


def _assert_same_dataset(back, ds):
    """Every variable and coordinate (values with NaN, dtype, dims), and every attribute."""
    assert set(back.variables) == set(ds.variables) and dict(back.sizes) == dict(ds.sizes)
    for name in ds.variables:
        a, b = ds[name], back[name]
        assert b.dims == a.dims and b.dtype == a.dtype, name
        np.testing.assert_array_equal(b.values, a.values, err_msg=name)  # NaN == NaN here
        assert b.attrs == a.attrs, name
    assert back.attrs == ds.attrs


def test_netcdf_round_trip(cached, tmp_path):
    _, ds = cached
    path = softridge.save_sweep(ds, tmp_path / "sweep.nc")
    back = softridge.load_sweep(path)
    assert {"beta", "beta_error", "profile_X", "profile_y", "converged", "tip_angle", "beta_linear"} <= set(back)
    _assert_same_dataset(back, ds)
    assert back.attrs["model"] == "neo-hookean" and back.beta.attrs["long_name"].startswith("dissipation factor")


def _standin(template, fail=None):
    """A stand-in for the static solve: the template solution moved to the scene, h_r = s/10."""

    def solve(scene, *args, initial_guess=None, **kwargs):
        if fail is not None and fail(scene):
            raise SolverError("stand-in refusal", {"s": scene.s})
        return dataclasses.replace(template, scene=scene, ridge_height=0.1 * scene.s)

    return solve


def test_netcdf_round_trip_of_a_gent_sweep_with_a_failure(solve, monkeypatch, tmp_path):
    monkeypatch.setattr(ridge_module, "solve_ridge",
                        _standin(solve(1.0, THETA), fail=lambda sc: (sc.s, sc.I_m) == (2.0, 20.0)))
    ds = softridge.sweep([1.0, 2.0], [THETA, 90.0], model="gent", I_m=[10.0, 20.0], n=NS,
                         outputs=("ridge_height", "tip_angle", "profile", "beta_linear", "ridge_height_linear"),
                         resolution="coarse", workers=1, progress=False, on_failure="record")
    assert ds.ridge_height.dims == ("s", "theta_s", "I_m") and ds.profile_y.dims[-1] == "profile_point"
    assert ds.converged.dtype == np.int8 and int(ds.converged.sum()) == 6 and ds.attrs["failed"] == 2
    assert np.isnan(ds.ridge_height.sel(s=2.0, I_m=20.0)).all() and np.isnan(ds.profile_x.sel(s=2.0, I_m=20.0)).all()
    back = softridge.load_sweep(softridge.save_sweep(ds, tmp_path / "gent.nc"))
    _assert_same_dataset(back, ds)
    assert [f["I_m"] for f in json.loads(back.attrs["failures"])] == [20.0, 20.0]


def test_save_and_load_sweep_refuse_bad_paths(tmp_path):
    ds = softridge.sweep([1.0], THETA, outputs="ridge_height_linear", progress=False)
    with pytest.raises(ValueError, match=r"^path must end in \.nc \(NetCDF\) or \.zarr, got '.*x\.csv'$"):
        softridge.save_sweep(ds, tmp_path / "new" / "x.csv")
    assert not (tmp_path / "new").exists()  # refused before the folder was made
    (tmp_path / "x.nc").write_text("not NetCDF")
    with pytest.raises(ValueError, match=r"x\.nc: not a sweep file xarray can read"):
        softridge.load_sweep(tmp_path / "x.nc")
    with pytest.raises(FileNotFoundError, match=r"^path: no such file '.*y\.nc'"):
        softridge.load_sweep(tmp_path / "y.nc")


_KILLED = """
import os, signal, sys, softridge
from softridge.cache import SceneCache
softridge.enable_x64()
real = SceneCache.store
stored = []

def store(self, key, outputs, solution=None):  # the kill comes right after the second scene is stored
    real(self, key, outputs, solution)
    stored.append(key)
    if len(stored) == 2:
        os.kill(os.getpid(), signal.SIGKILL)

SceneCache.store = store
softridge.sweep({s}, 120.0, n=[0.25], resolution="coarse", cache_dir=sys.argv[1], workers=1, progress=False)
"""


def test_an_interrupted_sweep_resumes_without_recomputing(tmp_path):
    s = [0.5, 1.0, 2.0]
    root = tmp_path / "cache"
    proc = subprocess.run([sys.executable, "-c", _KILLED.format(s=s), str(root)], timeout=600)
    assert proc.returncode == -signal.SIGKILL  # killed by its own hook, after exactly two scenes
    assert len(list(root.glob("*.json"))) == 2
    ds = softridge.sweep(s, 120.0, n=[0.25], resolution="coarse", cache_dir=root, workers=1, progress=False)
    assert ds.attrs["from_cache"] == 2 and ds.attrs["solved"] == len(s) - 2
    assert ds.attrs["warm_starts"] == len(s) - 2  # the first new scene starts from its cached neighbour
    assert np.all(ds.converged.values == 1) and np.all(np.isfinite(ds.beta.values))


_HOLDER = """
import os, sys, time
from pathlib import Path
from softridge.cache import SceneCache
with SceneCache(sys.argv[1]).claim(sys.argv[2]):
    Path(sys.argv[3]).write_text("holding")
    if sys.argv[4] == "die":
        os._exit(0)  # never leaves the with-block: the system releases the lock
    time.sleep(float(sys.argv[4]))
"""


def _hold(root, key, marker, how):
    """A process that claims ``key`` in the cache at ``root``; returns once it holds it."""
    proc = subprocess.Popen([sys.executable, "-c", _HOLDER, str(root), key, str(marker), how])
    deadline = time.monotonic() + 120
    while not marker.exists():
        assert proc.poll() is None and time.monotonic() < deadline, "the holder did not start"
        time.sleep(0.01)
    marker.unlink()
    return proc


def test_a_scene_claimed_by_another_process_is_waited_for(tmp_path):
    """SceneCache.claim: while one process computes a scene, another that claims it waits
    (and one that claims another scene does not); a holder that dies releases it."""
    from softridge.cache import SceneCache

    cache, key, other, marker = SceneCache(tmp_path / "cache"), "0123456789ab" + "0" * 20, "f" * 32, tmp_path / "m"
    proc = _hold(cache.root, key, marker, "2.0")
    t0 = time.perf_counter()
    with cache.claim(other):
        free = time.perf_counter() - t0
    with cache.claim(key):
        waited = time.perf_counter() - t0
    assert proc.wait(timeout=60) == 0
    assert free < 0.5 and waited > 1.0  # the holder sleeps 2 s once it holds the scene
    proc = _hold(cache.root, key, marker, "die")
    assert proc.wait(timeout=60) == 0
    t0 = time.perf_counter()
    with cache.claim(key):
        assert time.perf_counter() - t0 < 0.5
    assert [p.name for p in cache.root.iterdir()] == [".locks"]  # one file, not one per scene


def test_processes_and_a_dask_local_cluster_give_the_same_numbers(cached, tmp_path, worker_compilation_cache):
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


# --------------------------------------------------------------------------- configuration files: bad input

TOML = 's = [1.0]\ntheta_s = [120.0]\noutputs = ["ridge_height"]\nresolution = "coarse"\nworkers = 1\n'


def _forbid_compute(monkeypatch):
    monkeypatch.setattr(sweep_module, "run_scene", lambda *a, **k: pytest.fail("computed despite bad input"))


@pytest.mark.parametrize(
    "old, new, match, line",
    [
        ('outputs = ["ridge_height"]', "outputs = 5", r"^outputs must be a string or a non-empty list of strings", 3),
        ('outputs = ["ridge_height"]', "outputs = []", r"^outputs must be a string or a non-empty list", 3),
        ('outputs = ["ridge_height"]', 'outputs = ["height"]', r"^outputs must be one of", 3),
        (None, "cache_dir = 5", r"^cache_dir must be a path \(a non-empty string\), got 5", 6),
        (None, "out = 5", r"^out must be a path \(a non-empty string\), got 5", 6),
        (None, 'out = "x.csv"', r"^out must end in \.nc \(NetCDF\) or \.zarr, got '.*x\.csv'", 6),
        ("s = [1.0]", "s = [true]", r"^s\[0\]: must be a number, got True", 1),
        ("s = [1.0]", 's = ["a"]', r"^s\[0\]: must be a number, got 'a'", 1),
        ("s = [1.0]", 's = "1.0"', r"^s: must be a number, a list of numbers or a table", 1),
        ("s = [1.0]", "s = [1.0, 1e9]", r"^s \(= γ_s/\(GH\)\) must lie in", 1),  # sweep's own check, located
        ("s = [1.0]", "s = [1.0, 1.0]", r"^s has repeated values", 1),
        ("theta_s = [120.0]", "theta_s = true", r"^theta_s: must be a number", 2),
        ("theta_s = [120.0]", "theta_s = [200.0]", r"^theta_s must lie in the open interval \(0°, 180°\)", 2),
        ("s = [1.0]", "s = {geomspace = [0.0, 10.0, 3]}", r"^s\.geomspace: start must be > 0, got 0\.0", 1),
        ("s = [1.0]", 's = {geomspace = ["a", 10, 3]}', r"^s\.geomspace: start must be a number, got 'a'", 1),
        ("s = [1.0]", "s = {geomspace = [1.0, -10.0, 3]}", r"^s\.geomspace: stop must be > 0, got -10\.0", 1),
        ("s = [1.0]", "s = {geomspace = [1.0, 10.0, true]}", r"^s\.geomspace: count must be an integer", 1),
        ("s = [1.0]", "s = {geomspace = [1.0, 10.0, 1e9]}", r"^s\.geomspace: count must be an integer", 1),
        ("s = [1.0]", "s = {linspace = [1.0, inf, 3]}", r"^s\.linspace: stop must be finite", 1),
        ("s = [1.0]", "s = {linspace = [1.0, 2.0]}", r"^s\.linspace: must be \[start, stop, count\]", 1),
        ("s = [1.0]", "s = {range = [1.0, 2.0, 3]}", r"^s: a table must be", 1),
        ("s = [1.0]\n", "[s]\ngeomspace = [0.0, 1.0, 2]", r"^s\.geomspace: start must be > 0", 5),  # an [s] table
        ('outputs = ["ridge_height"]', 'outputs = ["beta"]\nn = [true]', r"^n\[0\]: must be a number", 4),
        ('outputs = ["ridge_height"]', 'outputs = ["beta"]', r"^outputs \['beta'\] need the exponents n", 3),
        ("workers = 1", 'workers = "2"', r"^workers must be an integer ≥ 1, got '2'", 5),
        ("workers = 1", "workers = true", r"^workers must be an integer ≥ 1, got True", 5),
        ("workers = 1", "workers = 0", r"^workers must be an integer ≥ 1, got 0", 5),
        ('resolution = "coarse"', "resolution = 5", r"^resolution must be a string, got 5", 4),
        ('resolution = "coarse"', 'resolution = "medium"', r"^resolution must be one of", 4),
        (None, "sampling = 5", r"^sampling must be a string, got 5", 6),
        (None, "model = 5", r"^model must be a string, got 5", 6),
        (None, 'model = "gent"', r"^I_m is required for model='gent'", None),  # I_m is not in the file
        (None, "I_m = [10.0]", r"^I_m applies only to", 6),
        (None, 'on_failure = "ignore"', r"^on_failure must be 'raise' or 'record'", 6),
        (None, 'retry_failed = "yes"', r"^retry_failed must be true or false, got 'yes'", 6),
        (None, 'resolutoin = "coarse"', r"^resolutoin: unknown key", 6),
        ("theta_s = [120.0]\n", "", r"^theta_s: required", None),
    ],
)
def test_config_errors_name_the_key_the_file_and_the_line(old, new, match, line, tmp_path, monkeypatch, capsys):
    from softridge.cli import main

    _forbid_compute(monkeypatch)
    if old is None:
        text = TOML + new + "\n"
    elif new.startswith("["):  # a TOML table goes after the top-level keys
        text = TOML.replace(old, "") + new + "\n"
    else:
        text = TOML.replace(old, new)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        sweep_module.load_config(path)
    assert (f"({path}, line {line})" if line else f"({path})") in str(info.value)
    assert main(["sweep", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("softridge: error: ") and str(path) in err and "Traceback" not in err


def test_config_file_that_is_not_utf8_or_not_toml(tmp_path, monkeypatch, capsys):
    from softridge.cli import main

    _forbid_compute(monkeypatch)
    latin = tmp_path / "latin1.toml"
    latin.write_bytes(b"# caf\xe9\n" + TOML.encode())
    with pytest.raises(ValueError, match=rf"^{latin}: not UTF-8 text \(byte 0xe9 at offset 5\)"):
        sweep_module.load_config(latin)
    broken = tmp_path / "broken.toml"
    broken.write_text("s = [1.0\n")
    with pytest.raises(ValueError, match=rf"^{broken}: not valid TOML"):
        sweep_module.load_config(broken)
    for path in (latin, broken, tmp_path / "missing.toml"):
        assert main(["sweep", str(path)]) == 2
        assert path.name in capsys.readouterr().err


def test_output_path_is_checked_before_the_sweep(tmp_path, monkeypatch, capsys):
    from softridge.cli import main

    _forbid_compute(monkeypatch)
    cfg = tmp_path / "c.toml"
    cfg.write_text(TOML)
    assert main(["sweep", str(cfg), "--quiet", "--out", str(tmp_path / "x.txt")]) == 2
    assert "softridge: error: --out must end in .nc (NetCDF) or .zarr, got" in capsys.readouterr().err
    (tmp_path / "afile").write_text("")
    assert main(["sweep", str(cfg), "--quiet", "--out", str(tmp_path / "afile" / "r.nc")]) == 2
    assert f"--out: cannot write to the folder '{tmp_path / 'afile'}'" in capsys.readouterr().err
    cfg.write_text(TOML + 'out = "afile/r.nc"\n')
    assert main(["sweep", str(cfg), "--quiet"]) == 2
    assert "out: cannot write to the folder" in capsys.readouterr().err
    assert not (tmp_path / "c.cache").exists()  # refused before the sweep made its cache


# --------------------------------------------------------------------------- failures inside a scene


def test_a_singular_factorisation_is_recorded_and_the_sweep_goes_on(monkeypatch):
    """A stand-in SuperLU that finds the Hessian singular while the first scene is solved:
    linsolve turns it into a SolverError, the sweep records it and solves the next scene."""
    import softridge.linsolve as linsolve

    current = []
    real_solve, real_splu = ridge_module.solve_ridge, linsolve.spla.splu

    def solve(scene, *args, **kwargs):
        current.append(scene.s)
        return real_solve(scene, *args, **kwargs)

    def splu(A, *args, **kwargs):
        if current[-1] == S[0]:
            raise RuntimeError("Factor is exactly singular")
        return real_splu(A, *args, **kwargs)

    monkeypatch.setattr(ridge_module, "solve_ridge", solve)
    monkeypatch.setattr(linsolve.spla, "splu", splu)
    monkeypatch.setattr(linsolve, "_pardiso_solver", lambda: None)
    ds = softridge.sweep(S[:2], THETA, outputs="ridge_height", resolution="coarse", workers=1, progress=False,
                         on_failure="record")
    assert current == S[:2] and list(ds.converged.values[:, 0]) == [0, 1]
    assert np.isnan(ds.ridge_height.values[0, 0]) and np.isfinite(ds.ridge_height.values[1, 0])
    (failure,) = json.loads(ds.attrs["failures"])
    assert failure["s"] == S[0] and failure["error"].startswith(
        "SolverError: the Hessian could not be factorised: Factor is exactly singular")


def test_any_other_exception_of_a_scene_is_recorded_with_its_type_and_not_cached(solve, monkeypatch, tmp_path):
    good = _standin(solve(1.0, THETA))
    calls = []

    def solve_or_divide(scene, *args, **kwargs):
        calls.append(scene.s)
        if scene.s == S[1]:
            return 1.0 / 0.0
        return good(scene, *args, **kwargs)

    monkeypatch.setattr(ridge_module, "solve_ridge", solve_or_divide)
    kw = dict(outputs="ridge_height", resolution="coarse", workers=1, progress=False, cache_dir=tmp_path)
    with pytest.warns(RuntimeWarning, match=r"1 scene\(s\) raised an exception that is not a SolverError"):
        ds = softridge.sweep(S, THETA, on_failure="record", **kw)
    assert list(ds.converged.values[:, 0]) == [1, 0, 1] and calls == S  # the sweep went on
    (failure,) = json.loads(ds.attrs["failures"])
    assert failure["s"] == S[1]
    assert failure["error"].startswith("ZeroDivisionError: float division by zero (at test_sweep.py:")
    # not cached: the rerun tries that scene again, and raises it by default
    with pytest.raises(SolverError, match=r"1 scene\(s\) of the sweep failed; first at s=2\.0.*ZeroDivisionError"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            softridge.sweep(S, THETA, **kw)
    assert calls == S + [S[1]]


# --------------------------------------------------------------------------- how the calling script was started

_SITE = """
import dataclasses, os
import softridge.ridge
from softridge.solution import RidgeSolution
_template = RidgeSolution.load(os.environ["SOFTRIDGE_TEST_TEMPLATE"])

def _solve(scene, *args, **kwargs):  # a stand-in for the static solve, in every process (workers too)
    return dataclasses.replace(_template, scene=scene, ridge_height=0.1 * scene.s)

softridge.ridge.solve_ridge = _solve
"""

_LAUNCHED = """import json, os, warnings
import softridge
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    ds = softridge.sweep([1.0, 2.0], 120.0, outputs="ridge_height", resolution="coarse", progress=False)
print(json.dumps({"workers": int(ds.attrs["workers"]), "h": ds.ridge_height.values.ravel().tolist(),
                  "warnings": [str(w.message) for w in caught], "pid": os.getpid()}))
"""


def _guarded(code):
    return "if __name__ == '__main__':\n" + "".join(f"    {ln}\n" for ln in code.splitlines())


@pytest.mark.parametrize("mode", ["stdin", "-c", "file", "notebook", "unguarded file"])
def test_default_workers_work_however_the_script_was_started(mode, solve, tmp_path):
    """Spawned workers need an importable __main__: from standard input (and from an unguarded
    script) the sweep falls back to this process and says so once; elsewhere the pool runs."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(_SITE)
    template = solve(1.0, THETA).save(tmp_path / "template.npz")
    env = dict(os.environ, SOFTRIDGE_TEST_TEMPLATE=str(template),
               PYTHONPATH=os.pathsep.join([str(site)] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    script = tmp_path / "script.py"
    if mode == "stdin":
        args, stdin = [sys.executable, "-"], _LAUNCHED
    elif mode == "-c":
        args, stdin = [sys.executable, "-c", _LAUNCHED], None
    elif mode == "notebook":  # a kernel runs cells in a __main__ without __file__
        cell = ("import sys, types\nsys.modules['__main__'] = main = types.ModuleType('__main__')\n"
                f"exec(compile({_LAUNCHED!r}, '<ipython-input-1>', 'exec'), main.__dict__)\n")
        args, stdin = [sys.executable, "-c", cell], None
    else:
        script.write_text(_guarded(_LAUNCHED) if mode == "file" else _LAUNCHED)
        args, stdin = [sys.executable, str(script)], None
    proc = subprocess.run(args, input=stdin, capture_output=True, text=True, cwd=tmp_path, env=env, timeout=300)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["h"] == [0.1, 0.2]  # the stand-in's numbers, from whichever process ran them
    assert "Traceback" not in proc.stderr
    pool = min(os.cpu_count() or 1, 2)
    if mode in ("stdin", "unguarded file") and pool > 1:
        assert out["workers"] == 1
        (message,) = out["warnings"]  # said once
        assert message.startswith("softridge.sweep: cannot run on 2 worker processes: ")
        assert ("standard input" in message) == (mode == "stdin")
    else:
        assert out["workers"] == pool and out["warnings"] == []


def test_a_zarr_output_without_zarr_is_refused_before_the_sweep(tmp_path, monkeypatch, capsys):
    from softridge.cli import main

    if importlib.util.find_spec("zarr") is not None:
        pytest.skip("zarr is installed: .zarr is a valid output here")
    _forbid_compute(monkeypatch)
    cfg = tmp_path / "c.toml"
    cfg.write_text(TOML + 'out = "r.zarr"\n')
    assert main(["sweep", str(cfg), "--quiet"]) == 2
    assert f"out: writing '{tmp_path / 'r.zarr'}' (a .zarr store) needs the zarr package" in capsys.readouterr().err
