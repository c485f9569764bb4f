"""to_pyvista and from_pyvista (skipped where pyvista is not installed)."""
from __future__ import annotations

import numpy as np
import pytest

import cylacc

pv = pytest.importorskip("pyvista", reason="pyvista is not installed in this environment")


def test_to_pyvista_gives_the_world_mesh_and_fields(rotor):
    grid = rotor.to_pyvista(frame=3)
    assert grid.n_cells == rotor.cell_count and grid.n_points == rotor.vertex_count
    assert set(grid.celltypes) == {pv.CellType.HEXAHEDRON}
    np.testing.assert_array_equal(grid.cell_connectivity.reshape(-1, 8), rotor.hexahedra)
    np.testing.assert_array_equal(grid.point_data["pressure"], rotor.field("pressure", 3))
    assert grid.volume > 0


def test_from_pyvista_bakes_the_hexbeam_which_locates_probes_and_renders(tmp_path):
    from pyvista import examples

    beam = examples.load_hexbeam()
    archive = cylacc.from_pyvista(beam, tmp_path / "beam.cylacc", structures="all")
    assert archive.cell_count == beam.n_cells
    assert {"sample_point_scalars", "VTKorigID", "sample_cell_scalars"} <= set(archive.fields)
    assert cylacc.validate(archive.path, exact=True, oracle=1000)["ok"] is True
    centres = np.asarray(beam.cell_centers().points)
    found = archive.locate(centres)
    assert (found.cells >= 0).all()
    values = archive.probe(np.asarray(beam.points), "sample_point_scalars")
    np.testing.assert_allclose(values, beam.point_data["sample_point_scalars"], rtol=1e-6)
    image, stats = archive.render(device="cpu", size=(40, 40), field="sample_point_scalars")
    assert image.shape == (40, 40, 4) and image[..., 3].max() > 0
    back = archive.to_pyvista()
    np.testing.assert_allclose(back.points, beam.points, atol=1e-6)


def test_from_pyvista_refuses_cells_that_are_not_hexahedra(tmp_path):
    tetra = pv.UnstructuredGrid({pv.CellType.TETRA: np.array([[0, 1, 2, 3]])},
                                np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]))
    with pytest.raises(cylacc.Error, match="VTK_HEXAHEDRON"):
        cylacc.from_pyvista(tetra, tmp_path / "t.cylacc")
