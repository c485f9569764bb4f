#!/usr/bin/env python3
"""VTK's cell locators on the points bench/locate_peers_bench wrote: build time, memory and
queries per second of vtkStaticCellLocator and vtkCellTreeLocator, the query loop kept in C++
(vtkProbeFilter with the prebuilt locator), and agreement with cylacc's answers.

    vtk_locators.py --work-dir DIR [--parts diffuser,inlet,rotor] [--threads 1,2]
                    [--repeats 3] [--json FILE]

For each DIR/PART/ (mesh.vtu, points.f32, cylacc.u32, meta.json): the mesh gets a cell-data
array holding each cell's index, the probe copies the containing cell's tuple to each point, and
vtkValidPointMask says which points some cell holds, so the probe's output is "which cell".
Threads are vtkSMPTools threads (STDThread backend); the probe and the static locator's build
use them. Memory is the rise in resident memory over a locator's build (approximate: the
allocator may reuse freed pages). Agreement: the fraction of points where VTK's cell equals
cylacc's (the lowest-numbered containing cell by cylacc's float predicate) or neither finds
one; points on a face two cells share may legitimately go either way. Where they differ, VTK's
own parametric coordinates of the point in the cell it chose (vtkHexahedron.EvaluatePosition)
say how far outside that cell its tolerance reached.
"""
import argparse
import gc
import json
import os
import sys
import time

import numpy as np
import vtk
from vtk.util import numpy_support

NO_CELL = 0xFFFFFFFF
LOCATORS = {
    "vtkStaticCellLocator": vtk.vtkStaticCellLocator,
    "vtkCellTreeLocator": vtk.vtkCellTreeLocator,
}


def resident_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def read_part(part_dir):
    with open(os.path.join(part_dir, "meta.json")) as f:
        meta = json.load(f)
    t = time.perf_counter()
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(part_dir, meta["mesh"]))
    reader.Update()
    grid = reader.GetOutput()
    read_s = time.perf_counter() - t
    if grid.GetNumberOfCells() != meta["cells"]:
        raise SystemExit(f"{part_dir}: mesh has {grid.GetNumberOfCells()} cells, meta says {meta['cells']}")
    ids = numpy_support.numpy_to_vtk(np.arange(grid.GetNumberOfCells(), dtype=np.int32), deep=1)
    ids.SetName("cell_id")
    grid.GetCellData().AddArray(ids)
    pts = np.fromfile(os.path.join(part_dir, meta["points_file"]), dtype="<f4").reshape(-1, 3)
    ours = np.fromfile(os.path.join(part_dir, meta["cylacc_answers"]), dtype="<u4")
    if len(pts) != meta["points"] or len(ours) != len(pts):
        raise SystemExit(f"{part_dir}: point and answer counts do not match meta.json")
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(pts.astype(np.float64), deep=1))
    probe_input = vtk.vtkPolyData()
    probe_input.SetPoints(vtk_points)
    return meta, grid, probe_input, ours, read_s


def probe(grid, probe_input, locator):
    pf = vtk.vtkProbeFilter()
    pf.SetInputData(probe_input)
    pf.SetSourceData(grid)
    pf.SetCellLocator(locator)
    t = time.perf_counter()
    pf.Update()
    seconds = time.perf_counter() - t
    out = pf.GetOutput().GetPointData()
    cell = numpy_support.vtk_to_numpy(out.GetArray("cell_id")).astype(np.int64)
    mask = numpy_support.vtk_to_numpy(out.GetArray("vtkValidPointMask")).astype(bool)
    answers = np.where(mask, cell, NO_CELL).astype(np.uint32)
    return seconds, answers


def parametric_excursion(grid, points, cells, limit=2000):
    """How far outside its own cell VTK accepted each point: max(0, -min(pcoords), max(pcoords) - 1),
    by vtkHexahedron.EvaluatePosition, for up to `limit` points. 0 means inside."""
    out = []
    closest = [0.0, 0.0, 0.0]
    pcoords = [0.0, 0.0, 0.0]
    weights = [0.0] * 8
    sub_id = vtk.reference(0)
    dist2 = vtk.reference(0.0)
    for p, c in zip(points[:limit], cells[:limit]):
        cell = grid.GetCell(int(c))
        cell.EvaluatePosition([float(v) for v in p], closest, sub_id, pcoords, dist2, weights)
        out.append(max(0.0, -min(pcoords), max(pcoords) - 1.0))
    return np.array(out)


def run_locator(name, grid, probe_input, ours, threads, repeats):
    cls = LOCATORS[name]
    result = {"name": name, "runs": []}
    for th in threads:
        vtk.vtkSMPTools.Initialize(th)
        gc.collect()
        rss0 = resident_mib()
        locator = cls()
        locator.SetDataSet(grid)
        t = time.perf_counter()
        locator.BuildLocator()
        build_s = time.perf_counter() - t
        rise = resident_mib() - rss0
        # The first probe also says whether the filter rebuilt the locator: a prebuilt one is
        # used as is when the data set has not changed since.
        best, answers = None, None
        for _ in range(repeats):
            seconds, answers = probe(grid, probe_input, locator)
            best = seconds if best is None else min(best, seconds)
        n = len(answers)
        found = int(np.count_nonzero(answers != NO_CELL))
        same = (answers == ours)
        run = {
            "threads": th,
            "build_seconds": build_s,
            "resident_rise_mib": rise,
            "bytes_per_cell": rise * 1048576.0 / grid.GetNumberOfCells(),
            "probe_seconds": best,
            "queries_per_second": n / best if best > 0 else 0.0,
            "found": found,
            "agreement": float(np.count_nonzero(same)) / n,
            "vtk_only": int(np.count_nonzero((answers != NO_CELL) & (ours == NO_CELL))),
            "cylacc_only": int(np.count_nonzero((answers == NO_CELL) & (ours != NO_CELL))),
            "both_other_cell": int(np.count_nonzero((answers != NO_CELL) & (ours != NO_CELL) & ~same)),
        }
        if th == threads[0]:
            # Where VTK and cylacc differ, is VTK's cell one that holds the point (a shared face)
            # or one its tolerance let in?
            pts = numpy_support.vtk_to_numpy(probe_input.GetPoints().GetData())
            differ = np.nonzero((answers != NO_CELL) & ~same)[0]
            exc = parametric_excursion(grid, pts[differ], answers[differ])
            run["differing_checked"] = int(len(exc))
            if len(exc):
                run["differing_parametric_excursion"] = {
                    "median": float(np.median(exc)), "max": float(exc.max()),
                    "inside_1e-6": float(np.mean(exc <= 1e-6)), "inside_1e-3": float(np.mean(exc <= 1e-3))}
        result["runs"].append(run)
        print(f"  {name:22s} threads {th}: build {build_s:7.3f} s, +{rise:7.1f} MiB "
              f"({run['bytes_per_cell']:6.1f} B/cell), {run['queries_per_second']:10.0f} q/s, "
              f"found {found}, agreement {run['agreement']:.4f} "
              f"(VTK only {run['vtk_only']}, cylacc only {run['cylacc_only']}, other cell {run['both_other_cell']})",
              flush=True)
        if "differing_parametric_excursion" in run:
            e = run["differing_parametric_excursion"]
            print(f"    where they differ, VTK's cell holds the point to 1e-6 (parametric) for "
                  f"{e['inside_1e-6']:.3f}, to 1e-3 for {e['inside_1e-3']:.3f}; excursion median {e['median']:.2e}, "
                  f"max {e['max']:.2e} ({run['differing_checked']} checked)", flush=True)
        del locator
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--parts", default="diffuser,inlet,rotor")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json")
    args = ap.parse_args()
    if not vtk.vtkSMPTools.SetBackend("STDThread"):
        print("vtkSMPTools: STDThread backend not available, threads are ignored", file=sys.stderr)
    threads = [int(t) for t in args.threads.split(",")]
    report = {"peer": "vtk", "vtk_version": vtk.vtkVersion.GetVTKVersion(),
              "smp_backend": vtk.vtkSMPTools.GetBackend(), "repeats": args.repeats, "parts": []}
    print(f"VTK {report['vtk_version']}, SMP backend {report['smp_backend']}, threads {threads}, "
          f"best of {args.repeats}")
    for part in args.parts.split(","):
        part_dir = os.path.join(args.work_dir, part)
        if not os.path.isdir(part_dir):
            print(f"{part_dir}: missing, skipped", file=sys.stderr)
            continue
        meta, grid, probe_input, ours, read_s = read_part(part_dir)
        print(f"== {part} (scale in the work dir's run): {meta['cells']} cells, {meta['points']} points; "
              f"read {read_s:.2f} s", flush=True)
        pj = {"part": part, "cells": meta["cells"], "points": meta["points"], "read_seconds": read_s,
              "cylacc_found": int(np.count_nonzero(ours != NO_CELL)), "locators": []}
        for name in LOCATORS:
            pj["locators"].append(run_locator(name, grid, probe_input, ours, threads, args.repeats))
        report["parts"].append(pj)
        del grid, probe_input
        gc.collect()
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
