"""cylacc archives to and from pyvista (optional: imported only when used)."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Optional

import numpy as np

if TYPE_CHECKING:
    from . import Archive

VTK_HEXAHEDRON = 12


def _pyvista() -> Any:
    try:
        import pyvista
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("cylacc's pyvista interop needs pyvista (pip install pyvista)") from e
    return pyvista


def archive_to_pyvista(archive: "Archive", frame: Optional[int]) -> Any:
    pv = _pyvista()
    hexes = archive.hexahedra
    cells = np.empty((len(hexes), 9), dtype=np.int64)
    cells[:, 0] = 8
    cells[:, 1:] = hexes
    grid = pv.UnstructuredGrid(cells.ravel(), np.full(len(hexes), VTK_HEXAHEDRON, dtype=np.uint8),
                               archive.world_positions())
    for name, frames in archive.fields.items():
        if frames:
            grid.point_data[name] = np.array(archive.field(name, frame if frame is not None else frames[0]))
    return grid


def pyvista_to_arrays(grid: Any) -> tuple[np.ndarray, np.ndarray, list[str], list[np.ndarray]]:
    """Positions, hexahedra and point fields of a pyvista dataset, as _core.bake_arrays takes them."""
    pv = _pyvista()
    if not isinstance(grid, pv.UnstructuredGrid):
        grid = grid.cast_to_unstructured_grid()
    types = np.asarray(grid.celltypes)
    other = np.unique(types[types != VTK_HEXAHEDRON])
    if other.size:
        from . import Error

        raise Error(f"from_pyvista: only VTK_HEXAHEDRON cells ({VTK_HEXAHEDRON}) can be baked; "
                    f"the grid has cells of VTK types {', '.join(map(str, other))}")
    cells = np.ascontiguousarray(grid.cell_connectivity.reshape(-1, 8), dtype=np.int64)
    names: list[str] = []
    values: list[np.ndarray] = []
    point_data = dict(grid.point_data)
    if grid.cell_data:
        averaged = grid.cell_data_to_point_data()
        for key in grid.cell_data:
            if key not in point_data:
                point_data[key] = averaged.point_data[key]
    for key, array in point_data.items():
        a = np.asarray(array, dtype=np.float32)
        if a.ndim == 1:
            names.append(key)
            values.append(np.ascontiguousarray(a))
        elif a.ndim == 2 and a.shape[1] == 3:
            for k, axis in enumerate("xyz"):
                names.append(f"{key}_{axis}")
                values.append(np.ascontiguousarray(a[:, k]))
    vertices = np.ascontiguousarray(grid.points, dtype=np.float64)
    return vertices, cells, names, values
