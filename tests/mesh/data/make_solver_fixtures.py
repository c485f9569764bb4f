#!/usr/bin/env python3
"""Writes the VTKHDF and CGNS fixtures of tests/mesh with third-party writers, and their sidecars
from what VTK's own readers (vtkHDFReader, vtkCGNSReader) find in them.

Needs: the project's virtualenv with the `vtk` wheel (9.4 or later, for vtkHDFWriter), a C
compiler and Debian's libcgns-dev (the CGNS files are written by cgns_writer.c through the CGNS
library's own mid-level API, since neither VTK's wheel nor meshio nor Debian's cgns-convert
offer a CGNS writer that makes structured multi-zone files with cell-centred solutions).
  .venv/bin/python tests/mesh/data/make_solver_fixtures.py
The structured, cell-centred CGNS fixture from an independent writer, pycgns_sector.cgns, comes
from pyCGNS through make_pycgns_sector.py, which reuses this script's sidecar code as well.
One more CGNS fixture, paraview_sector.cgns, comes from an independent writer, ParaView 5.11's
vtkCGNSWriter, through make_paraview_cgns.py (run by pvpython), which reuses this script's
sidecar code on what vtkCGNSReader reads from that file.

Every fixture FILE gets FILE.json (the series cgns_series_9.cgns, cgns_series_10.cgns, read through
the pattern cgns_series_*.cgns, gets cgns_series_STAR.cgns.json), holding what a correct reader
must return:
  points            [[x, y, z], ...] in double, zones (blocks) one after the other
  hexes             [[8 vertex ids], ...] in VTK_HEXAHEDRON order, as VTK's reader makes them
  fields            {name: [[frame 0 values], [frame 1 values], ...]}, the components of a
                    vector side by side, float32-rounded (cylacc holds field values as float)
  centres           {name: "vertex" | "cell"};  components  {name: 1 | 3}
  absent_fields     arrays a reader must skip (integer arrays)
  frame_times       one per frame (time series only);  input_cell_types  {"vtk type id": count}
  skipped_cells     cells that are not hexahedra, dropped with read_options.skip_non_hex
  error_without_skip  what reading without skip_non_hex must say
  zones             zones (blocks) merged into the mesh (for people; no test reads it)
  periodicity       (CGNS) the periodic connections the writer declared, as cgns_writer.c wrote them
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from vtkmodules.util import numpy_support as ns
from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_WEDGE, vtkPartitionedDataSet, vtkUnstructuredGrid
from vtkmodules.vtkIOCGNSReader import vtkCGNSReader
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
from vtkmodules.vtkIOHDF import vtkHDFReader, vtkHDFWriter

HERE = os.path.dirname(os.path.abspath(__file__))
VTKHDF_TIMES = [0.0, 0.5, 1.25]


def write_json(path, data):
    with open(path + ".json", "w") as f:
        json.dump(data, f, indent=None, separators=(",", ":"))
        f.write("\n")


def sheared_block(nx, ny, nz):
    """Points of a sheared, offset lattice (i fastest) and its hexahedra in VTK order."""
    idx = lambda i, j, k: (k * (ny + 1) + j) * (nx + 1) + i
    pts = [[10.125 + 0.5 * i + 0.125 * j, -20.25 + 0.75 * j + 0.0625 * k, 3.5 + 0.25 * k + 0.03125 * i]
           for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]
    hexes = [[idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
              idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)]
             for k in range(nz) for j in range(ny) for i in range(nx)]
    return np.array(pts, dtype=np.float64), hexes


class TransientSource(VTKPythonAlgorithmBase):
    """A static hexahedral mesh whose point and cell arrays change with time; the geometry is one
    object for every step, so vtkHDFWriter writes it once."""

    def __init__(self):
        super().__init__(nInputPorts=0, nOutputPorts=1, outputType="vtkUnstructuredGrid")
        pts, hexes = sheared_block(3, 2, 2)
        self.mesh = vtkUnstructuredGrid()
        points = vtkPoints()
        points.SetData(ns.numpy_to_vtk(pts, deep=1))
        self.mesh.SetPoints(points)
        self.mesh.Allocate(len(hexes))
        for h in hexes:
            self.mesh.InsertNextCell(VTK_HEXAHEDRON, 8, h)

    def RequestInformation(self, request, in_info, out_info):
        info = out_info.GetInformationObject(0)
        info.Set(SDDP.TIME_STEPS(), VTKHDF_TIMES, len(VTKHDF_TIMES))
        info.Set(SDDP.TIME_RANGE(), [VTKHDF_TIMES[0], VTKHDF_TIMES[-1]], 2)
        return 1

    def RequestData(self, request, in_info, out_info):
        info = out_info.GetInformationObject(0)
        t = info.Get(SDDP.UPDATE_TIME_STEP()) if info.Has(SDDP.UPDATE_TIME_STEP()) else VTKHDF_TIMES[0]
        out = vtkUnstructuredGrid.GetData(out_info)
        out.ShallowCopy(self.mesh)
        n, m = self.mesh.GetNumberOfPoints(), self.mesh.GetNumberOfCells()
        # Values that need every bit: thirds and square roots, not short binary fractions.
        i = np.arange(n, dtype=np.float64)
        c = np.arange(m, dtype=np.float64)
        arrays = [
            (out.GetPointData(), "pressure", (i / 3.0 + np.sqrt(2.0) * t).astype(np.float64)),
            (out.GetPointData(), "temperature", (300.0 + i / 7.0 - t).astype(np.float32)),
            (out.GetPointData(), "velocity", np.stack([i / 9.0, -i / 11.0 + t, np.full(n, t / 3.0)], axis=1)),
            (out.GetPointData(), "point_id", np.arange(n, dtype=np.int32)),
            (out.GetCellData(), "cell_pressure", (c / 3.0 + 1e5 + t * np.pi).astype(np.float64)),
            (out.GetCellData(), "cell_U", np.stack([c / 5.0, c / 6.0 + t, -c / 7.0], axis=1).astype(np.float32)),
            (out.GetCellData(), "cell_id", np.arange(m, dtype=np.int32) * 3),
        ]
        for data, name, values in arrays:
            a = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=1)
            a.SetName(name)
            data.AddArray(a)
        return 1


def vtk_arrays(data, skip, rows=None):
    """{name: (components, float32 values)} of the floating-point arrays of a vtkDataSetAttributes,
    of the rows `rows` only when given (the hexahedral cells)."""
    out = {}
    for k in range(data.GetNumberOfArrays()):
        a = data.GetArray(k)
        values = ns.vtk_to_numpy(a)
        if values.dtype.kind != "f":
            skip.add(a.GetName())
            continue
        if rows is not None:
            values = values[rows]
        out[a.GetName()] = (a.GetNumberOfComponents(), [float(x) for x in values.astype(np.float32).ravel()])
    return out


def unstructured_sidecar(blocks_per_frame, times, zones):
    """The sidecar of a list (per frame) of lists (per block) of vtkDataSets, as VTK read them."""
    expected = {"points": [], "hexes": [], "fields": {}, "centres": {}, "components": {}, "zones": zones,
                "input_cell_types": {}, "skipped_cells": 0}
    if times is not None:
        expected["frame_times"] = times
    absent = set()
    for k, blocks in enumerate(blocks_per_frame):
        frame_fields = {}
        base = 0
        for ds in blocks:
            hex_cells = [c for c in range(ds.GetNumberOfCells()) if ds.GetCellType(c) == VTK_HEXAHEDRON]
            if k == 0:
                pts = ns.vtk_to_numpy(ds.GetPoints().GetData()).astype(np.float64)
                expected["points"] += pts.tolist()
                for c in range(ds.GetNumberOfCells()):
                    t = str(ds.GetCellType(c))
                    expected["input_cell_types"][t] = expected["input_cell_types"].get(t, 0) + 1
                for c in hex_cells:
                    cell = ds.GetCell(c)
                    expected["hexes"].append([base + cell.GetPointId(j) for j in range(8)])
                expected["skipped_cells"] += ds.GetNumberOfCells() - len(hex_cells)
                base += ds.GetNumberOfPoints()
            for centre, data, rows in (("vertex", ds.GetPointData(), None), ("cell", ds.GetCellData(), hex_cells)):
                for name, (components, values) in vtk_arrays(data, absent, rows).items():
                    expected["centres"][name] = centre
                    expected["components"][name] = components
                    frame_fields.setdefault(name, []).extend(values)
        for name, values in frame_fields.items():
            expected["fields"].setdefault(name, []).append(values)
    expected["absent_fields"] = sorted(absent)
    return expected


def make_vtkhdf():
    name = "vtk_hdf_transient.vtkhdf"
    path = os.path.join(HERE, name)
    source = TransientSource()
    writer = vtkHDFWriter()
    writer.SetInputConnection(source.GetOutputPort())
    writer.SetWriteAllTimeSteps(True)
    writer.SetChunkSize(64)  # the default chunks of 25000 values make a 12-cell file 1.7 MB
    writer.SetCompressionLevel(4)
    writer.SetFileName(path)
    if not writer.Write():
        sys.exit("vtkHDFWriter failed")

    reader = vtkHDFReader()
    reader.SetFileName(path)
    reader.UpdateInformation()
    times = [float(t) for t in reader.GetOutputInformation(0).Get(SDDP.TIME_STEPS())]
    frames = []
    for t in times:
        reader.UpdateTimeStep(t)
        ds = vtkUnstructuredGrid()
        ds.DeepCopy(reader.GetOutput())
        frames.append([ds])
    write_json(path, unstructured_sidecar(frames, times, 1))
    print("wrote", name, os.path.getsize(path), "bytes")


def make_vtkhdf_partitioned():
    """A static file of two parts (a vtkPartitionedDataSet), the second with a wedge on top."""
    name = "vtk_hdf_partitioned.vtkhdf"
    path = os.path.join(HERE, name)
    parts = vtkPartitionedDataSet()
    for p in range(2):
        pts, hexes = sheared_block(2 + p, 1, 1)
        pts[:, 0] += 5.0 * p
        if p == 1:
            pts = np.vstack([pts, [[pts[4][0], pts[4][1] + 0.5, pts[4][2] + 1.0], [pts[5][0], pts[5][1] + 0.5, pts[5][2] + 1.0]]])
        grid = vtkUnstructuredGrid()
        points = vtkPoints()
        points.SetData(ns.numpy_to_vtk(pts, deep=1))
        grid.SetPoints(points)
        for h in hexes:
            grid.InsertNextCell(VTK_HEXAHEDRON, 8, h)
        if p == 1:
            n = len(pts)
            grid.InsertNextCell(VTK_WEDGE, 6, [4, 5, n - 2, 8, 9, n - 1])
        for data, values, array_name in (
                (grid.GetPointData(), np.arange(grid.GetNumberOfPoints()) / 3.0 + p, "pressure"),
                (grid.GetCellData(), (np.arange(grid.GetNumberOfCells()) / 7.0 + p).astype(np.float32), "density"),
                (grid.GetCellData(), np.arange(grid.GetNumberOfCells(), dtype=np.int64), "cell_id")):
            a = ns.numpy_to_vtk(values, deep=1)
            a.SetName(array_name)
            data.AddArray(a)
        parts.SetPartition(p, grid)
    writer = vtkHDFWriter()
    writer.SetInputData(parts)
    writer.SetChunkSize(64)
    writer.SetCompressionLevel(4)
    writer.SetFileName(path)
    if not writer.Write():
        sys.exit("vtkHDFWriter failed")
    reader = vtkHDFReader()
    reader.SetFileName(path)
    reader.Update()
    out = reader.GetOutputDataObject(0)
    blocks = []
    for p in range(out.GetNumberOfPartitions()):
        ds = vtkUnstructuredGrid()
        ds.DeepCopy(out.GetPartition(p))
        blocks.append(ds)
    expected = unstructured_sidecar([blocks], None, 2)
    expected["read_options"] = {"skip_non_hex": True}
    expected["error_without_skip"] = "1 cell is not hexahedra: 1 VTK_WEDGE (13); use --skip-non-hex to drop them"
    write_json(path, expected)
    print("wrote", name, os.path.getsize(path), "bytes")


def vtk_cgns_blocks(reader):
    """The zones of the one base a vtkCGNSReader output holds, in file order, deep-copied."""
    blocks = []
    it = reader.GetOutput().NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        ds = it.GetCurrentDataObject().NewInstance()
        ds.DeepCopy(it.GetCurrentDataObject())
        blocks.append(ds)
        it.GoToNextItem()
    return blocks


# What cgns_writer.c declares on blade_1's periodic connection (written as float32).
SECTOR_PERIODICITY = [{"zone": "blade_1", "connection": "Periodic_blade_1", "donor": "blade_2",
                       "rotation_centre": [0.0, 0.0, 0.0],
                       "rotation_angle": [0.0, 0.0, float(np.float32(40.0 * np.pi / 180.0))],
                       "translation": [0.0, 0.0, 0.0]}]
# What it declares on the one zone of cgns_periodic_sector.cgns, periodic onto itself.
PASSAGE_PERIODICITY = [{"zone": "passage", "connection": "Periodic_passage", "donor": "passage",
                        "rotation_centre": [0.0, 0.0, 0.0],
                        "rotation_angle": [0.0, 0.0, float(np.float32(45.0 * np.pi / 180.0))],
                        "translation": [0.0, 0.0, 0.0]}]


def write_one_step_cgns_sidecar(path, declared_times=True):
    """The sidecar of a CGNS file of one step (or none) from another writer, from what
    vtkCGNSReader reads in it (make_paraview_cgns.py, make_pycgns_sector.py). Without
    declared_times the file declares no BaseIterativeData, and the time 0 vtkCGNSReader offers
    for it anyway is left out."""
    reader = vtkCGNSReader()
    reader.SetFileName(path)
    reader.UpdateInformation()
    reader.EnableAllPointArrays()
    reader.EnableAllCellArrays()
    info = reader.GetOutputInformation(0)
    times = [float(t) for t in info.Get(SDDP.TIME_STEPS())] if declared_times and info.Has(SDDP.TIME_STEPS()) else []
    if times:
        reader.UpdateTimeStep(times[0])
    else:
        reader.Update()
    blocks = vtk_cgns_blocks(reader)
    expected = unstructured_sidecar([blocks], times if len(times) == 1 else None, len(blocks))
    expected["periodicity"] = []
    write_json(path, expected)
    print("wrote", os.path.basename(path) + ".json from", len(blocks), "blocks")


def make_cgns():
    with tempfile.TemporaryDirectory() as tmp:
        exe = os.path.join(tmp, "cgns_writer")
        subprocess.run(["cc", "-O1", "-Wall", os.path.join(HERE, "cgns_writer.c"), "-lcgns", "-lm", "-o", exe],
                       check=True)
        subprocess.run([exe, HERE], check=True)
    for name, transient, zones in (("cgns_structured_transient.cgns", True, 2),
                                   ("cgns_structured_vertex.cgns", False, 2),
                                   ("cgns_unstructured_mixed.cgns", False, 1),
                                   ("cgns_periodic_sector.cgns", False, 1)):
        path = os.path.join(HERE, name)
        reader = vtkCGNSReader()
        reader.SetFileName(path)
        reader.UpdateInformation()
        reader.EnableAllPointArrays()
        reader.EnableAllCellArrays()
        times = [float(t) for t in reader.GetOutputInformation(0).Get(SDDP.TIME_STEPS())]
        frames = []
        for t in (times if transient else times[:1]):
            reader.UpdateTimeStep(t)
            frames.append(vtk_cgns_blocks(reader))
        expected = unstructured_sidecar(frames, times if transient else None, zones)
        expected["periodicity"] = (SECTOR_PERIODICITY if name.startswith("cgns_structured") else
                                   PASSAGE_PERIODICITY if name == "cgns_periodic_sector.cgns" else [])
        if expected["skipped_cells"]:
            expected["read_options"] = {"skip_non_hex": True}
            expected["error_without_skip"] = "not hexahedra: 1 VTK_WEDGE (13); use --skip-non-hex to drop them"
        write_json(path, expected)
        print("wrote", name, os.path.getsize(path), "bytes")

    # One file per step: VTK reads each alone; the series' sidecar holds their frames in step
    # order, under the pattern that names them.
    frames, times = [], []
    for step in (9, 10):
        reader = vtkCGNSReader()
        reader.SetFileName(os.path.join(HERE, "cgns_series_%d.cgns" % step))
        reader.UpdateInformation()
        reader.EnableAllPointArrays()
        reader.EnableAllCellArrays()
        t = [float(x) for x in reader.GetOutputInformation(0).Get(SDDP.TIME_STEPS())]
        assert len(t) == 1
        reader.UpdateTimeStep(t[0])
        frames.append(vtk_cgns_blocks(reader))
        times += t
    expected = unstructured_sidecar(frames, times, 2)
    expected["periodicity"] = SECTOR_PERIODICITY
    write_json(os.path.join(HERE, "cgns_series_STAR.cgns"), expected)
    print("wrote cgns_series_STAR.cgns.json for cgns_series_*.cgns")


def main():
    make_vtkhdf()
    make_vtkhdf_partitioned()
    make_cgns()


if __name__ == "__main__":
    main()
