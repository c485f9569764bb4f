"""Writes openfoam_mixer.vtu.json: what VTK's own XML reader finds in openfoam_mixer.vtu, as
totals over every point, cell and value plus a sample of each verbatim, so the fixture test
can hold cylacc's reader to an independent reading without a 3 MB sidecar.
Run by make_openfoam_mixer.sh with the project's virtualenv (VTK 9)."""
import json
import math
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

SAMPLES = 64


def main(path):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    types = vtk_to_numpy(grid.GetCellTypes())
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).astype(np.int64).reshape(-1, 8)
    n_points, n_cells = len(points), len(types)
    pick_points = np.linspace(0, n_points - 1, SAMPLES).astype(int)
    pick_cells = np.linspace(0, n_cells - 1, SAMPLES).astype(int)
    weights = np.arange(1, 9, dtype=np.int64)

    fields = {}
    data = grid.GetPointData()
    for i in range(data.GetNumberOfArrays()):
        array = vtk_to_numpy(data.GetArray(i))
        name = data.GetArrayName(i)
        if array.ndim == 2:  # cylacc keeps a vector field as its magnitude
            name, array = name + "_magnitude", np.sqrt((array.astype(np.float64) ** 2).sum(axis=1))
        values = array.astype(np.float64)
        fields[name] = {"min": float(values.min()), "max": float(values.max()), "sum": float(values.sum()),
                        "samples": {str(k): float(values[k]) for k in pick_points}}

    sidecar = {
        "source": "OpenFOAM v1912 foamToVTK, SRFSimpleFoam mixer tutorial, time 200",
        "points": n_points,
        "cells": n_cells,
        "input_cell_types": {str(int(t)): int((types == t).sum()) for t in np.unique(types)},
        "point_sums": points.sum(axis=0).tolist(),
        "point_square_sums": (points ** 2).sum(axis=0).tolist(),
        "point_samples": {str(k): points[k].tolist() for k in pick_points},
        "connectivity_checksum": int((conn * weights).sum()),
        "cell_samples": {str(k): conn[k].tolist() for k in pick_cells},
        "fields": fields,
        # The cell data foamToVTK also writes (the solver's own values): per array its component
        # count, per-component sums and 64 cells' tuples verbatim.
        "cell_data": {
            grid.GetCellData().GetArrayName(i): {
                "components": vtk_to_numpy(grid.GetCellData().GetArray(i)).reshape(n_cells, -1).shape[1],
                "sum": vtk_to_numpy(grid.GetCellData().GetArray(i)).reshape(n_cells, -1).astype(np.float64)
                .sum(axis=0).tolist(),
                "samples": {str(k): [float(v) for v in vtk_to_numpy(grid.GetCellData().GetArray(i))
                                     .reshape(n_cells, -1)[k]] for k in pick_cells},
            }
            for i in range(grid.GetCellData().GetNumberOfArrays())
        },
    }
    assert all(math.isfinite(v) for v in sidecar["point_sums"])
    with open(path + ".json", "w") as f:
        json.dump(sidecar, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1])
