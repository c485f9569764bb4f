#!/usr/bin/env python3
"""Two-float positions against float32 on the same mesh and the same path: location throughput,
bytes per vertex and archive size, in the same run.

Each mesh is baked three times with the same structures: `--positions float32`; `--positions
auto`, as the bake chooses (two-float positions where float32 loses cells, with only those cells
and their neighbours located in double, the `double_cells` set: docs/DESIGN.md §1.7); and
`--positions two-float`, every cell located in double. The same points are located through each
archive by bench/batch_locate_bench (one thread, the C++ batch locate of cylacc-probe and
Python), alternating the three archives, best of --rounds. Two point sets: uniform in the mesh's
box, and lines (consecutive points along random rays, what coherent location walks); in the wall
sectors, points in the layers themselves and radial lines across them. Meshes: wall sectors with
first cells of 1e-6, 1e-7 and 1e-9 m at 0.1 m from the axis (tests/bounds/wall_sector.py; float32
loses samples in them, tests/oracles/two_float_test.cpp), the synthetic rotor, and the OpenFOAM
mixer (tests/mesh/data/openfoam_mixer.vtu), where auto stores float32. The figures are ratios
against float32 of this run, with the machine and its load named; in the wall sectors, where the
archives differ, callgrind's instruction counts for the first --callgrind-points points too, which
a shared machine's load does not move.

    .venv/bin/python bench/two_float_bench.py --build build [--rounds 5] [--points 300000] [--out bench/results/two_float.json]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from machine import cpu_name

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests/bounds"))
from wall_sector import wall_radii, write_wall_sector  # noqa: E402


# float32 alone; as the bake chooses (two-float with only the cells float32 loses and their
# neighbours in double, where it loses some); two-float with every cell in double.
CONTENDERS = ("float32", "auto", "two-float")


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


def locate_instructions(locate: str, archive: Path, points: Path, one_point: Path, structure: str) -> int:
    """Instructions callgrind counts in locating `points` (best_seconds aside, repeatable): the whole
    run's count less that of a run over one point, which opens the same archive and reads a file."""
    def collected(path: Path) -> int:
        run = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", locate, str(archive),
                              str(path), "--structure", structure, "--threads", "1", "--repeats", "1"],
                             check=True, capture_output=True, text=True)
        return int(re.search(r"Collected : (\d+)", run.stderr).group(1))
    return collected(points) - collected(one_point)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", type=Path, default=Path("build"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--points", type=int, default=300000)
    parser.add_argument("--rotor-scale", type=float, default=0.25)
    parser.add_argument("--structures", default="cyl-bvh,cyl-grid")
    parser.add_argument("--callgrind-points", type=int, default=20000,
                        help="points per set whose location callgrind counts in the wall sectors, where the "
                             "archives differ (0: none)")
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
        for first in (1e-6, 1e-7, 1e-9):
            path = tmp / f"wall-{first:g}.vtk"
            write_wall_sector(path, first)
            meshes.append((f"wall sector, first cell {first:g} m", str(path), first))
        meshes.append((f"synthetic rotor, scale {args.rotor_scale:g}", f"synthetic:rotor:{args.rotor_scale:g}", None))
        meshes.append(("OpenFOAM mixer (blockMesh, foamToVTK)", str(ROOT / "tests/mesh/data/openfoam_mixer.vtu"), None))
        for name, source, wall_first in meshes:
            archives, reports = {}, {}
            for positions in CONTENDERS:
                archives[positions] = tmp / f"{len(results)}-{positions}.cylacc"
                report = json.loads(subprocess.run(
                    [bake, source, "-o", str(archives[positions]), "--positions", positions, "--periodic", "none",
                     "--structures", args.structures, "--json"], check=True, capture_output=True, text=True).stdout)
                sections = {s["name"]: s["uncompressed_bytes"] for s in report["sections"]}
                reports[positions] = {
                    "vertices": report["vertices"], "cells": report["cells"], "file_bytes": report["file_bytes"],
                    "stored": report["positions"], "double_cells": report["double_cells"],
                    "position_bytes_per_vertex": (sections.get("positions", 0) + sections.get("position_residuals", 0))
                    / report["vertices"]}
            lo, hi = mesh_box(bake, source)
            entry = {"mesh": name, "cells": reports["float32"]["cells"], "vertices": reports["float32"]["vertices"],
                     "stored": {p: reports[p]["stored"] for p in CONTENDERS},
                     "double_cells": {p: reports[p]["double_cells"] for p in CONTENDERS},
                     "bytes_per_vertex": {p: reports[p]["position_bytes_per_vertex"] for p in CONTENDERS},
                     "file_bytes": {p: reports[p]["file_bytes"] for p in CONTENDERS},
                     "runs": []}
            sets = wall_point_sets(wall_first, args.points, 7) if wall_first else point_sets(lo, hi, args.points, 7)
            for set_name, pts in sets.items():
                points = tmp / f"{set_name}.npy"
                np.save(points, pts)
                for structure in structures:
                    best = {p: math.inf for p in CONTENDERS}
                    found = {}
                    for _ in range(args.rounds):
                        for positions in CONTENDERS:  # alternated
                            seconds, hits = locate_seconds(locate, archives[positions], points, structure)
                            best[positions] = min(best[positions], seconds)
                            found[positions] = hits
                    run = {"points": set_name, "structure": structure, "count": len(pts), "seconds": best,
                           "found": found,
                           "time_over_float32": {p: best[p] / best["float32"] for p in CONTENDERS if p != "float32"}}
                    if wall_first and args.callgrind_points > 0 and shutil.which("valgrind"):
                        few, one = tmp / f"{set_name}-few.npy", tmp / f"{set_name}-one.npy"
                        np.save(few, pts[:args.callgrind_points])
                        np.save(one, pts[:1])
                        count = {p: locate_instructions(locate, archives[p], few, one, structure) for p in CONTENDERS}
                        run["callgrind"] = {"points": min(len(pts), args.callgrind_points), "instructions": count,
                                            "over_float32": {p: count[p] / count["float32"] for p in CONTENDERS
                                                             if p != "float32"}}
                    entry["runs"].append(run)
            results.append(entry)
    load_after = os.getloadavg()
    out = {"machine": f"{cpu_name()}, {os.cpu_count()} hardware threads", "threads": 1,
           "rounds": args.rounds, "load_before": load_before, "load_after": load_after, "meshes": results}
    print(report_text(out), end="")
    if args.out:
        args.out.write_text(json.dumps(out, indent=2) + "\n")
        args.out.with_suffix(".txt").write_text(report_text(out))


def report_text(out: dict) -> str:
    lines = [f"Positions as the bake chooses them (auto) and two-float for every cell against float32, same mesh, same "
             f"path ({out['machine']}; one thread; best of {out['rounds']}, alternated; load "
             f"{out['load_before'][0]:.2f} before, {out['load_after'][0]:.2f} after)", ""]
    for m in out["meshes"]:
        auto = ("auto stores float32 (the same archive)" if m["stored"]["auto"] == "float32" else
                f"auto stores two-float, {m['double_cells']['auto']} of {m['cells']} cells in double")
        lines.append(f"{m['mesh']}: {m['cells']} cells, {m['vertices']} vertices; {auto}; positions "
                     f"{m['bytes_per_vertex']['float32']:.0f} B per vertex float32, {m['bytes_per_vertex']['auto']:.0f} "
                     f"auto, {m['bytes_per_vertex']['two-float']:.0f} two-float; archive "
                     f"{m['file_bytes']['auto'] / m['file_bytes']['float32']:.3f}x auto, "
                     f"{m['file_bytes']['two-float'] / m['file_bytes']['float32']:.3f}x two-float")
        for r in m["runs"]:
            rate = {p: r["count"] / r["seconds"][p] / 1e6 for p in CONTENDERS}
            lines.append(f"  {r['points']:12s} {r['structure']:9s} float32 {rate['float32']:5.2f} M/s "
                         f"({r['found']['float32']} found); auto {rate['auto']:5.2f} M/s ({r['found']['auto']}): time "
                         f"{r['time_over_float32']['auto']:.3f}x; every cell in double {rate['two-float']:5.2f} M/s "
                         f"({r['found']['two-float']}): time {r['time_over_float32']['two-float']:.3f}x")
            if "callgrind" in r:
                cg = r["callgrind"]
                lines.append(f"  {'':12s} {'':9s} callgrind, {cg['points']} points: float32 "
                             f"{cg['instructions']['float32'] / cg['points']:.0f} instructions per point; auto "
                             f"{cg['over_float32']['auto']:.3f}x; every cell in double {cg['over_float32']['two-float']:.3f}x")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
