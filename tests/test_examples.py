"""The examples run as scripts with small settings (so they cannot rot), and write what they promise."""

import importlib.util
import json
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).parents[1] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_dissipation_tables_example(tmp_path):
    ex = _load("dissipation_tables")
    res = ex.main(out=tmp_path, **ex.QUICK_SETTINGS)  # what its notebook computes in quick mode
    saved = json.loads((tmp_path / "dissipation_tables.json").read_text())
    assert saved["n"] == [0.25]
    rows = saved["scans"]["120.0"]
    assert all("beta" in r for r in rows)
    assert res["beta_min"]["120.0"][0]["beta_min"] > 0
    assert len(res["gent"]["slopes"]) == 1 and res["gent"]["slopes"][0] < 0  # Gent β falls for thin layers
    assert "β_min" in (tmp_path / "dissipation_tables.md").read_text()


def test_synthetic_data_example(tmp_path):
    import softridge

    ex = _load("make_synthetic_data")
    path = ex.main(out=tmp_path / "synthetic.csv", resolution="coarse", count=3)
    data = softridge.load_beta_data(path)
    assert data.synthetic and len(data) == 3
    assert data.H is not None and data.H[0] == pytest.approx(36e-6)  # s = 1 at G = 1 kPa, γ_s = 36 mN/m
