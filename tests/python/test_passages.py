"""The synthetic one-passage parts held to their whole parts through VTK alone: both exported by
cylacc-bake --export-mesh and read by VTK's reader, the passage turned by every pitch with
vtkTransformFilter and merged by vtkAppendFilter gives the whole part's points, cells and
boundary surface (vtkDataSetSurfaceFilter), and its pressure and velocity at frame 0 are the
whole part's at the same nodes, to the bit."""
from __future__ import annotations

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkFiltersCore import vtkAppendFilter, vtkMassProperties, vtkTriangleFilter
from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

from conftest import run_tool

SCALE = "0.01"
SAME_POINT = 1e-10  # metres


def exported(tmp_path, part: str):
    path = tmp_path / f"{part}.vtu"
    run_tool("bake", f"synthetic:{part}:{SCALE}", "--export-mesh", path, "--quiet")
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def turned(grid, degrees: float):
    transform = vtkTransform()
    transform.RotateZ(degrees)
    turn = vtkTransformFilter()
    turn.SetTransform(transform)
    turn.SetInputData(grid)
    turn.Update()
    return turn.GetOutput()


def hexahedra(grid) -> np.ndarray:
    return vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 8)


def boundary(grid):
    surface = vtkDataSetSurfaceFilter()
    surface.SetInputData(grid)
    triangles = vtkTriangleFilter()
    triangles.SetInputConnection(surface.GetOutputPort())
    mass = vtkMassProperties()
    mass.SetInputConnection(triangles.GetOutputPort())
    mass.Update()
    surface.Update()
    return surface.GetOutput().GetNumberOfCells(), mass.GetSurfaceArea()


def nearest(locator, points: np.ndarray) -> np.ndarray:
    """Index of the one located point within SAME_POINT of each of `points`, -1 if not one."""
    found = vtkIdList()
    out = np.full(len(points), -1)
    for i, p in enumerate(points):
        locator.FindPointsWithinRadius(SAME_POINT, p, found)
        if found.GetNumberOfIds() == 1:
            out[i] = found.GetId(0)
    return out


@pytest.mark.parametrize("passage,whole,blades", [("rotor-passage", "rotor", 7), ("diffuser-passage", "diffuser", 12)])
def test_passage_turned_by_every_pitch_is_the_whole_part_in_vtk(tmp_path, passage, whole, blades):
    one, full = exported(tmp_path, passage), exported(tmp_path, whole)
    assert one.GetNumberOfCells() * blades == full.GetNumberOfCells()

    merge = vtkAppendFilter()
    merge.MergePointsOn()
    merge.SetTolerance(SAME_POINT)
    copies = [turned(one, 360.0 * k / blades) for k in range(blades)]
    for copy in copies:
        merge.AddInputData(copy)
    merge.Update()
    wheel = merge.GetOutput()
    assert wheel.GetNumberOfPoints() == full.GetNumberOfPoints()
    assert wheel.GetNumberOfCells() == full.GetNumberOfCells()
    # The cuts close up: the merged wheel's boundary is the whole part's, face for face.
    faces, area = boundary(wheel)
    full_faces, full_area = boundary(full)
    assert faces == full_faces
    assert area == pytest.approx(full_area, rel=1e-12)
    assert boundary(one)[0] > full_faces / blades  # the passage's own boundary has the two cuts too

    # Every turned cell is one of the whole part's cells, corner for corner, and each once.
    locator = vtkStaticPointLocator()
    locator.SetDataSet(full)
    locator.BuildLocator()
    want = sorted(map(tuple, hexahedra(full).tolist()))
    got = []
    for copy in copies:
        index = nearest(locator, vtk_to_numpy(copy.GetPoints().GetData()))
        assert (index >= 0).all()
        got.extend(map(tuple, index[hexahedra(one)].tolist()))
    assert sorted(got) == want

    # Unturned, the passage's nodes and pressure are the whole part's at the same points.
    index = nearest(locator, vtk_to_numpy(one.GetPoints().GetData()))
    assert (index >= 0).all()
    points = vtk_to_numpy(one.GetPoints().GetData())
    assert np.array_equal(points, vtk_to_numpy(full.GetPoints().GetData())[index])
    for name in ("pressure", "velocity"):
        mine = vtk_to_numpy(one.GetPointData().GetArray(name))
        theirs = vtk_to_numpy(full.GetPointData().GetArray(name))
        assert np.array_equal(mine, theirs[index]), name
