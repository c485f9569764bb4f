"""Two-float positions from Python: a wall mesh with first cells of 1e-9 m at 0.1 m from the axis,
made with numpy and pyvista and baked by ``cylacc.from_pyvista`` (``--positions auto`` stores it
two-float), locates known-answer points given in double in their own cells; stored float32, the
same points are lost or misplaced."""
from __future__ import annotations

import numpy as np
import pyvista as pv

import cylacc


def wall_sector(first: float, layers: int = 24) -> tuple[pv.UnstructuredGrid, np.ndarray]:
    radii = 0.1 + np.concatenate([[0.0], np.cumsum(first * 1.3 ** np.arange(layers))])
    nt, nh, nr = 16, 4, len(radii)
    theta = np.linspace(0, np.pi / 8, nt + 1)
    h = np.linspace(0, 0.02, nh + 1)
    hh, tt, rr = np.meshgrid(h, theta, radii, indexing="ij")  # vertex (k, j, i) at index (k·(nt+1) + j)·nr + i
    points = np.column_stack([(rr * np.cos(tt)).ravel(), (rr * np.sin(tt)).ravel(), hh.ravel()])
    vid = lambda i, j, k: (k * (nt + 1) + j) * nr + i  # noqa: E731
    hexes = np.array([[vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k), vid(i, j, k + 1),
                       vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1)]
                      for k in range(nh) for j in range(nt) for i in range(nr - 1)])
    cells = np.column_stack([np.full(len(hexes), 8), hexes]).ravel()
    grid = pv.UnstructuredGrid(cells, np.full(len(hexes), pv.CellType.HEXAHEDRON, dtype=np.uint8), points)
    return grid, hexes


def known_answers(points: np.ndarray, hexes: np.ndarray, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Random parametric coordinates in [0.01, 0.99]^3 through random cells' trilinear maps, in double."""
    rng = np.random.default_rng(seed)
    cell = rng.integers(0, len(hexes), n)
    u, v, w = (rng.uniform(0.01, 0.99, n) for _ in range(3))
    corner_uvw = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    p = np.zeros((n, 3))
    for k, (a, b, c) in enumerate(corner_uvw):
        weight = (u if a else 1 - u) * (v if b else 1 - v) * (w if c else 1 - w)
        p += weight[:, None] * points[hexes[cell, k]]
    return p, cell


def test_two_float_wall_cells_locate_known_answers_from_python(tmp_path):
    grid, hexes = wall_sector(1e-9)
    p, own = known_answers(np.asarray(grid.points, dtype=float), hexes, 50000, 5)
    two_float = cylacc.from_pyvista(grid, tmp_path / "wall.cylacc", structures="cyl-bvh,cart-grid")
    float32 = cylacc.from_pyvista(grid, tmp_path / "wall32.cylacc", structures="cyl-bvh,cart-grid",
                                  positions="float32")
    for structure in ("cyl-bvh", "cart-grid"):
        found = two_float.locate(p, structure=structure)
        assert np.array_equal(found.cells, own), structure
        lost = float32.locate(p, structure=structure)
        assert np.count_nonzero(lost.cells != own) > 100, structure
