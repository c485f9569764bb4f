"""Archive.locate against an oracle by construction (points made inside known cells), the
trilinear map of the answer, every structure, and the GIL released."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import cylacc


def trilinear(corners: np.ndarray, uvw: np.ndarray) -> np.ndarray:
    """X(u, v, w) of docs/DESIGN.md §1.1 for (n, 8, 3) corners and (n, 3) parameters."""
    u, v, w = (uvw[:, k:k + 1] for k in range(3))
    n = [(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), u * v * (1 - w), (1 - u) * v * (1 - w),
         (1 - u) * (1 - v) * w, u * (1 - v) * w, u * v * w, (1 - u) * v * w]
    return sum(n[i] * corners[:, i, :] for i in range(8))


def points_inside(rotor, count: int, seed: int = 7):
    rng = np.random.default_rng(seed)
    cells = rng.integers(0, rotor.cell_count, count)
    uvw = rng.uniform(0.05, 0.95, (count, 3))
    corners = rotor.world_positions()[rotor.hexahedra[cells]]
    return trilinear(corners, uvw), cells


def test_points_made_inside_cells_are_found_where_their_cell_maps_them(rotor):
    points, _ = points_inside(rotor, 20000)
    for structure in rotor.structures:
        for hint in (True, False):
            found = rotor.locate(points, structure=structure, hint=hint)
            assert found.structure == structure
            assert (found.cells >= 0).all(), f"{structure}: a point inside a cell was not found"
            corners = rotor.world_positions()[rotor.hexahedra[found.cells]]
            back = trilinear(corners, found.uvw.astype(np.float64))
            assert np.abs(back - points).max() < 1e-5
            assert (found.uvw > -1e-3).all() and (found.uvw < 1 + 1e-3).all()


def test_points_outside_the_mesh_get_minus_one_and_nan(rotor):
    far = np.array([[10.0, 0.0, 0.0], [0.0, 0.0, 0.036], [0.0, 0.0, -5.0]])  # beyond, in the hub, below
    found = rotor.locate(far)
    np.testing.assert_array_equal(found.cells, [-1, -1, -1])
    assert np.isnan(found.uvw).all()
    assert rotor.locate(np.empty((0, 3))).cells.shape == (0,)


def test_bad_points_raise_one_clear_error(rotor):
    with pytest.raises(cylacc.Error, match=r"shape \(n, 3\)"):
        rotor.locate(np.zeros((4, 2)))
    with pytest.raises(cylacc.Error, match="point 1 has a coordinate that is not a finite number"):
        rotor.locate(np.array([[0.1, 0, 0], [np.nan, 0, 0]]))
    with pytest.raises(cylacc.Error, match="structure"):
        rotor.locate(np.zeros((1, 3)), structure="octree")


def test_two_threads_locate_concurrently_with_the_gil_released(rotor):
    points, _ = points_inside(rotor, 400000, seed=3)
    expected = rotor.locate(points, threads=1).cells
    results: dict[int, np.ndarray] = {}
    running = threading.Event()

    def work(k: int) -> None:
        running.set()
        results[k] = rotor.locate(points, threads=1).cells

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    running.wait()
    # While both locate, this thread keeps taking the GIL: it could not if locate held it.
    ticks = 0
    while any(t.is_alive() for t in threads):
        ticks += 1
        time.sleep(0.001)
    for t in threads:
        t.join()
    assert ticks > 20, f"the main thread ran only {ticks} times while two locates ran"
    for k in range(2):
        np.testing.assert_array_equal(results[k], expected)
