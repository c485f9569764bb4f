#!/usr/bin/env python3
"""One blade passage folded against the whole wheel it stands for: bake time, archive size and
frame time, in the same run.

The built-in rotor and diffuser are whole wheels of 7 and 12 identical pitches, and their passage
parts are exactly one pitch of them (tests/synthetic/pump_passage_test.cpp checks vertex for
vertex): `synthetic:rotor:S` is the wheel that replicating `synthetic:rotor-passage:S` gives. The
OpenFOAM mixer (tests/mesh/data/openfoam_mixer.vtu, a 90° sector) is folded by --periodic 4
against its whole wheel, which this script writes with VTK (the sector turned by k·90°, vectors
with it, appended) and the bake reads whole. Each pair is baked with the same structures and
frames, alternated, best of --rounds; then rendered (lavapipe or --device cpu) from the same
camera, alternated, best of --rounds. The figures are ratios wheel / folded measured in this run,
with the machine and its load named.

    .venv/bin/python bench/periodic_bench.py --build build [--scale 0.25] [--rounds 3] [--out bench/results/periodic.json]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

from machine import cpu_name


def timed(cmd: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def write_mixer_wheel(sector: Path, out: Path) -> None:
    """The mixer's sector turned by k·90° about z (point and cell vectors with it), appended."""
    import vtk

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(sector))
    append = vtk.vtkAppendFilter()
    for k in range(4):
        turn = vtk.vtkTransform()
        turn.RotateZ(90.0 * k)
        copy = vtk.vtkTransformFilter()
        copy.SetTransform(turn)
        copy.TransformAllInputVectorsOn()
        copy.SetInputConnection(reader.GetOutputPort())
        append.AddInputConnection(copy.GetOutputPort())
    writer = vtk.vtkXMLUnstructuredGridWriter()
    writer.SetFileName(str(out))
    writer.SetInputConnection(append.GetOutputPort())
    writer.SetDataModeToBinary()
    writer.Write()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", type=Path, default=Path("build"))
    parser.add_argument("--scale", type=float, default=0.25, help="fraction of the paper's cell counts")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--structures", default="all")
    parser.add_argument("--device", default="gpu", choices=["gpu", "cpu"])
    parser.add_argument("--size", default="384x384")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    bake = str(args.build / "preprocess/cylacc-bake")
    render = str(args.build / "runtime/cylacc-render")
    load_before = os.getloadavg()
    results = []
    device_name = args.device
    with tempfile.TemporaryDirectory() as tmp:
        mixer = Path(__file__).resolve().parents[1] / "tests/mesh/data/openfoam_mixer.vtu"
        mixer_wheel = Path(tmp) / "mixer-wheel.vtu"
        write_mixer_wheel(mixer, mixer_wheel)
        pairs = [("rotor", 7, [f"synthetic:rotor:{args.scale}"], [f"synthetic:rotor-passage:{args.scale}"], args.scale),
                 ("diffuser", 12, [f"synthetic:diffuser:{args.scale}"], [f"synthetic:diffuser-passage:{args.scale}"],
                  args.scale),
                 ("mixer (OpenFOAM)", 4, [str(mixer_wheel), "--periodic", "none"], [str(mixer), "--periodic", "4"], 1)]
        for part, copies, wheel_input, folded_input, scale in pairs:
            entry = {"part": part, "copies": copies, "scale": scale}
            paths = {}
            bake_seconds = {"wheel": [], "passage": []}
            for _ in range(args.rounds):
                for kind, spec in (("wheel", wheel_input), ("passage", folded_input)):
                    paths[kind] = Path(tmp) / f"{part.split()[0]}-{kind}.cylacc"
                    bake_seconds[kind].append(timed([bake, *spec, "-o", str(paths[kind]), "--structures", args.structures,
                                                     "--frames", "0", "--threads", str(args.threads), "--quiet"]))
            sizes = {k: paths[k].stat().st_size for k in paths}
            camera = "azimuth=30:elevation=40"
            render_seconds = {"wheel": [], "passage": []}
            for _ in range(args.rounds):
                for kind in ("wheel", "passage"):
                    out = Path(tmp) / f"{part.split()[0]}-{kind}.png"
                    report_path = Path(tmp) / f"{part.split()[0]}-{kind}.json"
                    cmd = [render, str(paths[kind]), "-o", str(out), "--size", args.size, "--camera", camera,
                           "--json", str(report_path)]
                    if args.device == "cpu":
                        cmd += ["--device", "cpu"]
                    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                    report = json.loads(report_path.read_text())
                    device_name = report.get("device", args.device)
                    # the frame itself: the GPU's dispatches, or the CPU's wall time
                    render_seconds[kind].append(report["gpu_seconds"] if args.device == "gpu" else report["wall_seconds"])
            entry["bake_seconds"] = {k: min(v) for k, v in bake_seconds.items()}
            entry["bake_speedup"] = entry["bake_seconds"]["wheel"] / entry["bake_seconds"]["passage"]
            entry["bytes"] = sizes
            entry["size_share"] = sizes["passage"] / sizes["wheel"]
            entry["size_allowed"] = 1.0 / copies + 0.05
            entry["render_seconds"] = {k: min(v) for k, v in render_seconds.items()}
            entry["render_ratio"] = entry["render_seconds"]["passage"] / entry["render_seconds"]["wheel"]
            results.append(entry)
            print(f"{part}: {copies} copies at scale {scale}: bake {entry['bake_seconds']['wheel']:.2f} s whole, "
                  f"{entry['bake_seconds']['passage']:.2f} s folded ({entry['bake_speedup']:.2f}x faster, "
                  f"N/2 = {copies / 2:.1f}); archive {sizes['passage'] / 2**20:.2f} MiB of {sizes['wheel'] / 2**20:.2f} MiB "
                  f"({entry['size_share']:.4f}, allowed 1/N + 5% = {entry['size_allowed']:.4f}); frame "
                  f"{entry['render_seconds']['passage']:.3f} s folded vs {entry['render_seconds']['wheel']:.3f} s whole "
                  f"({entry['render_ratio']:.2f}x the time)")
    machine = {"cpu": cpu_name(), "cores": os.cpu_count(), "load_before": load_before, "load_after": os.getloadavg(),
               "render_device": device_name}
    print(f"machine: {machine['cpu']}, {machine['cores']} hardware threads; load {load_before[0]:.2f} before, "
          f"{machine['load_after'][0]:.2f} after")
    if args.out:
        args.out.write_text(json.dumps({"machine": machine, "rounds": args.rounds, "results": results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
