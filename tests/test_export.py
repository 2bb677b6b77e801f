"""Export of a solution's mesh and fields to VTU, read back by meshio."""

import meshio
import numpy as np
import pytest

import softridge
from softridge.export import write_solution


@pytest.fixture(scope="module")
def sol(solve):
    return solve(1.0, 120.0, resolution="coarse")


def test_vtu_round_trip_holds_the_deformed_mesh_and_fields(sol, tmp_path):
    fields = softridge.dissipation_fields(sol, 0.25)
    files = write_solution(sol, tmp_path / "ridge.vtu", fields=fields)
    assert [f.name for f in files] == ["ridge.vtu", "ridge_dissipation.vtu"]
    m = meshio.read(files[0])
    assert m.cells[0].type == "triangle6" and m.cells[0].data.shape == sol.mesh.elements.shape
    np.testing.assert_array_equal(m.cells[0].data, sol.mesh.elements)
    np.testing.assert_allclose(m.points[:, :2], sol.mesh.nodes + sol.displacement, rtol=0, atol=1e-15)
    np.testing.assert_allclose(m.point_data["displacement"][:, :2], sol.displacement, rtol=0, atol=0)
    np.testing.assert_allclose(m.point_data["pressure"][: sol.mesh.n_vertices], sol.pressure, rtol=0, atol=0)
    det = m.cell_data["det_F"][0]
    assert det.shape == (sol.mesh.n_elements,)
    assert np.abs(det - 1.0).max() < 0.05  # Taylor–Hood: weakly incompressible (measured: 3.6e-2 at coarse)
    cloud = meshio.read(files[1])
    np.testing.assert_allclose(cloud.point_data["dissipation_density"], np.ravel(fields.dissipation_density))
    assert cloud.points.shape[0] == np.size(fields.X)


def test_wrong_suffix_is_refused_before_writing(sol, tmp_path):
    with pytest.raises(ValueError, match=r"^path must end in \.vtu or \.xdmf, got"):
        write_solution(sol, tmp_path / "ridge.csv")
    assert not list(tmp_path.iterdir())


def test_cli_export_writes_what_meshio_reads(sol, tmp_path, capsys):
    from softridge.cli import main

    npz = sol.save(tmp_path / "ridge.npz")
    assert main(["export", str(npz), str(tmp_path / "ridge.vtu"), "--n", "0.25"]) == 0
    assert meshio.read(tmp_path / "ridge.vtu").points.shape[0] == sol.mesh.n_nodes
    assert "dissipation_density" in meshio.read(tmp_path / "ridge_dissipation.vtu").point_data
    assert main(["export", str(npz), str(tmp_path / "ridge.txt")]) == 2
    assert "path must end in .vtu or .xdmf" in capsys.readouterr().err
    assert main(["export", str(tmp_path / "missing.npz"), str(tmp_path / "a.vtu")]) == 2


def test_version():
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "softridge.cli", "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == f"softridge {softridge.__version__}"
