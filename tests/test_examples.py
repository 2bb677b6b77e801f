"""The examples that make tables and data files: what their notebooks computed (conftest.py's
`example_notebook`, quick mode) is what they promise."""

import pytest


def test_dissipation_tables_example(example_notebook):
    res = example_notebook("dissipation_tables").result  # the notebook's quick settings (QUICK_SETTINGS)
    assert res["n"] == [0.25] and res["resolution"] == "coarse"
    rows = res["scans"]["120.0"]
    assert len(rows) == 3 and all(r["beta"][0] > 0 for r in rows)
    assert res["beta_min"]["120.0"][0]["beta_min"] > 0
    assert len(res["gent"]["slopes"]) == 1 and res["gent"]["slopes"][0] < 0  # Gent β falls for thin layers


def test_synthetic_data_example(example_notebook):
    import softridge

    example_notebook("make_synthetic_data")
    data = softridge.load_beta_data(example_notebook.run_dir / "out" / "synthetic_beta_gent.csv")
    assert data.synthetic and len(data) == 2  # quick mode: two points
    assert data.H is not None and data.H[0] == pytest.approx(36e-6)  # s = 1 at G = 1 kPa, γ_s = 36 mN/m
