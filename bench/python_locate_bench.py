#!/usr/bin/env python3
"""cylacc's Python locate against the C++ batch locate (batch_locate_bench) on the same points in
the same run: 10^6 points uniform in the part's box (incoherent) and 10^6 along radial lines
(coherent), through the archive's best structure with coherent location, on --threads.

Time: the C++ batch locate is timed with cell ids only and with the (u, v, w) that Python's locate
also returns, best of three runs inside its process (the first maps the archive's pages in, as
Python's open archive has them mapped already); each is alternated with three of Python's locates,
--rounds times, and the best of each is compared. Python's time includes what the C++ baseline does before
its clock: the check that every coordinate is finite and the conversion into the axis frame.

Instructions (--callgrind): the same comparison counted by valgrind's callgrind, repeatable on a
loaded machine. One locate's count is the difference between a process that locates twice and one
that locates once, so start-up, loading the points and the C++ baseline's conversion before its
clock cancel out; for Python the count includes the finite check and the conversion.

    PYTHONPATH=build/python .venv/bin/python bench/python_locate_bench.py [--part rotor:0.1] [--callgrind]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import cylacc

# Run under callgrind by --callgrind: locates the points of a .npy file COUNT times.
PYTHON_LOCATE_LOOP = """
import sys, numpy as np, cylacc
archive = cylacc.open(sys.argv[1]); points = np.load(sys.argv[2])
for _ in range(int(sys.argv[3])): archive.locate(points, threads=int(sys.argv[4]))
"""


def instructions(command: list[str]) -> int:
    """Instructions the command executes, counted by callgrind."""
    run = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *command],
                         capture_output=True, text=True, check=True, env={**os.environ})
    return int(re.search(r"Collected : (\d+)", run.stderr).group(1))


def one_call_instructions(command_for: callable) -> int:
    """Instructions of one call: a run making two calls less a run making one."""
    return instructions(command_for(2)) - instructions(command_for(1))


def main() -> None:
    here = Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=Path, default=here / "build")
    parser.add_argument("--out-dir", type=Path, default=here / "out" / "python-locate")
    parser.add_argument("--part", default="rotor:0.1", help="synthetic part and scale to bake")
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--threads", type=int, default=0, help="threads of both; 0: all")
    parser.add_argument("--callgrind", action="store_true", help="also count instructions with valgrind")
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

        def cpp_command(repeats: int, *extra: str) -> list[str]:
            return [str(bench), str(archive_path), str(path), "--repeats", str(repeats),
                    "--threads", str(args.threads), *extra]

        archive.locate(points, threads=args.threads)  # as the C++ baseline's first run: pages mapped in
        cpp, cpp_uvw, py = [], [], []
        for _ in range(args.rounds):
            for times, extra in ((cpp, []), (cpp_uvw, ["--uvw"])):
                run = json.loads(subprocess.run(cpp_command(3, *extra), capture_output=True, text=True,
                                                check=True).stdout)
                times.append(run["best_seconds"])
            for _ in range(3):  # as many timed runs as the C++ process makes, so both take the best of as many
                start = time.perf_counter()
                found = archive.locate(points, threads=args.threads)
                py.append(time.perf_counter() - start)
        assert int((found.cells >= 0).sum()) == run["found"], "Python and C++ found different points"
        result = {"points": name, "count": len(points), "found": run["found"], "structure": run["structure"],
                  "cpp_best_seconds": min(cpp), "cpp_with_uvw_best_seconds": min(cpp_uvw),
                  "python_best_seconds": min(py),
                  "python_over_cpp": min(py) / min(cpp), "python_over_cpp_with_uvw": min(py) / min(cpp_uvw)}
        if args.callgrind:
            python = [sys.executable, "-c", PYTHON_LOCATE_LOOP, str(archive_path), str(path)]
            result["instructions"] = {
                "cpp": one_call_instructions(lambda k: cpp_command(k)),
                "cpp_with_uvw": one_call_instructions(lambda k: cpp_command(k, "--uvw")),
                "python": one_call_instructions(lambda k: python + [str(k), str(args.threads)]),
            }
        results.append(result)
    machine = run["machine"]
    print(f"machine: {machine['cpu']}, {machine['hardware_threads']} threads, load {machine['load_average']}")
    print(f"archive: {archive_path.name}, {archive.cell_count} cells; threads {args.threads or 'all'}; "
          f"best of {args.rounds}, alternated")
    for r in results:
        print(f"  {r['points']:<20} {r['count']} points, {r['found']} found through {r['structure']}: "
              f"C++ {r['count'] / r['cpp_best_seconds'] / 1e6:.2f} M/s "
              f"({r['count'] / r['cpp_with_uvw_best_seconds'] / 1e6:.2f} with uvw), "
              f"Python {r['count'] / r['python_best_seconds'] / 1e6:.2f} M/s; "
              f"Python/C++ time {r['python_over_cpp']:.3f} ({r['python_over_cpp_with_uvw']:.3f} with uvw)")
        if "instructions" in r:
            i = r["instructions"]
            print(f"  {'':<20} instructions per point: C++ {i['cpp'] / r['count']:.1f} "
                  f"({i['cpp_with_uvw'] / r['count']:.1f} with uvw), Python {i['python'] / r['count']:.1f}; "
                  f"Python/C++ {i['python'] / i['cpp']:.3f} ({i['python'] / i['cpp_with_uvw']:.3f} with uvw)")
    (args.out_dir / "python_locate.json").write_text(
        json.dumps({"machine": machine, "threads": args.threads, "rounds": args.rounds, "results": results}, indent=2))


if __name__ == "__main__":
    main()
