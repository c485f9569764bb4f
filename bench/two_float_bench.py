#!/usr/bin/env python3
"""Two-float positions against float32 on the same mesh and the same path: location throughput,
bytes per vertex and archive size, in the same run.

Each mesh is baked twice with the same structures, `--positions float32` and `--positions
two-float` (a float32 residual beside each position, cells located in double: docs/DESIGN.md
§1.7), and the same points are located through each archive by bench/batch_locate_bench (one
thread, the C++ batch locate of cylacc-probe and Python), alternating the two archives, best of
--rounds. Two point sets: uniform in the mesh's box, and lines (consecutive points along random
rays, what coherent location walks); in the wall sectors, points in the layers themselves and
radial lines across them. Meshes: wall sectors with first cells of 1e-6 and 1e-9 m at
0.1 m from the axis (written here; float32 loses samples in them, tests/oracles/two_float_test.cpp),
the synthetic rotor, and the OpenFOAM mixer (tests/mesh/data/openfoam_mixer.vtu). The figures are
ratios two-float / float32 of this run, with the machine and its load named.

    .venv/bin/python bench/two_float_bench.py --build build [--rounds 5] [--points 300000] [--out bench/results/two_float.json]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from machine import cpu_name

ROOT = Path(__file__).resolve().parent.parent


def wall_radii(first: float, layers: int = 24) -> list[float]:
    radii = [0.1]
    for k in range(layers):
        radii.append(radii[-1] + first * 1.3**k)
    return radii


def write_wall_sector(path: Path, first: float) -> None:
    """The wall mesh of tests/cli/bake_cli_test.cpp: an annular sector about z, the wall at
    r = 0.1 m, radial layers from `first` metres growing by 1.3, 16 cells over 22.5° in θ, 4 in h."""
    radii = wall_radii(first)
    nt, nh, nr = 16, 4, len(radii)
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


def point_sets(lo: np.ndarray, hi: np.ndarray, n: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    uniform = lo + (hi - lo) * rng.random((n, 3))
    rays, per_ray = max(1, n // 1000), 1000
    origin = lo + (hi - lo) * rng.random((rays, 3))
    direction = rng.normal(size=(rays, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    t = np.linspace(0.0, 0.5 * float(np.linalg.norm(hi - lo)), per_ray)
    lines = (origin[:, None, :] + t[None, :, None] * direction[:, None, :]).reshape(-1, 3)
    return {"uniform": uniform, "lines": lines[:n]}


def wall_point_sets(first: float, n: int, seed: int) -> dict[str, np.ndarray]:
    """Points in the wall cells themselves (a box around a shell 2 µm thick holds almost none):
    random parametric coordinates in [0.01, 0.99]³ mapped through each layer's cells alike by
    their trilinear map (the cells' faces are chords, 7.5 µm inside the arcs), shuffled; and
    radial lines, four points per layer outward along each."""
    rng = np.random.default_rng(seed)
    radii = np.array(wall_radii(first))
    layers = len(radii) - 1

    def trilinear(i: np.ndarray, j: np.ndarray, k: np.ndarray, u: np.ndarray, v: np.ndarray, w: np.ndarray) -> np.ndarray:
        theta0, theta1 = (math.pi / 8) * j / 16, (math.pi / 8) * (j + 1) / 16
        out = np.zeros((len(i), 3))
        for du, dv, dw in [(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)]:
            weight = (u if du else 1 - u) * (v if dv else 1 - v) * (w if dw else 1 - w)
            r, theta, h = radii[i + du], theta1 if dv else theta0, 0.005 * (k + dw)
            out += weight[:, None] * np.stack([r * np.cos(theta), r * np.sin(theta), h], 1)
        return out

    def parameter(count: int) -> np.ndarray:
        return rng.uniform(0.01, 0.99, count)

    cells = trilinear(rng.integers(0, layers, n), rng.integers(0, 16, n), rng.integers(0, 4, n),
                      parameter(n), parameter(n), parameter(n))
    per_line = 4 * layers
    count = max(1, n // per_line) * per_line
    step = np.tile(np.repeat(np.arange(layers), 4), count // per_line)
    fraction = np.tile([0.125, 0.375, 0.625, 0.875], count // 4)
    j = np.repeat(rng.integers(0, 16, count // per_line), per_line)
    k = np.repeat(rng.integers(0, 4, count // per_line), per_line)
    v = np.repeat(parameter(count // per_line), per_line)
    w = np.repeat(parameter(count // per_line), per_line)
    return {"in cells": cells, "radial lines": trilinear(step, j, k, fraction, v, w)}


def mesh_box(bake: str, source: str) -> tuple[np.ndarray, np.ndarray]:
    dry = json.loads(subprocess.run([bake, source, "--dry-run", "--json", "--periodic", "none"], check=True,
                                    capture_output=True, text=True).stdout)
    box = dry["bounding_box"]
    return np.array(box["min"], float), np.array(box["max"], float)


def locate_seconds(locate: str, archive: Path, points: Path, structure: str) -> tuple[float, int]:
    out = subprocess.run([locate, str(archive), str(points), "--structure", structure, "--threads", "1",
                          "--repeats", "3"], check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    return j["best_seconds"], j["found"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", type=Path, default=Path("build"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--points", type=int, default=300000)
    parser.add_argument("--rotor-scale", type=float, default=0.25)
    parser.add_argument("--structures", default="cyl-bvh,cyl-grid")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    bake = str(args.build / "preprocess/cylacc-bake")
    locate = str(args.build / "bench/batch_locate_bench")
    structures = args.structures.split(",")
    load_before = os.getloadavg()
    results = []
    with tempfile.TemporaryDirectory() as tmp_text:
        tmp = Path(tmp_text)
        meshes = []
        for first in (1e-6, 1e-9):
            path = tmp / f"wall-{first:g}.vtk"
            write_wall_sector(path, first)
            meshes.append((f"wall sector, first cell {first:g} m", str(path), first))
        meshes.append((f"synthetic rotor, scale {args.rotor_scale:g}", f"synthetic:rotor:{args.rotor_scale:g}", None))
        meshes.append(("OpenFOAM mixer (blockMesh, foamToVTK)", str(ROOT / "tests/mesh/data/openfoam_mixer.vtu"), None))
        for name, source, wall_first in meshes:
            archives = {}
            for positions in ("float32", "two-float"):
                archives[positions] = tmp / f"{len(results)}-{positions}.cylacc"
                report = json.loads(subprocess.run(
                    [bake, source, "-o", str(archives[positions]), "--positions", positions, "--periodic", "none",
                     "--structures", args.structures, "--json"], check=True, capture_output=True, text=True).stdout)
                sections = {s["name"]: s["uncompressed_bytes"] for s in report["sections"]}
                archives[positions + " report"] = {
                    "vertices": report["vertices"], "cells": report["cells"], "file_bytes": report["file_bytes"],
                    "position_bytes_per_vertex": (sections.get("positions", 0) + sections.get("position_residuals", 0))
                    / report["vertices"]}
            lo, hi = mesh_box(bake, source)
            entry = {"mesh": name, "cells": archives["float32 report"]["cells"],
                     "vertices": archives["float32 report"]["vertices"],
                     "bytes_per_vertex": {p: archives[p + " report"]["position_bytes_per_vertex"] for p in ("float32", "two-float")},
                     "file_bytes": {p: archives[p + " report"]["file_bytes"] for p in ("float32", "two-float")},
                     "runs": []}
            sets = wall_point_sets(wall_first, args.points, 7) if wall_first else point_sets(lo, hi, args.points, 7)
            for set_name, pts in sets.items():
                points = tmp / f"{set_name}.npy"
                np.save(points, pts)
                for structure in structures:
                    best = {"float32": math.inf, "two-float": math.inf}
                    found = {}
                    for _ in range(args.rounds):
                        for positions in ("float32", "two-float"):  # alternated
                            seconds, hits = locate_seconds(locate, archives[positions], points, structure)
                            best[positions] = min(best[positions], seconds)
                            found[positions] = hits
                    entry["runs"].append({
                        "points": set_name, "structure": structure, "count": len(pts),
                        "seconds": best, "found": found,
                        "two_float_over_float32_time": best["two-float"] / best["float32"]})
            results.append(entry)
    load_after = os.getloadavg()
    out = {"machine": f"{cpu_name()}, {os.cpu_count()} hardware threads", "threads": 1,
           "rounds": args.rounds, "load_before": load_before, "load_after": load_after, "meshes": results}
    lines = [f"Two-float against float32 positions, same mesh, same path ({out['machine']}; one thread; best of "
             f"{args.rounds}, alternated; load {load_before[0]:.2f} before, {load_after[0]:.2f} after)", ""]
    for m in results:
        lines.append(f"{m['mesh']}: {m['cells']} cells, {m['vertices']} vertices; positions "
                     f"{m['bytes_per_vertex']['float32']:.0f} -> {m['bytes_per_vertex']['two-float']:.0f} B per vertex, "
                     f"archive {m['file_bytes']['two-float'] / m['file_bytes']['float32']:.3f}x")
        for r in m["runs"]:
            lines.append(f"  {r['points']:12s} {r['structure']:9s} float32 {r['count'] / r['seconds']['float32'] / 1e6:6.2f} M/s"
                         f" ({r['found']['float32']} found), two-float {r['count'] / r['seconds']['two-float'] / 1e6:6.2f} M/s"
                         f" ({r['found']['two-float']} found): time {r['two_float_over_float32_time']:.3f}x")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        args.out.write_text(json.dumps(out, indent=2) + "\n")
        args.out.with_suffix(".txt").write_text(text)


if __name__ == "__main__":
    main()
