"""`compilation.traced_once`: the lowered modules of the Newton kernels kept across processes.

In-process tests point its directory at a temporary one (JAX's own persistent cache stays
off, as conftest.py sets it); one subprocess pair checks a real solve end to end.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from softridge import compilation


@pytest.fixture
def kept(monkeypatch, tmp_path):
    """traced_once keeps its modules in tmp_path/exported."""
    where = tmp_path / "exported"
    monkeypatch.setattr(compilation, "exported_directory", lambda: where)
    return where


def _counted():
    """A kernel with a pytree argument and a static one, counting its traces."""
    traces = []

    def kernel(x, pair, *, power: int):
        traces.append(x.shape)
        return pair[0] * x**power + pair[1]

    return kernel, traces


def test_same_values_as_jit_and_one_trace_per_shape(kept):
    kernel, traces = _counted()
    once = compilation.traced_once(kernel, static_argnames=("power",))
    x = np.linspace(0.0, 1.0, 5)
    pair = (jnp.float64(2.0), 0.5)
    expected = jax.jit(kernel, static_argnames=("power",))(x, pair, power=3)
    traces.clear()
    for _ in range(3):
        np.testing.assert_array_equal(once(x, pair, power=3), expected)
    assert traces == [(5,)]  # exported once, then its module is what runs
    once(np.zeros(7), pair, power=3)
    once(x, pair, power=2)
    assert traces == [(5,), (7,), (5,)] and len(list(kept.iterdir())) == 3


def test_a_later_process_loads_instead_of_tracing(kept):
    kernel, traces = _counted()
    x = np.linspace(0.0, 1.0, 5)
    first = compilation.traced_once(kernel, static_argnames=("power",))(x, (1.5, 0.5), power=2)
    assert traces == [(5,)]
    kernel, traces = _counted()  # the same function as a new process defines it (JAX caches by object)
    later = compilation.traced_once(kernel, static_argnames=("power",))
    np.testing.assert_array_equal(later(x, (1.5, 0.5), power=2), first)
    assert traces == []


def test_a_damaged_file_is_exported_again(kept):
    kernel, traces = _counted()
    x = np.arange(4.0)
    value = compilation.traced_once(kernel, static_argnames=("power",))(x, (1.0, 1.0), power=2)
    (path,) = kept.iterdir()
    path.write_bytes(path.read_bytes()[:40])  # a write cut short by a kill
    kernel, traces = _counted()
    again = compilation.traced_once(kernel, static_argnames=("power",))
    np.testing.assert_array_equal(again(x, (1.0, 1.0), power=2), value)
    assert traces == [(4,)] and len(path.read_bytes()) > 40


def test_an_unwritable_directory_still_computes(monkeypatch, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setattr(compilation, "exported_directory", lambda: blocker / "exported")
    kernel, _ = _counted()
    once = compilation.traced_once(kernel, static_argnames=("power",))
    np.testing.assert_array_equal(once(np.arange(3.0), (2.0, 0.0), power=1), [0.0, 2.0, 4.0])


def test_off_is_plain_jit(monkeypatch):
    monkeypatch.setattr(compilation, "exported_directory", lambda: None)
    kernel, traces = _counted()
    once = compilation.traced_once(kernel, static_argnames=("power",))
    assert float(once(jnp.ones(2), (3.0, 1.0), power=2)[0]) == 4.0 and traces == [(2,)]


# JAX's names of the traces of the Newton kernels (softridge.blockwise)
NEWTON_KERNELS = {"block_forces", "block_hessians", "block_hessian_vector_products", "block_strain_margin"}

_SOLVE = r"""
import json, sys
from jax._src import monitoring
import softridge, softridge.ridge
traced = []
def on_duration(event, duration, **kw):
    if event == "/jax/core/compile/jaxpr_trace_duration":
        traced.append(kw.get("fun_name"))
monitoring.register_event_duration_secs_listener(on_duration)
softridge.enable_x64()
softridge.enable_compilation_cache(sys.argv[1])
sol = softridge.solve_ridge(1.0, 120.0, resolution="coarse")
print(json.dumps({"ridge_height": sol.ridge_height.hex(), "traced": traced}))
"""


def test_a_cold_solve_traces_no_newton_kernel_the_first_process_traced(tmp_path, solve):
    env = {k: v for k, v in os.environ.items() if k != "SOFTRIDGE_COMPILATION_CACHE"}
    runs = [json.loads(subprocess.run([sys.executable, "-c", _SOLVE, str(tmp_path)], env=env, check=True,
                                      capture_output=True, text=True).stdout.splitlines()[-1]) for _ in range(2)]
    kernels = NEWTON_KERNELS
    assert kernels <= set(runs[0]["traced"])
    assert not kernels & set(runs[1]["traced"]), runs[1]["traced"]
    # and the same numbers to the bit as this process, which has the cache off
    assert {r["ridge_height"] for r in runs} == {solve(1.0, 120.0, "coarse").ridge_height.hex()}


def test_bucket_pads_at_most_a_quarter():
    sizes = np.arange(1, 20_000)
    buckets = np.array([compilation.bucket(int(n)) for n in sizes])
    assert (buckets >= sizes).all() and (buckets <= 1.25 * sizes + 3).all()
    assert len(set(buckets[sizes >= 1000])) <= 4 * 5  # four per factor 2, from 1e3 to 2e4
    assert compilation.bucket(0) == 0


def test_scenes_on_any_mesh_share_the_compiled_beta_gradient(solve):
    """The coarse and the default mesh of (1, 120°) (1 325 and 4 817 nodes: two node buckets)
    on the same 23 lines, then a thicker coarse scene on 19 lines (one line-count bucket with
    23): the β gradient is traced once — it sees F on the lines, not the mesh."""
    from jax._src import monitoring

    from softridge.compilation import bucket
    from softridge.dissipation import beta_from_displacement, line_sampling
    from softridge.sensitivity import beta_value_and_gradient

    sols = [solve(1.0, 120.0, "coarse"), solve(1.0, 120.0, "default"), solve(3.1622776601683795, 120.0, "coarse")]
    samplings = [line_sampling(sol, "coarse") for sol in sols]
    assert bucket(sols[0].mesh.n_nodes, per_octave=2) != bucket(sols[1].mesh.n_nodes, per_octave=2)
    assert samplings[0].X.shape == samplings[1].X.shape != samplings[2].X.shape
    traced = []

    def on_duration(event, duration, **kw):
        if event == "/jax/core/compile/jaxpr_trace_duration" and kw.get("fun_name") == "_beta_value_and_grad":
            traced.append(1)

    monitoring.register_event_duration_secs_listener(on_duration)
    try:
        values = [beta_value_and_gradient(sol, ls, 0.25)[0] for sol, ls in zip(sols, samplings, strict=True)]
    finally:
        monitoring.unregister_event_duration_listener(on_duration)
    assert len(traced) <= 1, traced
    for sol, ls, value in zip(sols, samplings, values, strict=True):
        direct = float(beta_from_displacement(sol.displacement, ls, sol.s, sol.scene.gamma_ratio, 0.25))
        assert value == pytest.approx(direct, rel=1e-12)


def test_every_mesh_shares_the_compiled_newton_kernels():
    """A coarse scene and a default one of another thickness (different meshes on every
    level, 152 to 2 560 elements): the second solve traces none of the four Newton kernels
    the first one traced (they see one block of elements at a time, softridge.blockwise),
    and its equilibrium is one of the whole-mesh residual, jax.grad of 𝒰."""
    from jax._src import monitoring

    from softridge.assembly import discretize
    from softridge.energy import residual
    from softridge.ridge import solve_ridge
    from softridge.scene import as_scene

    traced = []

    def on_duration(event, duration, **kw):
        if event == "/jax/core/compile/jaxpr_trace_duration" and kw.get("fun_name") in NEWTON_KERNELS:
            traced.append(kw["fun_name"])

    first = solve_ridge(as_scene(1.0, 120.0), resolution="coarse")
    monitoring.register_event_duration_secs_listener(on_duration)
    try:
        sol = solve_ridge(as_scene(100.0, 120.0), resolution="default")
    finally:
        monitoring.unregister_event_duration_listener(on_duration)
    assert traced == [], traced
    assert sol.level_dofs[0] not in first.level_dofs and sol.level_dofs[-1] != first.level_dofs[-1]
    disc = discretize(sol.mesh)
    z = disc.reduce(sol.displacement, sol.pressure)
    r = np.asarray(residual(z, disc.arrays, sol.material, sol.s, sol.scene.gamma_ratio, n_full=disc.n_full))
    assert np.linalg.norm(r) < 1e-9 * 0.5 * sol.s * sol.scene.gamma_ratio
