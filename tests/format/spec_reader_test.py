"""Holds schemas/ARCHIVE.md to "a reader written from this document alone locates points through
every structure": bakes archives with all four structures (seam and axis cells included), reads
them with the parser generated from schemas/cylacc.ksy, and locates a few hundred points through
each structure with tests/format/spec_reader.py, which follows only the spec. For every point
and structure it compares with the C++ locator (archive_dump --locate):
  - the (r, θ, h) of the spec's conversion, bit for bit;
  - for a grid, the leaf, and that the C++ answer is among the leaf's candidates after exactly
    the cells the C++ tested;
  - for a BVH, that the spec's traversal order reproduces the C++ counts of internal nodes,
    leaves and cells up to the answer;
and across structures, that every structure finds a cell for the same points and that each
answer is a candidate of every structure (all four are conservative as the spec reads them).

usage: spec_reader_test.py --node NODE --source-dir DIR --dump-exe EXE --bake-exe EXE --work-dir DIR
"""
import json
import random
import subprocess
import sys

import numpy as np

from ksy_support import Failures, bake, compile_parser, parse, test_arguments
from spec_reader import BVHS, GRIDS, SpecArchive, SpecConstants, f32

result = Failures("spec_reader_test")
check = result.check
POINTS_PER_ARCHIVE = 400


def sample_points(positions, hexes, seed):
    """Points where location goes wrong: cell centres, vertices (shared by up to 8 cells), points
    beside the θ = 0 seam and the axis, and uniform ones in and around the mesh."""
    rng = random.Random(seed)
    pos = np.array([(p.x, p.y, p.z) for p in positions], dtype=np.float64)
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    points = []
    for _ in range(120):
        corners = pos[hexes[rng.randrange(len(hexes))].vertices]
        points.append(tuple(corners.mean(axis=0)))
    for _ in range(60):
        points.append(tuple(pos[rng.randrange(len(pos))]))
    for _ in range(80):
        x, _, z = pos[rng.randrange(len(pos))]
        r = abs(x) + rng.uniform(0.0, 1e-3)
        points.append((r, rng.choice([0.0, -0.0, 1e-9, -1e-9, -1e-7 * r, 1e-7 * r]), z))
    for _ in range(40):
        z = rng.uniform(lo[2], hi[2])
        points.append((rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6), z))
    margin = 0.05 * (hi - lo)
    while len(points) < POINTS_PER_ARCHIVE:
        points.append(tuple(rng.uniform(lo[a] - margin[a], hi[a] + margin[a]) for a in range(3)))
    return [tuple(f32(c) for c in p) for p in points]


def check_grid(what, grid, q, cxx):
    leaf, candidates = grid.candidates(q)
    check(leaf == cxx["leaf"], "%s: leaf %s, C++ %s" % (what, leaf, cxx["leaf"]))
    cell = cxx["cell"]
    if cell is None:
        check(cxx["cells_tested"] == len(candidates), "%s: no cell after %d of %d candidates"
              % (what, cxx["cells_tested"], len(candidates)))
    else:
        check(cell in candidates and candidates.index(cell) + 1 == cxx["cells_tested"],
              "%s: C++ finds cell %d after %d tests; candidates %s" % (what, cell, cxx["cells_tested"], candidates))
    return candidates


def check_bvh(what, bvh, q, cxx):
    counts = {"internal": 0, "leaf": 0, "cell": 0, "invalid": 0}
    candidates = []
    answered = False
    for event, value in bvh.events(q):
        if not answered:
            counts[event] += 1
        if event == "cell":
            candidates.append(value)
            answered = answered or value == cxx["cell"]
    check(counts["invalid"] == 0, "%s: the spec's traversal finds the tree invalid" % what)
    check(cxx["cell"] is None or cxx["cell"] in candidates, "%s: C++ cell %s not a candidate" % (what, cxx["cell"]))
    got = (counts["internal"], counts["leaf"], counts["cell"])
    want = (cxx["internal_nodes_visited"], cxx["leaf_nodes_visited"], cxx["cells_tested"])
    check(got == want, "%s: (internal, leaves, cells) up to the answer %s, C++ %s" % (what, got, want))
    return candidates


def check_archive(name, archive, points, located, seam_cells):
    """Compares every point and structure; returns the counts the caller checks for coverage."""
    structures = {**archive.grids, **archive.bvhs}
    check(sorted(structures) == sorted(GRIDS + BVHS), "%s: structures %s" % (name, sorted(structures)))
    check(sorted(located["structures"]) == sorted(s + "_header" for s in structures),
          "%s: C++ structures %s" % (name, sorted(located["structures"])))
    found = seam = 0
    for i, p in enumerate(points):
        r, theta, h = (float(c) for c in archive.constants.cylindrical(p))
        check(tuple(located["cylindrical"][i]) == (r, theta, h),
              "%s point %d: (r, θ, h) = %r, C++ %r" % (name, i, (r, theta, h), located["cylindrical"][i]))
        answers, candidates = {}, {}
        for s, structure in structures.items():
            cxx = located["structures"][s + "_header"][i]
            what = "%s point %d %r through %s" % (name, i, p, s)
            check(cxx["invalid_references"] == 0, "%s: C++ counts invalid references" % what)
            q = archive.coordinates(structure.space, p)
            check_one = check_grid if s in GRIDS else check_bvh
            candidates[s] = set(check_one(what, structure, q, cxx))
            answers[s] = cxx["cell"]
        what = "%s point %d %r" % (name, i, p)
        check(len({a is None for a in answers.values()}) == 1, "%s: found by some structures only: %s" % (what, answers))
        check(answers["cart_grid"] == answers["cyl_grid"], "%s: the grids differ: %s" % (what, answers))
        for s, cell in answers.items():
            missing = [t for t in structures if cell is not None and cell not in candidates[t]]
            check(not missing, "%s: cell %s (from %s) is no candidate of %s" % (what, cell, s, missing))
        found += answers["cart_grid"] is not None
        seam += answers["cyl_bvh"] in seam_cells
    return found, seam


def main():
    args = test_arguments(__doc__)
    module = compile_parser(args.node, args.source_dir, args.work_dir / "generated", debug=False)
    constants = SpecConstants((args.source_dir / "schemas/ARCHIVE.md").read_text())
    parts = {"inlet": ["synthetic:inlet:0.002", "--frames", "0"], "rotor": ["synthetic:rotor:0.002", "--frames", "0"],
             # Two-float positions: the traversals read hi alone, the C++ tests cells in binary64.
             "rotor_two_float": ["synthetic:rotor:0.002", "--frames", "0", "--positions", "two-float"]}
    total = found = seam = 0
    for seed, (name, options) in enumerate(parts.items()):
        path = bake(args.bake_exe, args.work_dir / (name + ".cylacc"), options)
        archive = SpecArchive(parse(module, path.read_bytes(), debug=False), constants)
        points = sample_points(archive.records("positions"), archive.records("hexes"), seed)
        points_path = path.with_suffix(".points")
        np.array(points, dtype=np.float32).tofile(points_path)
        out = path.with_suffix(".located.json")
        subprocess.run([args.dump_exe, "--locate", str(path), str(points_path), str(out)], check=True)
        located = json.loads(out.read_text())
        check(located["points"] == len(points), "%s: C++ located %d points" % (name, located["points"]))
        seam_cells = {b.cell for b in archive.records("cell_cyl_boxes") if b.crosses_seam}
        f, s = check_archive(name, archive, points, located, seam_cells)
        total, found, seam = total + len(points), found + f, seam + s
    # A test that compared too little proves nothing.
    check(total >= 2 * POINTS_PER_ARCHIVE, "only %d points" % total)
    check(found >= total // 4 and found < total, "%d of %d points in the mesh" % (found, total))
    check(seam >= 5, "only %d points located in seam cells" % seam)
    return result.finish("%d points, %d in the mesh, %d in seam cells, 4 structures each" % (total, found, seam))


if __name__ == "__main__":
    sys.exit(main())
