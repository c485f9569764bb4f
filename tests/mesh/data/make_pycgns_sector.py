"""Writes pycgns_sector.cgns with pyCGNS (its PAT layer builds the CGNS tree as Python lists and
numpy arrays, its MAP layer saves it to HDF5 through CHLone: a writer that shares no code with
the CGNS library cylacc reads through, nor with cgns_writer.c), then its sidecar from what the
vtk wheel's vtkCGNSReader reads back from the file, in the format of make_solver_fixtures.py.

The fixture: one base, two Structured zones (blade_1, blade_2), each a 3 x 4 x 2-cell block of
an annular sector around z (0.5 <= r <= 1, the blocks side by side in θ), with a FlowSolution at
CellCenter holding Pressure and a vector VelocityX/Y/Z, in double, stored in the Fortran
(i fastest) order CGNS defines. pyCGNS stamps its trees CGNSLibraryVersion 4.0; this one is
stamped 3.4, as a writer targeting the CGNS 3 readers does (the nodes it holds are all CGNS 3
SIDS), so that Debian 12's CGNS 3.4 library opens it.

pyCGNS is needed only to regenerate the file, so scripts/setup.sh does not install it; in a
scratch virtualenv (pyCGNS 6.3.5 from the Python package index, its manylinux wheel):
  python3 -m venv /tmp/pycgns && /tmp/pycgns/bin/pip install pyCGNS==6.3.5 numpy
  /tmp/pycgns/bin/python tests/mesh/data/make_pycgns_sector.py
which then hands the sidecar to the project's virtualenv:
  .venv/bin/python tests/mesh/data/make_pycgns_sector.py --sidecar
"""
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
NAME = "pycgns_sector.cgns"
CELLS = (3, 4, 2)  # radial, tangential, axial


def write_with_pycgns(path):
    import CGNS.MAP as cgns_map
    import CGNS.PAT.cgnskeywords as keywords
    import CGNS.PAT.cgnslib as cgnslib

    tree = cgnslib.newCGNSTree()
    tree[2][0][1] = np.array([3.4], dtype=np.float32)  # CGNSLibraryVersion, see the docstring
    base = cgnslib.newBase(tree, "Base", 3, 3)
    ni, nj, nk = (n + 1 for n in CELLS)
    for z in range(2):
        r = np.linspace(0.5, 1.0, ni)
        theta = np.linspace(0.3 * z, 0.3 * (z + 1), nj)
        h = np.linspace(0.0, 0.2, nk)
        R, T, H = np.meshgrid(r, theta, h, indexing="ij")
        size = np.asfortranarray(np.array([[ni, ni - 1, 0], [nj, nj - 1, 0], [nk, nk - 1, 0]], dtype=np.int32))
        zone = cgnslib.newZone(base, "blade_%d" % (z + 1), size, keywords.Structured_s)
        grid = cgnslib.newGridCoordinates(zone, keywords.GridCoordinates_s)
        # A small radial shear so that no coordinate is a round number.
        cgnslib.newDataArray(grid, keywords.CoordinateX_s, np.asfortranarray(R * np.cos(T) + H / 7.0))
        cgnslib.newDataArray(grid, keywords.CoordinateY_s, np.asfortranarray(R * np.sin(T)))
        cgnslib.newDataArray(grid, keywords.CoordinateZ_s, np.asfortranarray(H + R / 11.0))
        solution = cgnslib.newFlowSolution(zone, "FlowSolution", keywords.CellCenter_s)
        cells = np.arange(np.prod(CELLS), dtype=np.float64).reshape(CELLS, order="F")
        pressure = 1e5 + cells / 3.0 + z * np.pi
        cgnslib.newDataArray(solution, "Pressure", np.asfortranarray(pressure))
        for k, axis in enumerate("XYZ"):
            cgnslib.newDataArray(solution, "Velocity" + axis, np.asfortranarray(np.sin(cells + k) / (k + 3.0) + z))
    cgns_map.save(path, tree)
    import CGNS
    print("wrote", os.path.basename(path), os.path.getsize(path), "bytes with pyCGNS", CGNS.version.__version__
          if hasattr(CGNS, "version") else "")


def write_sidecar(path):
    sys.path.insert(0, HERE)
    from make_solver_fixtures import write_one_step_cgns_sidecar

    write_one_step_cgns_sidecar(path, declared_times=False)


def main():
    path = os.path.join(HERE, NAME)
    if "--sidecar" in sys.argv:
        write_sidecar(path)
        return
    write_with_pycgns(path)
    venv_python = os.path.join(HERE, "..", "..", "..", ".venv", "bin", "python")
    subprocess.run([venv_python, os.path.abspath(__file__), "--sidecar"], check=True)


if __name__ == "__main__":
    main()
