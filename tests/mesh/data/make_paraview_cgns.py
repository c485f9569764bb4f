"""Writes paraview_sector.cgns with ParaView's own CGNS writer (vtkCGNSWriter of ParaView's
VTKExtensions: its own choice of nodes and layout, over the CGNS 4.2 library ParaView bundles,
not cgns_writer.c), then its sidecar from what the vtk wheel's vtkCGNSReader reads back from
the file, in the format of make_solver_fixtures.py. ParaView is needed only to regenerate the
file, so scripts/setup.sh does not install it (Debian 12: apt-get install paraview).

The fixture: a vtkMultiBlockDataSet of two vtkStructuredGrid blocks, two 30-degree sectors of
an annulus around z (3 radial x 4 tangential x 2 axial cells each), with a cell-centred scalar
(Pressure), a cell-centred 3-component vector (Velocity, which the writer splits into
VelocityX/Y/Z) and a point scalar (Temperature). What ParaView 5.11 makes of it: one base, two
Unstructured zones (sector_1, sector_2) of one HEXA_8 section each (it writes structured grids
as hexahedra), FlowSolutions at CellCenter and at Vertex, a one-step BaseIterativeData, and
CGNSLibraryVersion 4.2, the CGNS library it bundles.

Written with ParaView 5.11.0 (Debian 12's `paraview` package, 5.11.0+dfsg-1+b1):
  pvpython tests/mesh/data/make_paraview_cgns.py
pvpython runs the writer and then hands the sidecar to the project's virtualenv:
  .venv/bin/python tests/mesh/data/make_paraview_cgns.py --sidecar
(that step alone rewrites only paraview_sector.cgns.json).
"""
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
NAME = "paraview_sector.cgns"
SECTOR_DEGREES = 30.0
CELLS = (3, 4, 2)  # radial, tangential, axial


def sector_block(b):
    """Block b of the annulus 1 <= r <= 2, 0 <= z <= 0.75, from b*30 to (b+1)*30 degrees, with its
    arrays; values that need every bit of a double (thirds, sevenths, sines)."""
    from vtkmodules.util import numpy_support as ns
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkStructuredGrid

    nr, nt, nz = CELLS
    pts = []
    for k in range(nz + 1):
        for j in range(nt + 1):
            theta = math.radians(SECTOR_DEGREES * (b + j / nt))
            for i in range(nr + 1):
                r = 1.0 + i / nr
                pts.append([r * math.cos(theta), r * math.sin(theta), 0.375 * k + 0.01 * i])
    grid = vtkStructuredGrid()
    grid.SetDimensions(nr + 1, nt + 1, nz + 1)
    points = vtkPoints()
    points.SetData(ns.numpy_to_vtk(np.array(pts, dtype=np.float64), deep=1))
    grid.SetPoints(points)

    n, m = grid.GetNumberOfPoints(), grid.GetNumberOfCells()
    i = np.arange(n, dtype=np.float64)
    c = np.arange(m, dtype=np.float64)
    theta_c = np.radians(SECTOR_DEGREES * (b + ((c // nr) % nt + 0.5) / nt))
    arrays = [
        (grid.GetPointData(), "Temperature", 300.0 + i / 7.0 + b / 3.0),
        (grid.GetCellData(), "Pressure", 1e5 + c / 3.0 + b * math.pi),
        (grid.GetCellData(), "Velocity", np.stack([-np.sin(theta_c), np.cos(theta_c), c / 9.0 + b], axis=1)),
    ]
    for data, name, values in arrays:
        a = ns.numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64), deep=1)
        a.SetName(name)
        data.AddArray(a)
    return grid


def write_with_paraview(path):
    from paraview.modules.vtkPVVTKExtensionsIOCGNSWriter import vtkCGNSWriter
    from paraview.simple import GetParaViewSourceVersion
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkMultiPieceDataSet

    # Each block a one-piece vtkMultiPieceDataSet: given vtkStructuredGrid blocks directly, this
    # writer's 5.11 release hands them to vtkAppendDataSets, which refuses structured output, and
    # writes a file without a base.
    blocks = vtkMultiBlockDataSet()
    for b in range(2):
        piece = vtkMultiPieceDataSet()
        piece.SetPiece(0, sector_block(b))
        blocks.SetBlock(b, piece)
        blocks.GetMetaData(b).Set(vtkMultiBlockDataSet.NAME(), "sector_%d" % (b + 1))
    writer = vtkCGNSWriter()
    writer.SetFileName(path)
    writer.SetUseHDF5(True)
    writer.SetInputData(blocks)
    if not writer.Write():
        sys.exit("vtkCGNSWriter failed")
    print("wrote", os.path.basename(path), os.path.getsize(path), "bytes with", GetParaViewSourceVersion())


def write_sidecar(path):
    sys.path.insert(0, HERE)
    from make_solver_fixtures import write_one_step_cgns_sidecar

    write_one_step_cgns_sidecar(path)


def main():
    path = os.path.join(HERE, NAME)
    if "--sidecar" in sys.argv:
        write_sidecar(path)
        return
    write_with_paraview(path)
    venv_python = os.path.join(HERE, "..", "..", "..", ".venv", "bin", "python")
    subprocess.run([venv_python, os.path.abspath(__file__), "--sidecar"], check=True)


if __name__ == "__main__":
    main()
