"""The wall sector of tests/bounds/wall_sector.h for the Python tests and the benches: an annular
sector about z, the wall at r = 0.1 m, radial layers from `first` metres growing by 1.3, 16 cells
over 22.5° in θ, 4 in h ∈ [0, 0.02], written as a legacy VTK file with 17 digits, so that the
file holds the double coordinates exactly. float32's spacing at 0.1 m is 7.5·10⁻⁹ m."""
from __future__ import annotations

import math
from pathlib import Path

LAYERS, SECTOR_CELLS, HEIGHT_CELLS = 24, 16, 4


def wall_radii(first: float, layers: int = LAYERS) -> list[float]:
    radii = [0.1]
    for k in range(layers):
        radii.append(radii[-1] + first * 1.3**k)
    return radii


def write_wall_sector(path: Path, first: float) -> None:
    radii = wall_radii(first)
    nt, nh, nr = SECTOR_CELLS, HEIGHT_CELLS, len(radii)
    lines = ["# vtk DataFile Version 4.2", "wall sector", "ASCII", "DATASET UNSTRUCTURED_GRID",
             f"POINTS {nr * (nt + 1) * (nh + 1)} double"]
    for k in range(nh + 1):
        for j in range(nt + 1):
            theta = (math.pi / 8) * j / nt
            for r in radii:
                lines.append(f"{r * math.cos(theta):.17g} {r * math.sin(theta):.17g} {0.02 * k / nh:.17g}")

    def vid(i: int, j: int, k: int) -> int:
        return (k * (nt + 1) + j) * nr + i

    cells = [(vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k), vid(i, j, k + 1),
              vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1))
             for k in range(nh) for j in range(nt) for i in range(nr - 1)]
    lines.append(f"CELLS {len(cells)} {9 * len(cells)}")
    lines += ["8 " + " ".join(map(str, c)) for c in cells]
    lines.append(f"CELL_TYPES {len(cells)}")
    lines += ["12"] * len(cells)
    path.write_text("\n".join(lines) + "\n")
