"""Faults: a sweep killed at any moment of its cache writes loses no finished scene and leaves
nothing a rerun trusts; a full disk or a read-only cache directory is a clear error (exit 2
from the command line, naming the directory) that corrupts nothing.

The static solve is a stand-in (the s = 1 coarse solution moved to each scene, h_r = s/10):
what is tested is the cache, so a scene costs a file write, not a solve."""

import dataclasses
import errno
import hashlib
import importlib
import io
import json
import math
import os
import re
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

import softridge
from softridge.errors import CacheWriteError
from softridge.resolution import get_resolution

cache_module = importlib.import_module("softridge.cache")
ridge_module = importlib.import_module("softridge.ridge")

S = [round(float(x), 6) for x in np.geomspace(0.1, 10.0, 12)]
THETA = 120.0
KW = dict(outputs="ridge_height", resolution="coarse", workers=1, progress=False)


def _key(s):
    return cache_module.scene_key(softridge.as_scene(s, THETA), get_resolution("coarse"), softridge.__version__)


@pytest.fixture
def standin(solve, monkeypatch):
    """The stand-in solve; ``calls`` lists the s it was asked for. A warm start must be handed
    the neighbour's own solution (a solution file mixed up with another would fail here)."""
    template = solve(1.0, THETA)
    calls = []

    def fake(scene, *args, initial_guess=None, **kwargs):
        if initial_guess is not None:
            assert initial_guess.ridge_height == 0.1 * initial_guess.scene.s < 0.1 * scene.s
        calls.append(scene.s)
        return dataclasses.replace(template, scene=scene, ridge_height=0.1 * scene.s)

    monkeypatch.setattr(ridge_module, "solve_ridge", fake)
    return types.SimpleNamespace(calls=calls, template=template)


def _committed(root: Path) -> set:
    """The s whose outputs file is complete and self-consistent, checked here independently."""
    done = set()
    for s in S:
        path = root / f"{_key(s)}.json"
        if not path.exists():
            continue
        record = json.loads(path.read_bytes())  # a committed file always parses: never half written
        body = json.dumps(record["outputs"], sort_keys=True).encode()
        assert record["sha256"] == hashlib.sha256(body).hexdigest()
        assert record["outputs"]["ridge_height"] == 0.1 * s
        done.add(s)
    return done


def _poison_temporaries(root: Path, template) -> list:
    """Turn every leftover temporary file into a *valid-looking* entry with wrong numbers
    (h_r = 999): a rerun that trusted one would show it."""
    temps = sorted(p for p in root.glob("*.tmp") if not p.name.startswith("."))
    for tmp in temps:
        key = tmp.name.split(".")[0]
        assert len(key) == 32 and (".json." in tmp.name or ".npz." in tmp.name), tmp.name
        if ".json." in tmp.name:
            outputs = {"ridge_height": 999.0, "ridge_height_error": 0.0, "tip_angle": 0.0, "dofs": 0,
                       "solve_time": 0.0, "newton_iterations": 0, "warm_start": False}
            body = json.dumps(outputs, sort_keys=True)
            tmp.write_text(json.dumps({"format": cache_module.CACHE_FORMAT, "outputs": outputs,
                                       "sha256": hashlib.sha256(body.encode()).hexdigest(),
                                       "solution_sha256": None}))
        else:
            buf = io.BytesIO()
            dataclasses.replace(template, ridge_height=999.0).save(buf)
            tmp.write_bytes(buf.getvalue())
    return temps


def _check_rerun(root: Path, standin, reference) -> None:
    """The rerun takes every committed scene from the cache, computes exactly the others, and
    gives the uninterrupted run's numbers; afterwards every entry is whole."""
    done = _committed(root)
    _poison_temporaries(root, standin.template)
    standin.calls.clear()
    ds = softridge.sweep(S, THETA, cache_dir=root, **KW)
    assert ds.attrs["from_cache"] == len(done) and ds.attrs["solved"] == len(S) - len(done)
    assert sorted(standin.calls) == sorted(set(S) - done)  # no finished scene lost, none computed twice
    np.testing.assert_array_equal(ds.ridge_height.values, reference.ridge_height.values)
    assert np.all(ds.converged.values == 1)
    assert _committed(root) == set(S)
    for s in S:
        sol = softridge.cached_solution(s, THETA, resolution="coarse", cache_dir=root)
        assert sol is not None and sol.scene.s == s and sol.ridge_height == 0.1 * s


@pytest.fixture
def reference(standin, tmp_path):
    ds = softridge.sweep(S, THETA, cache_dir=tmp_path / "reference", **KW)
    assert ds.attrs["solved"] == len(S)
    np.testing.assert_array_equal(ds.ridge_height.values[:, 0], [0.1 * s for s in S])
    standin.calls.clear()
    return ds


# --------------------------------------------------------------------------- killed during cache writes

_DRIVER = r'''
"""Fork children that run the sweep and SIGKILL them: at random moments, or from a hook at a
given file operation of the cache (children only write files: no JAX runs after the fork)."""
import dataclasses, json, os, random, signal, sys, time, warnings
warnings.simplefilter("ignore")  # JAX's warning about fork: the children run no JAX
import softridge, softridge.cache as cache, softridge.ridge as ridge
from softridge.solution import RidgeSolution

template = RidgeSolution.load(os.environ["SOFTRIDGE_TEST_TEMPLATE"])
ridge.solve_ridge = lambda scene, *a, **k: dataclasses.replace(template, scene=scene, ridge_height=0.1 * scene.s)
S = json.loads(os.environ["SOFTRIDGE_TEST_S"])


class Hook:
    """cache.py's `os`, killing this process at the k-th write (half written) or rename."""

    def __init__(self, phase, k):
        self.phase, self.k, self.n = phase, k, 0

    def __getattr__(self, name):
        return getattr(os, name)

    def write(self, fd, data):
        if self.phase == "mid-write":
            self.n += 1
            if self.n == self.k:
                os.write(fd, bytes(data[: len(data) // 2]))
                os.kill(os.getpid(), signal.SIGKILL)
        return os.write(fd, data)

    def replace(self, src, dst):
        if self.phase in ("before-rename", "after-rename"):
            self.n += 1
            if self.n == self.k and self.phase == "before-rename":
                os.kill(os.getpid(), signal.SIGKILL)
            os.replace(src, dst)
            if self.n == self.k:
                os.kill(os.getpid(), signal.SIGKILL)
            return None
        return os.replace(src, dst)


def child(root, hook):
    try:
        if hook is not None:
            cache.os = Hook(*hook)
        softridge.sweep(S, 120.0, outputs="ridge_height", resolution="coarse", cache_dir=root, workers=1,
                        progress=False)
    finally:
        os._exit(0)


def trial(root, delay=None, hook=None, patience=60.0):
    """A child that is not killed on purpose and has not finished after `patience` seconds hung
    (as in a lock left held by an earlier kill): it is killed and reported, not waited for."""
    pid = os.fork()
    if pid == 0:
        child(root, hook)
    if delay is not None:
        time.sleep(delay)
        os.kill(pid, signal.SIGKILL)
    start, hung = time.perf_counter(), False
    while not (done := os.waitpid(pid, os.WNOHANG))[0]:
        if time.perf_counter() - start > patience:
            os.kill(pid, signal.SIGKILL)
            hung = True
        time.sleep(0.002)
    status = done[1]
    return {"root": root, "delay": delay, "hook": hook, "killed": os.WIFSIGNALED(status) and not hung, "hung": hung}


plan = json.loads(os.environ["SOFTRIDGE_TEST_PLAN"])
out, base = [], plan["base"]
softridge.sweep(S, 120.0, outputs="ridge_height", resolution="coarse", cache_dir=os.path.join(base, "warm-up"),
                workers=1, progress=False)  # here, before any fork: every import done once
whole = float("inf")
for i in range(3):  # whole runs in a child: how long the kills may wait (the fastest: a busy machine varies)
    t0 = time.perf_counter()
    trial(os.path.join(base, f"timing{i}"))
    whole = min(whole, time.perf_counter() - t0)
rng = random.Random(plan["seed"])
killed = tries = 0
while killed < plan["random_kills"] and tries < 4 * plan["random_kills"]:
    # a child that finished before its kill is drawn again: the kills must land inside the sweep
    t = trial(os.path.join(base, f"random{tries}"), delay=rng.uniform(0.05, 0.8) * whole)
    tries += 1
    killed += t["killed"]
    out.append(t)
for i, hook in enumerate(plan["hooks"]):
    out.append(trial(os.path.join(base, f"hook{i}"), hook=hook))
print(json.dumps({"whole_run_s": whole, "trials": out}))
'''

# (phase, k): the k-th write (half of it written) or rename of the cache's files. Scene j (0-based)
# writes its solution (write/rename 2j+1), then its outputs (2j+2): the outputs rename commits it.
HOOKS = [("mid-write", 1), ("mid-write", 2), ("mid-write", 6), ("before-rename", 1), ("before-rename", 2),
         ("before-rename", 5), ("before-rename", 6), ("after-rename", 1), ("after-rename", 2), ("after-rename", 5),
         ("after-rename", 6)]


def _expected_committed(phase, k):
    completed = k if phase == "after-rename" else k - 1  # renames done before the kill
    return completed // 2


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the kill driver forks")
def test_kills_during_cache_writes_lose_no_finished_scene(standin, reference, tmp_path):
    template = standin.template.save(tmp_path / "template.npz")
    plan = {"base": str(tmp_path), "seed": 17, "random_kills": 20, "hooks": HOOKS}
    env = dict(os.environ, SOFTRIDGE_TEST_TEMPLATE=str(template), SOFTRIDGE_TEST_S=json.dumps(S),
               SOFTRIDGE_TEST_PLAN=json.dumps(plan))
    proc = subprocess.run([sys.executable, "-c", _DRIVER], capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    trials = report["trials"]
    assert not [t for t in trials if t["hung"]], "a sweep forked after a killed one hung"
    partial = mid_file = 0
    for t in trials:
        root = Path(t["root"])
        if not root.exists():  # killed before the cache directory was made
            root.mkdir()
        done = _committed(root)
        temps = list(root.glob("*.tmp"))
        if t["hook"] is not None:
            phase, k = t["hook"]
            assert t["killed"], f"the hook {t['hook']} did not fire"
            assert len(done) == _expected_committed(phase, k), t
            assert bool(temps) == (phase != "after-rename"), (t, temps)  # a kill mid-file leaves its temporary
        else:
            partial += 0 < len(done) < len(S)
            mid_file += bool(temps)
        _check_rerun(root, standin, reference)
    # the random kills (20, at 5–80 % of the fastest whole run) landed half-way through the sweep, some
    # inside a file; a child the kill missed was drawn again, at most 4 × as many tries
    assert sum(t["killed"] for t in trials if t["hook"] is None) == plan["random_kills"]
    # at least a quarter of them stopped the sweep half-way (the hooks above kill inside a file
    # at each phase deterministically; how many random kills land inside one depends on the
    # machine's speed)
    assert partial >= 5, (partial, mid_file, report["whole_run_s"])


def test_a_sweep_without_a_bar_makes_no_tqdm(standin, monkeypatch, tmp_path, capsys):
    """Even a disabled tqdm takes tqdm's process-shared lock, which a process killed while
    holding it leaves held for every later fork: without a bar, tqdm is not imported at all."""
    with monkeypatch.context() as m:
        m.setitem(sys.modules, "tqdm.auto", None)  # importing it raises
        ds = softridge.sweep(S[:3], THETA, cache_dir=tmp_path / "quiet", **KW)
    assert ds.attrs["solved"] == 3 and capsys.readouterr().err == ""
    softridge.sweep(S[:3], THETA, cache_dir=tmp_path / "shown", **(KW | {"progress": True}))
    err = capsys.readouterr().err
    assert "softridge sweep: 100%" in err and "3/3" in err


def test_a_solution_file_newer_than_its_outputs_file_is_not_trusted(standin, reference, tmp_path):
    """The state a kill between the two renames of a re-store leaves: the outputs stay valid,
    the mismatched solution is not used and is solved again only when an output needs it."""
    import shutil

    root = tmp_path / "cache"
    shutil.copytree(tmp_path / "reference", root)
    key = _key(S[3])
    buf = io.BytesIO()
    dataclasses.replace(standin.template, scene=softridge.as_scene(S[3], THETA), ridge_height=5.0).save(buf)
    (root / f"{key}.npz").write_bytes(buf.getvalue())  # a different (valid) solution file
    ds = softridge.sweep(S, THETA, cache_dir=root, **KW)
    assert ds.attrs["from_cache"] == len(S) and standin.calls == []  # the outputs were kept
    assert softridge.cached_solution(S[3], THETA, resolution="coarse", cache_dir=root) is None
    assert _committed(root) == set(S)  # looking it up did not throw the valid outputs away
    ds = softridge.sweep(S, THETA, cache_dir=root, **(KW | {"outputs": ("ridge_height", "profile")}))
    assert standin.calls == [S[3]]  # profile needs the solutions: only S[3]'s is solved again
    assert softridge.cached_solution(S[3], THETA, resolution="coarse", cache_dir=root).ridge_height == 0.1 * S[3]


# --------------------------------------------------------------------------- disk full, read-only directory


class _FullDisk:
    """cache.py's `os` on a disk that fills up at the n-th write (half of it written)."""

    def __init__(self, at):
        self.at, self.n = at, 0

    def __getattr__(self, name):
        return getattr(os, name)

    def write(self, fd, data):
        self.n += 1
        if self.n >= self.at:
            os.write(fd, bytes(data[: len(data) // 2]))
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return os.write(fd, data)


def test_disk_full_is_a_clear_error_and_corrupts_nothing(standin, reference, monkeypatch, tmp_path):
    root = tmp_path / "cache"
    disk = _FullDisk(at=5)  # the third scene's solution file
    monkeypatch.setattr(cache_module, "os", disk)
    message = rf"^cache_dir: cannot write the entry {_key(S[2])} to '{re.escape(str(root))}': No space left on device$"
    with pytest.raises(CacheWriteError, match=message):
        softridge.sweep(S, THETA, cache_dir=root, **KW)
    assert standin.calls == S[:3]
    disk.at = math.inf  # space again
    assert list(root.glob("*.tmp")) == []  # the half-written file was removed
    assert _committed(root) == set(S[:2])  # the finished scenes are whole
    _check_rerun(root, standin, reference)


def test_disk_full_from_the_command_line_exits_2_naming_the_directory(standin, monkeypatch, tmp_path, capsys):
    from softridge.cli import main

    cfg = tmp_path / "full.toml"
    cfg.write_text(f"s = {S[:3]}\ntheta_s = [120.0]\noutputs = ['ridge_height']\nresolution = 'coarse'\n"
                   "workers = 1\ncache_dir = 'c'\n")
    monkeypatch.setattr(cache_module, "os", _FullDisk(at=1))
    assert main(["sweep", str(cfg), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"softridge: error: cache_dir: cannot write the entry {_key(S[0])} to '{tmp_path / 'c'}'")
    assert "No space left on device" in err and "Traceback" not in err
    # no entry, nor half of one: only the (empty) file of the scenes' locks
    assert [(p.name, p.stat().st_size) for p in (tmp_path / "c").iterdir()] == [(cache_module.LOCKS, 0)]
    assert not (tmp_path / "full.nc").exists()


class _ReadOnly:
    """cache.py's `tempfile` in a read-only directory."""

    def __getattr__(self, name):
        import tempfile

        return getattr(tempfile, name)

    def mkstemp(self, *args, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))


def test_a_read_only_cache_is_refused_before_any_solve_and_left_as_it_was(standin, reference, monkeypatch,
                                                                          tmp_path, capsys):
    from softridge.cli import main

    root = tmp_path / "reference"
    before = {p.name: p.read_bytes() for p in root.iterdir()}
    monkeypatch.setattr(cache_module, "tempfile", _ReadOnly())
    ds = softridge.sweep(S, THETA, cache_dir=root, **KW)  # all cached: nothing to write, it works
    assert ds.attrs["from_cache"] == len(S) and standin.calls == []
    message = rf"^cache_dir: cannot write to the cache directory '{re.escape(str(root))}': Read-only file system$"
    with pytest.raises(CacheWriteError, match=message):
        softridge.sweep(S + [20.0], THETA, cache_dir=root, **KW)  # one new scene: refused before it
    assert standin.calls == []
    cfg = tmp_path / "ro.toml"
    cfg.write_text(f"s = {S + [20.0]}\ntheta_s = [120.0]\noutputs = ['ridge_height']\nresolution = 'coarse'\n"
                   "workers = 1\ncache_dir = 'reference'\n")
    assert main(["sweep", str(cfg), "--quiet"]) == 2
    assert capsys.readouterr().err.startswith(f"softridge: error: cache_dir: cannot write to the cache directory "
                                              f"'{root}': Read-only file system")
    assert standin.calls == [] and {p.name: p.read_bytes() for p in root.iterdir()} == before


def test_a_cache_directory_that_cannot_be_made_is_refused_before_any_solve(standin, tmp_path):
    (tmp_path / "afile").write_text("")
    root = tmp_path / "afile" / "cache"
    with pytest.raises(CacheWriteError, match=rf"^cache_dir: cannot write to the cache directory "
                                              rf"'{re.escape(str(root))}': Not a directory$"):
        softridge.sweep(S[:2], THETA, cache_dir=root, **KW)
    assert standin.calls == []


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="permissions do not bind root")
def test_a_really_read_only_directory(standin, reference, tmp_path):
    root = tmp_path / "reference"
    root.chmod(0o555)
    try:
        with pytest.raises(CacheWriteError, match=r"^cache_dir: cannot write to the cache directory .*Permission"):
            softridge.sweep(S + [20.0], THETA, cache_dir=root, **KW)
        assert softridge.sweep(S, THETA, cache_dir=root, **KW).attrs["from_cache"] == len(S)
    finally:
        root.chmod(0o755)
    assert standin.calls == []
