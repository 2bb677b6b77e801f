"""Determinism (issue 7, item 5): the same inputs give bit-identical results.

Everything here calls the uncached entry points (`solve_ridge`, `beta`, `linear.beta_hat`)
directly — not the session-memoised `solve` fixture nor the cache behind `beta_value` —
so a second call recomputes from scratch. One subprocess run checks that a fresh process
(new JIT compilation, new random state) reproduces the in-process numbers to the bit.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import softridge
from softridge import linear

SCENE = dict(s=1.0, theta_s=120.0, resolution="coarse")
N = (0.25, 0.5)


def _digest(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a, dtype=np.float64).tobytes()).hexdigest()


@pytest.fixture(scope="module")
def two_solves():
    a = softridge.solve_ridge(**SCENE)
    b = softridge.solve_ridge(**SCENE)
    return a, b


def test_solve_ridge_twice_is_bit_identical(two_solves):
    a, b = two_solves
    assert a is not b and a.displacement is not b.displacement
    assert np.array_equal(a.displacement, b.displacement)
    assert np.array_equal(a.pressure, b.pressure)
    assert np.array_equal(a.previous_displacement, b.previous_displacement)
    assert a.ridge_height == b.ridge_height
    assert a.tip_angle == b.tip_angle and a.error_estimate == b.error_estimate
    assert a.level_ridge_heights == b.level_ridge_heights
    assert a.newton_iterations == b.newton_iterations and a.residual_history == b.residual_history
    assert a.continuation_loads == b.continuation_loads


def test_beta_is_bit_identical(two_solves):
    a, b = two_solves
    first = softridge.beta(1.0, 120.0, N, solution=a)
    again = softridge.beta(1.0, 120.0, N, solution=a)  # the same solution twice
    other = softridge.beta(1.0, 120.0, N, solution=b)  # an independent solve
    for r in (again, other):
        assert r.beta == first.beta
        assert r.error_estimate == first.error_estimate and r.error_parts == first.error_parts
        assert r.beta_linear == first.beta_linear and r.beta_hat_inf == first.beta_hat_inf


def test_linear_beta_hat_is_bit_identical():
    s = np.geomspace(1e-3, 1e4, 8)[:, None]
    n = np.array([0.1, 0.25, 0.5, 0.75, 0.9])[None, :]
    x = np.asarray(linear.beta_hat(s, n, 1.0))
    y = np.asarray(linear.beta_hat(s.copy(), n.copy(), 1.0))
    assert np.all(np.isfinite(x)) and np.array_equal(x, y)
    assert float(linear.beta_hat(1.0, 0.25, 1.0)) == float(linear.beta_hat(1.0, 0.25, 1.0))


_CHILD = """
import hashlib, json, numpy as np, softridge
softridge.enable_x64()
sol = softridge.solve_ridge(1.0, 120.0, resolution="coarse")
res = softridge.beta(1.0, 120.0, [0.25, 0.5], solution=sol)
digest = hashlib.sha256(np.ascontiguousarray(sol.displacement, dtype=np.float64).tobytes()).hexdigest()
print(json.dumps({"ridge_height": sol.ridge_height.hex(), "displacement": digest,
                  "beta": [b.hex() for b in res.beta]}))
"""


def test_fresh_process_reproduces_the_bits(two_solves):
    a, _ = two_solves
    res = softridge.beta(1.0, 120.0, N, solution=a)
    env = dict(os.environ, JAX_ENABLE_X64="1")
    proc = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True, env=env, timeout=120,
                          check=True)
    child = json.loads(proc.stdout.strip().splitlines()[-1])
    assert child["ridge_height"] == a.ridge_height.hex()
    assert child["displacement"] == _digest(a.displacement)
    assert child["beta"] == [b.hex() for b in res.beta]
