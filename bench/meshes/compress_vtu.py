"""Rewrites a VTU that foamToVTK wrote (inline base64, uncompressed) as zlib-compressed XML VTU
with VTK's own writer, the cells and positions as they were and no arrays: the benchmarks
locate points, and the tutorials' initial fields carry nothing to render.

  python compress_vtu.py IN.vtu OUT.vtu
"""
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def main():
    source, target = sys.argv[1:3]
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(source)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() == 0:
        sys.exit(f"{source}: VTK reads no cells")
    for data in (grid.GetPointData(), grid.GetCellData(), grid.GetFieldData()):
        while data.GetNumberOfArrays():
            data.RemoveArray(0)
    writer = vtk.vtkXMLUnstructuredGridWriter()
    writer.SetFileName(target)
    writer.SetInputData(grid)
    writer.SetCompressorTypeToZLib()
    writer.SetDataModeToAppended()
    writer.EncodeAppendedDataOff()
    if not writer.Write():
        sys.exit(f"{target}: VTK could not write it")
    ids, counts = np.unique(vtk_to_numpy(grid.GetCellTypes()), return_counts=True)
    kinds = ", ".join(f"{count} of VTK type {vtk_type}" for vtk_type, count in zip(ids, counts))
    print(f"wrote {target}: {grid.GetNumberOfCells()} cells ({kinds}), {grid.GetNumberOfPoints()} points")


if __name__ == "__main__":
    main()
