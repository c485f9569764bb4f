"""Cell-centred and vector fields through the Python module, held to VTK on the same foamToVTK
file: the stored values are VTK's reader's, a probe in constant mode gives the located cell's
value, the vertex-averaged field is vtkCellDataToPointData's, the axis-frame components are the
vector's projections, and cylacc-probe agrees bit for bit."""
from __future__ import annotations

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkCellCenters, vtkCellDataToPointData
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

from conftest import CAVITY, CAVITY_VTU, run_tool


def vtk_grid():
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(CAVITY_VTU))
    reader.Update()
    return reader.GetOutput()


def cell_centres(grid) -> np.ndarray:
    centres = vtkCellCenters()
    centres.SetInputData(grid)
    centres.Update()
    return vtk_to_numpy(centres.GetOutput().GetPoints().GetData()).astype(np.float64)


def test_cell_fields_read_back_as_vtk_reads_them(cavity):
    grid = vtk_grid()
    assert cavity.field_info == {"p": {"association": "cell", "components": 1},
                                 "U": {"association": "cell", "components": 3}}
    assert cavity.cell_count == grid.GetNumberOfCells()
    for name in ("p", "U"):
        want = vtk_to_numpy(grid.GetCellData().GetArray(name))
        got = cavity.field(name)
        assert got.dtype == np.float32 and got.shape == want.shape
        assert np.array_equal(got, want), name  # float32 as stored: to the last bit


def test_constant_probe_gives_the_cell_value_at_vtks_cell_centres(cavity):
    grid = vtk_grid()
    centres = cell_centres(grid)
    values = cavity.probe(centres, ["p", "U:x", "U:y", "U:z", "U:magnitude"], interpolation="constant")
    np.testing.assert_array_equal(cavity.locate(centres).cells, np.arange(len(centres)))
    p = vtk_to_numpy(grid.GetCellData().GetArray("p")).astype(np.float64)
    u = vtk_to_numpy(grid.GetCellData().GetArray("U")).astype(np.float64)
    np.testing.assert_array_equal(values[:, 0], p)
    np.testing.assert_array_equal(values[:, 1:4], u)
    np.testing.assert_array_equal(values[:, 4], np.sqrt((u * u).sum(axis=1)).astype(np.float32))


def test_vertex_average_is_vtk_cell_data_to_point_data(cavity):
    grid = vtk_grid()
    averaged = vtkCellDataToPointData()
    averaged.SetInputData(grid)
    averaged.Update()
    vertices = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    want_p = vtk_to_numpy(averaged.GetOutput().GetPointData().GetArray("p")).astype(np.float64)
    want_u = vtk_to_numpy(averaged.GetOutput().GetPointData().GetArray("U")).astype(np.float64)
    # Trilinear at a vertex is the vertex's value, up to the float (u, v, w) the predicate gives
    # a point on a corner (format/geometry/hex_predicate.h).
    got = cavity.probe(vertices, ["p", "U:x", "U:y", "U:z"])
    assert not np.isnan(got).any()
    np.testing.assert_allclose(got[:, 0], want_p, rtol=0, atol=1e-6 * np.abs(want_p).max())
    np.testing.assert_allclose(got[:, 1:], want_u, rtol=0, atol=1e-6 * np.abs(want_u).max())
    # The piecewise-constant field is another field: at the vertices it jumps between cells.
    constant = cavity.probe(vertices, "p", interpolation="constant")
    assert np.abs(constant - want_p).max() > 1e-2 * np.abs(want_p).max()


def test_axis_frame_components_are_the_vectors_projections(cavity):
    grid = vtk_grid()
    centres = cell_centres(grid)
    u = vtk_to_numpy(grid.GetCellData().GetArray("U")).astype(np.float64)
    frame = cavity.axis_frame
    local = (centres - frame["origin"]) @ np.stack([frame["e1"], frame["e2"], frame["e3"]]).T
    theta = np.arctan2(local[:, 1], local[:, 0])
    e_r = np.cos(theta)[:, None] * frame["e1"] + np.sin(theta)[:, None] * frame["e2"]
    e_t = -np.sin(theta)[:, None] * frame["e1"] + np.cos(theta)[:, None] * frame["e2"]
    got = cavity.probe(centres, ["U:radial", "U:tangential", "U:axial"], interpolation="constant")
    scale = np.abs(u).max()
    # The cylacc projection is taken at the cell's corner mean in float32 positions; VTK's cell
    # centre is the same point in double.
    np.testing.assert_allclose(got[:, 0], (u * e_r).sum(axis=1), rtol=0, atol=1e-5 * scale)
    np.testing.assert_allclose(got[:, 1], (u * e_t).sum(axis=1), rtol=0, atol=1e-5 * scale)
    np.testing.assert_allclose(got[:, 2], u @ frame["e3"], rtol=0, atol=1e-6 * scale)


def test_cylacc_probe_gives_the_modules_cell_field_values_bit_for_bit(cavity, tmp_path):
    rng = np.random.default_rng(5)
    points = rng.uniform(-0.01, 0.11, size=(2000, 3))
    np.save(tmp_path / "points.npy", points)
    names = ["p", "U:x", "U:tangential"]
    for interpolation in ("trilinear", "idw", "constant"):
        out = tmp_path / "values.npy"
        run_tool("probe", CAVITY, tmp_path / "points.npy", "-o", out, "--fields", ",".join(names),
                 "--interpolation", interpolation, "--quiet")
        table = np.load(out)
        values = cavity.probe(points, names, interpolation=interpolation)
        assert 0 < table["found"].sum() < len(points)
        for k, name in enumerate(names):
            assert table[name].tobytes() == values[:, k].tobytes(), (name, interpolation)
