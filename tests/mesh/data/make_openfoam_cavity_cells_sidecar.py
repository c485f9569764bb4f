"""Writes openfoam_cavity_cells.vtu.json: what VTK's own XML reader finds in the cell data of
openfoam_cavity_cells.vtu, and what VTK's vtkCellDataToPointData (ParaView's "Cell Data to Point
Data") makes of it, as totals plus a sample of values verbatim, so that the fixture test holds
cylacc's reader and its vertex average to independent readings.
Run by make_openfoam_cavity_cells.sh with the project's virtualenv (VTK 9)."""
import json
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkCellDataToPointData
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

SAMPLES = 64


def arrays(data, picks):
    out = {}
    for i in range(data.GetNumberOfArrays()):
        array = vtk_to_numpy(data.GetArray(i))
        values = array.reshape(len(array), -1)
        wide = values.astype(np.float64)
        out[data.GetArrayName(i)] = {
            "type": data.GetArray(i).GetDataTypeAsString(),
            "components": values.shape[1],
            "sum": wide.sum(axis=0).tolist(),
            "samples": {str(k): [float(v) for v in values[k]] for k in picks},
        }
    return out


def main(path):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    n_points, n_cells = grid.GetNumberOfPoints(), grid.GetNumberOfCells()
    averaged = vtkCellDataToPointData()
    averaged.SetInputData(grid)
    averaged.Update()
    sidecar = {
        "source": "OpenFOAM v1912 foamToVTK -no-point-data, icoFoam cavity tutorial in 3-D, time 0.5",
        "points": n_points,
        "cells": n_cells,
        "point_data": grid.GetPointData().GetNumberOfArrays(),
        "cell_data": arrays(grid.GetCellData(), np.linspace(0, n_cells - 1, SAMPLES).astype(int)),
        "cell_data_to_point_data": arrays(averaged.GetOutput().GetPointData(),
                                          np.linspace(0, n_points - 1, SAMPLES).astype(int)),
    }
    with open(path + ".json", "w") as f:
        json.dump(sidecar, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1])
