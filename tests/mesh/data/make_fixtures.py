#!/usr/bin/env python3
"""Writes the mesh-importer fixtures of tests/mesh with third-party writers (VTK and meshio).

Run from anywhere with the project's virtualenv:  .venv/bin/python tests/mesh/data/make_fixtures.py

Every fixture FILE gets a sidecar FILE.json with what a correct reader must return, computed
here from the arrays handed to the writer (never from cylacc):
  points            [[x, y, z], ...] in double
  hexes             [[8 vertex ids], ...] in VTK_HEXAHEDRON order
  fields            {name: [value per point]} for one frame, or {name: [[frame 0], [frame 1], ...]}
                    for a series; float32-rounded where the file stores float32; 3-component
                    arrays appear as "<name>_magnitude"
  cell_fields       {name: {"components": n, "values": [[tuple per kept cell], ...]}} per frame as
                    `fields` (one frame: the list of tuples); the cells --skip-non-hex keeps only
  point_vectors     {name: [[x, y, z] per point]}: the 3-component point arrays as read with
                    point_vectors (one frame; float32-rounded where the file stores float32)
  absent_fields     field names a reader must not produce
  skipped_arrays    the arrays it must report as skipped (integer arrays, normals, 2-component
                    cell arrays), each as "point array 'NAME'" or "cell array 'NAME'"
  input_cell_types  {"vtk type id": count}, skipped_cells, frame_times
  read_options      {"skip_non_hex": true} where the fixture needs it
Coordinates and values are binary fractions with short decimal forms, so ASCII files hold them
exactly and every comparison can be exact.
"""
import json
import os
import sys

import meshio
import numpy as np
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkFloatArray, vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_TETRA, VTK_VOXEL, VTK_WEDGE,
                                           vtkUnstructuredGrid)
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

HERE = os.path.dirname(os.path.abspath(__file__))
VOXEL_TO_HEX = [0, 1, 3, 2, 4, 5, 7, 6]  # hexahedron corner i is voxel corner VOXEL_TO_HEX[i]


def grid(nx=2, ny=2, nz=2):
    """A structured block of hexahedra with distinct, exactly representable coordinates."""
    idx = lambda i, j, k: (k * (ny + 1) + j) * (nx + 1) + i
    pts = []
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                # A sheared block off the origin: coordinates differ per point, so any
                # permutation of points or corners shows. At most 6 significant digits, as
                # VTK's legacy ASCII writer prints float32 values with %g.
                pts.append([10.125 + 0.5 * i + 0.125 * j, -20.25 + 0.75 * j + 0.0625 * k, 3.5 + 0.25 * k + 0.03125 * i])
    hexes = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                hexes.append([idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
                              idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)])
    return np.array(pts, dtype=np.float64), np.array(hexes, dtype=np.int64)


def point_arrays(n, frame=0):
    pressure = np.arange(n, dtype=np.float64) * 0.5 - 3.0 + 10.0 * frame
    temperature = (np.arange(n, dtype=np.float32) * np.float32(0.25) + np.float32(frame)).astype(np.float32)
    k = np.arange(n, dtype=np.float64) * 0.25
    velocity = np.stack([3 * k, 4 * k, np.zeros(n)], axis=1)
    ids = np.arange(n, dtype=np.int32) * 7
    return pressure, temperature, velocity, ids


def magnitude(v, dtype):
    v = np.asarray(v, dtype=dtype).astype(np.float64)
    return np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2]).astype(np.float32)


def f32(a):
    return [float(x) for x in np.asarray(a, dtype=np.float32)]


def write_json(path, data):
    with open(path + ".json", "w") as f:
        json.dump(data, f, indent=None, separators=(",", ":"))
        f.write("\n")


def vtk_grid(pts, cells, point_double=True, frame=0, with_data=True):
    """A vtkUnstructuredGrid; `cells` is a list of (vtk type, ids)."""
    ug = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToDouble() if point_double else points.SetDataTypeToFloat()
    for p in pts:
        points.InsertNextPoint(*p)
    ug.SetPoints(points)
    for t, ids in cells:
        ug.InsertNextCell(t, len(ids), [int(i) for i in ids])
    if not with_data:
        return ug
    n = len(pts)
    pressure, temperature, velocity, ids = point_arrays(n, frame)
    a = vtkDoubleArray(); a.SetName("pressure")
    for x in pressure: a.InsertNextValue(float(x))
    b = vtkFloatArray(); b.SetName("temperature")
    for x in temperature: b.InsertNextValue(float(x))
    v = vtkDoubleArray(); v.SetName("velocity"); v.SetNumberOfComponents(3)
    for c, label in enumerate("xyz"):
        v.SetComponentName(c, "v" + label)  # makes the legacy writer add a METADATA block
    for row in velocity: v.InsertNextTuple3(*[float(x) for x in row])
    nrm = vtkFloatArray(); nrm.SetName("nrm"); nrm.SetNumberOfComponents(3)
    for _ in range(n): nrm.InsertNextTuple3(0.0, 0.0, 1.0)
    i = vtkIntArray(); i.SetName("ids")
    for x in ids: i.InsertNextValue(int(x))
    pd = ug.GetPointData()
    pd.SetScalars(a)    # legacy: SCALARS with LOOKUP_TABLE
    pd.SetVectors(v)    # legacy: VECTORS
    pd.SetNormals(nrm)  # legacy: NORMALS, skipped by cylacc
    pd.AddArray(b)      # legacy: FIELD array
    pd.AddArray(i)      # integer: skipped
    cellval, cellvel = cell_arrays(len(cells), frame)
    c = vtkDoubleArray(); c.SetName("cellval")
    for x in cellval: c.InsertNextValue(float(x))
    cv = vtkFloatArray(); cv.SetName("cellvel"); cv.SetNumberOfComponents(3)
    for row in cellvel: cv.InsertNextTuple3(*[float(x) for x in row])
    cid = vtkIntArray(); cid.SetName("cellid")
    for k in range(len(cells)): cid.InsertNextValue(100 + k)
    pair = vtkFloatArray(); pair.SetName("cellpair"); pair.SetNumberOfComponents(2)
    for k in range(len(cells)): pair.InsertNextTuple2(k * 0.25, -k * 0.5)
    cd = ug.GetCellData()
    cd.SetScalars(c)      # legacy: CELL_DATA SCALARS
    cd.SetVectors(cv)     # legacy: CELL_DATA VECTORS, a 3-component cell field
    cd.AddArray(cid)      # integer ids: skipped, and reported
    cd.AddArray(pair)     # 2 components: skipped, and reported
    return ug


def cell_arrays(n, frame=0):
    """A cell scalar (double) and a cell vector (float32) that differ per cell and per frame."""
    cellval = np.arange(n, dtype=np.float64) + 0.5 + 100.0 * frame
    k = np.arange(n, dtype=np.float64)
    cellvel = np.stack([0.5 * k - 1.0, 0.125 * k + frame, -0.25 * k], axis=1).astype(np.float32)
    return cellval, cellvel


def expected_vtk(pts, hexes, frame=0, point_double=True, cell_types=None, skipped=0, cells=None, kept=None):
    """`cells` input cells of which the indices `kept` are hexahedra (default: all `hexes`)."""
    n = len(pts)
    pressure, temperature, velocity, _ = point_arrays(n, frame)
    cellval, cellvel = cell_arrays(len(hexes) if cells is None else cells, frame)
    kept = list(range(len(hexes))) if kept is None else kept
    p = pts if point_double else np.asarray(pts, dtype=np.float32).astype(np.float64)
    return {
        "points": p.tolist(),
        "hexes": np.asarray(hexes).tolist(),
        "fields": {"pressure": f32(pressure), "temperature": f32(temperature),
                   "velocity_magnitude": f32(magnitude(velocity, np.float64))},
        "point_vectors": {"velocity": [f32(row) for row in velocity]},
        "cell_fields": {"cellval": {"components": 1, "values": [[v] for v in f32(cellval[kept])]},
                        "cellvel": {"components": 3, "values": [f32(row) for row in cellvel[kept]]}},
        "absent_fields": ["ids", "nrm", "nrm_magnitude", "velocity", "cellid", "cellpair", "cellpair_magnitude"],
        "skipped_arrays": ["point array 'nrm'", "point array 'ids'", "cell array 'cellid'", "cell array 'cellpair'"],
        "input_cell_types": cell_types or {str(VTK_HEXAHEDRON): len(hexes)},
        "skipped_cells": skipped,
    }


def legacy(name, ug, binary, version):
    w = vtkUnstructuredGridWriter()
    w.SetFileName(os.path.join(HERE, name))
    w.SetInputData(ug)
    w.SetFileTypeToBinary() if binary else w.SetFileTypeToASCII()
    w.SetFileVersion(version)
    assert w.Write() == 1, name


def xml(name, ug, mode, encode_appended=False, compress=False, header64=False, big_endian=False, id32=False):
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(os.path.join(HERE, name))
    w.SetInputData(ug)
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
    w.SetEncodeAppendedData(1 if encode_appended else 0)
    w.SetCompressorTypeToZLib() if compress else w.SetCompressorTypeToNone()
    w.SetHeaderTypeToUInt64() if header64 else w.SetHeaderTypeToUInt32()
    w.SetByteOrderToBigEndian() if big_endian else w.SetByteOrderToLittleEndian()
    if id32:
        w.SetIdTypeToInt32()
    if compress:
        w.SetBlockSize(256)  # several blocks even for these tiny arrays, with a partial last one
    assert w.Write() == 1, name


def main():
    pts, hexes = grid()
    hex_cells = [(VTK_HEXAHEDRON, h) for h in hexes]

    # VTK legacy writer: ASCII and BINARY, file versions 4.2 (CELLS with inline counts) and 5.1.
    for binary in (False, True):
        for version, tag in ((42, "v42"), (51, "v51")):
            for double in (True, False):
                name = f"vtk_legacy_{'binary' if binary else 'ascii'}_{tag}_{'f64' if double else 'f32'}.vtk"
                legacy(name, vtk_grid(pts, hex_cells, point_double=double), binary, version)
                write_json(os.path.join(HERE, name), expected_vtk(pts, hexes, point_double=double))

    # VTK XML writer in every data mode and encoding.
    variants = {
        "vtk_xml_ascii.vtu": dict(mode="ascii"),
        "vtk_xml_binary.vtu": dict(mode="binary"),
        "vtk_xml_binary_zlib.vtu": dict(mode="binary", compress=True),
        "vtk_xml_appended_raw.vtu": dict(mode="appended"),
        "vtk_xml_appended_base64.vtu": dict(mode="appended", encode_appended=True),
        "vtk_xml_appended_raw_zlib.vtu": dict(mode="appended", compress=True),
        "vtk_xml_appended_base64_zlib_uint64.vtu": dict(mode="appended", encode_appended=True, compress=True, header64=True),
        "vtk_xml_appended_raw_uint64.vtu": dict(mode="appended", header64=True),
        "vtk_xml_binary_uint64_bigendian.vtu": dict(mode="binary", header64=True, big_endian=True),
        "vtk_xml_appended_raw_zlib_bigendian_id32.vtu": dict(mode="appended", compress=True, big_endian=True, id32=True),
    }
    for name, kw in variants.items():
        double = "bigendian" not in name  # one float32-point variant
        xml(name, vtk_grid(pts, hex_cells, point_double=double), **kw)
        write_json(os.path.join(HERE, name), expected_vtk(pts, hexes, point_double=double))

    # Voxels: the same block written as VTK_VOXEL, whose corner order is the lattice order.
    voxel_cells = [(VTK_VOXEL, [h[VOXEL_TO_HEX.index(c)] for c in range(8)]) for h in hexes]
    for name, writer in (("vtk_xml_voxels.vtu", "xml"), ("vtk_legacy_voxels.vtk", "legacy")):
        ug = vtk_grid(pts, voxel_cells)
        xml(name, ug, "appended") if writer == "xml" else legacy(name, ug, False, 51)
        write_json(os.path.join(HERE, name),
                   expected_vtk(pts, hexes, cell_types={str(VTK_VOXEL): len(hexes)}))

    # Mixed cells: hexahedra plus two tetrahedra and a wedge; read only with skip_non_hex.
    mixed_pts = np.vstack([pts, [[12.0, -20.0, 3.0], [12.5, -19.5, 3.0], [12.0, -19.0, 3.5]]])
    extra = len(pts)
    mixed = hex_cells[:3] + [(VTK_TETRA, [0, 1, 3, extra]), (VTK_WEDGE, [0, 1, 3, extra, extra + 1, extra + 2])] + \
        hex_cells[3:] + [(VTK_TETRA, [1, 2, 4, extra + 1])]
    types = {str(VTK_HEXAHEDRON): len(hexes), str(VTK_TETRA): 2, str(VTK_WEDGE): 1}
    for name, writer in (("vtk_xml_mixed.vtu", "xml"), ("vtk_legacy_mixed.vtk", "legacy")):
        ug = vtk_grid(mixed_pts, mixed)
        xml(name, ug, "appended") if writer == "xml" else legacy(name, ug, True, 42)
        data = expected_vtk(mixed_pts, hexes, cell_types=types, skipped=3, cells=len(mixed),
                            kept=[i for i, (t, _) in enumerate(mixed) if t == VTK_HEXAHEDRON])
        data["read_options"] = {"skip_non_hex": True}
        data["error_without_skip"] = "3 cells are not hexahedra: 2 VTK_TETRA (10), 1 VTK_WEDGE (13); use --skip-non-hex to drop them"
        write_json(os.path.join(HERE, name), data)

    # A .pvd series of three appended-raw frames, pressure and temperature varying per frame.
    times = [0.0, 0.5, 1.25]
    series = {"pressure": [], "temperature": [], "velocity_magnitude": []}
    cell_series = {"cellval": {"components": 1, "values": []}, "cellvel": {"components": 3, "values": []}}
    entries = []
    for f, t in enumerate(times):
        frame = f"series_{f}.vtu"
        xml(frame, vtk_grid(pts, hex_cells, frame=f), "appended", compress=(f == 1))
        e = expected_vtk(pts, hexes, frame=f)
        for k in series:
            series[k].append(e["fields"][k])
        for k in cell_series:
            cell_series[k]["values"].append(e["cell_fields"][k]["values"])
        entries.append(f'    <DataSet timestep="{t}" group="" part="0" file="{frame}"/>')
    pvd = '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n' \
          '  <Collection>\n' + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n"
    with open(os.path.join(HERE, "series.pvd"), "w") as f:
        f.write(pvd)
    e = expected_vtk(pts, hexes)
    e["fields"] = series
    e["cell_fields"] = cell_series
    e["frame_times"] = times
    write_json(os.path.join(HERE, "series.pvd"), e)

    # A series whose second frame moved one point: must be rejected naming that frame.
    moved = pts.copy()
    moved[5, 2] += 0.5
    xml("series_moved_1.vtu", vtk_grid(moved, hex_cells, frame=1), "appended")
    with open(os.path.join(HERE, "series_moved.pvd"), "w") as f:
        f.write(pvd.replace('file="series_1.vtu"', 'file="series_moved_1.vtu"'))

    # meshio's writers: .vtu (zlib inline base64 with separately encoded headers, raw
    # uncompressed, ascii) and legacy .vtk 4.2 / 5.1, ASCII and binary.
    pressure, temperature, velocity, ids = point_arrays(len(pts))
    m = meshio.Mesh(pts, [("hexahedron", hexes)],
                    point_data={"pressure": pressure, "temperature": temperature, "velocity": velocity, "ids": ids})
    meshio_expected = expected_vtk(pts, hexes)
    meshio_expected["absent_fields"] = ["ids", "velocity"]
    meshio_expected["cell_fields"] = {}
    meshio_expected["skipped_arrays"] = ["point array 'ids'"]
    for name, kw in (("meshio_zlib.vtu", dict(file_format="vtu")),
                     ("meshio_raw.vtu", dict(file_format="vtu", compression=None)),
                     ("meshio_ascii.vtu", dict(file_format="vtu", binary=False)),
                     ("meshio_legacy_v42_ascii.vtk", dict(file_format="vtk", binary=False, fmt_version="4.2")),
                     ("meshio_legacy_v42_binary.vtk", dict(file_format="vtk", binary=True, fmt_version="4.2")),
                     ("meshio_legacy_v51_ascii.vtk", dict(file_format="vtk", binary=False, fmt_version="5.1")),
                     ("meshio_legacy_v51_binary.vtk", dict(file_format="vtk", binary=True, fmt_version="5.1"))):
        if kw.pop("file_format") == "vtk":
            meshio.vtk.write(os.path.join(HERE, name), m, **kw)
        else:
            meshio.vtu.write(os.path.join(HERE, name), m, **kw)
        write_json(os.path.join(HERE, name), meshio_expected)

    total = sum(os.path.getsize(os.path.join(HERE, f)) for f in os.listdir(HERE))
    print(f"fixtures written, {total} bytes in all", file=sys.stderr)


if __name__ == "__main__":
    main()
