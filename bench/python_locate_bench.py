#!/usr/bin/env python3
"""cylacc's Python locate against the C++ batch locate (batch_locate_bench) on the same points in
the same run: 10^6 points uniform in the part's box (incoherent) and 10^6 along radial lines
(coherent), through the archive's best structure with coherent location, on --threads. The C++
batch locate is timed with cell ids only and with the (u, v, w) that Python's locate also returns;
each is timed alternately with Python, --rounds times, and the best of each is compared.

    PYTHONPATH=build/python .venv/bin/python bench/python_locate_bench.py [--part rotor:0.1]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import time
from pathlib import Path

import numpy as np

import cylacc


def main() -> None:
    here = Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=Path, default=here / "build")
    parser.add_argument("--out-dir", type=Path, default=here / "out" / "python-locate")
    parser.add_argument("--part", default="rotor:0.1", help="synthetic part and scale to bake")
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--threads", type=int, default=0, help="threads of both; 0: all")
    args = parser.parse_args()
    args.out_dir.mkdir(parents=True, exist_ok=True)
    archive_path = args.out_dir / (args.part.replace(":", "-") + ".cylacc")
    if not archive_path.exists():
        cylacc.bake("synthetic:" + args.part, archive_path, frames="0")
    archive = cylacc.open(archive_path)

    rng = np.random.default_rng(1)
    world = archive.world_positions()
    lo, hi = world.min(axis=0), world.max(axis=0)
    lines = args.points // 1000
    r = np.tile(np.linspace(0.0, np.hypot(hi[0], hi[1]), 1000), lines)
    theta = np.repeat(rng.uniform(0, 2 * np.pi, lines), 1000)
    z = np.repeat(rng.uniform(lo[2], hi[2], lines), 1000)
    sets = {"uniform in the box": rng.uniform(lo, hi, (args.points, 3)),
            "radial lines": np.column_stack([r * np.cos(theta), r * np.sin(theta), z])}

    bench = args.build / "bench" / "batch_locate_bench"
    results = []
    for name, points in sets.items():
        path = args.out_dir / "points.npy"
        np.save(path, points)
        cpp, cpp_uvw, py = [], [], []
        for _ in range(args.rounds):
            for times, extra in ((cpp, []), (cpp_uvw, ["--uvw"])):
                run = json.loads(subprocess.run([str(bench), str(archive_path), str(path), "--repeats", "1",
                                                 "--threads", str(args.threads), *extra],
                                                capture_output=True, text=True, check=True).stdout)
                times.append(run["best_seconds"])
            start = time.perf_counter()
            found = archive.locate(points, threads=args.threads)
            py.append(time.perf_counter() - start)
        assert int((found.cells >= 0).sum()) == run["found"], "Python and C++ found different points"
        results.append({"points": name, "count": len(points), "found": run["found"], "structure": run["structure"],
                        "cpp_best_seconds": min(cpp), "cpp_with_uvw_best_seconds": min(cpp_uvw),
                        "python_best_seconds": min(py),
                        "python_over_cpp": min(py) / min(cpp)})
    machine = run["machine"]
    print(f"machine: {machine['cpu']}, {machine['hardware_threads']} threads, load {machine['load_average']}")
    print(f"archive: {archive_path.name}, {archive.cell_count} cells; threads {args.threads or 'all'}; "
          f"best of {args.rounds}, alternated")
    for r in results:
        print(f"  {r['points']:<20} {r['count']} points, {r['found']} found through {r['structure']}: "
              f"C++ {r['count'] / r['cpp_best_seconds'] / 1e6:.2f} M/s "
              f"({r['count'] / r['cpp_with_uvw_best_seconds'] / 1e6:.2f} with uvw), "
              f"Python {r['count'] / r['python_best_seconds'] / 1e6:.2f} M/s, "
              f"Python/C++ time {r['python_over_cpp']:.3f}")
    (args.out_dir / "python_locate.json").write_text(
        json.dumps({"machine": machine, "threads": args.threads, "rounds": args.rounds, "results": results}, indent=2))


if __name__ == "__main__":
    main()
