"""The landing page's quick start (docs/index.md), as printed, in a fresh Python process.

It reads the page's source, not the built site, so it runs with the rest of the suite
(tests/test_docs.py needs `make docs` first). The process loads the kernels the session
compiled from the session's compilation cache (tests/conftest.py), as a user's second
run would load them from theirs: what it checks is that the code runs and its numbers.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from conftest import SESSION_CACHE_ENV

INDEX = Path(__file__).resolve().parents[1] / "docs" / "index.md"


def test_quick_start_runs():
    """The quick start runs and gives h_r/H at γ_s/GH = 1, θ_S = 120° of the README."""
    text = INDEX.read_text(encoding="utf-8")
    code = re.search(r"## Quick start.*?```python\n(.*?)```", text, re.S).group(1)
    assert len(code.strip().splitlines()) <= 10, "the quick start is longer than 10 lines"
    env = dict(os.environ, JAX_PLATFORMS="cpu", JAX_COMPILATION_CACHE_DIR=os.environ[SESSION_CACHE_ENV],
               JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS="0", JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES="-1")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=240, env=env,
                         cwd=tempfile.gettempdir())
    assert run.returncode == 0, run.stderr[-3000:]
    first = run.stdout.split()
    assert float(first[0]) == pytest.approx(0.16513, abs=2e-4)  # h_r/H at γ_s/GH = 1, θ_S = 120°
