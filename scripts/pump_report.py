"""Summarises scripts/pump-demo.sh's outputs as markdown: a picture of each part, archive sizes,
validation results and, per part and structure, the paper's counters and frame times with
cylindrical/Cartesian ratios, and per part the error against time of the sampling-distance sweep;
then the cell-data example's two pictures and how far apart its two samplings are."""
import json
import os
import sys

out, scale, size = sys.argv[1], sys.argv[2], sys.argv[3]
parts = ["diffuser", "inlet", "rotor"]
structures = ["cart-grid", "cyl-grid", "cart-bvh", "cyl-bvh"]


def load(path):
    with open(path) as f:
        return json.load(f)


first = load(os.path.join(out, f"{parts[0]}.cyl-bvh.json"))
print(f"# cylacc on the synthetic pump (scale {scale}, {size}x{size})\n")
print(f"Device: {first['device']}\n")
print("Pressure at frame 40, shaded (`--shading`), with isosurface-like bands (`--opacity bands`):\n")
print("| " + " | ".join(parts) + " |")
print("|" + "---|" * len(parts))
print("| " + " | ".join(f"![{part}]({part}.png)" for part in parts) + " |\n")
print("| part | archive MiB | validation | errors | warnings |")
print("|---|---|---|---|---|")
for part in parts:
    report = load(os.path.join(out, f"{part}.validate.json"))
    size_mib = os.path.getsize(os.path.join(out, f"{part}.cylacc")) / 2**20
    errors = sum(1 for f in report.get("findings", []) if f.get("severity") == "error")
    warnings = sum(1 for f in report.get("findings", []) if f.get("severity") == "warning")
    print(f"| {part} | {size_mib:.1f} | {'valid' if report.get('ok') else 'INVALID'} | {errors} | {warnings} |")

print("\nPer located sample: cells tested (grids), internal and leaf nodes visited (BVHs); GPU time from"
      " timestamp queries. Ratio = cylindrical / Cartesian.\n")
print("| part | structure | samples | located | cells tested / sample | internal / sample | leaf / sample | GPU s | ratio GPU s |")
print("|---|---|---|---|---|---|---|---|---|")
for part in parts:
    rows = {s: load(os.path.join(out, f"{part}.{s}.json")) for s in structures}
    for s in structures:
        c = rows[s]["counters"]
        found = max(c["samples_found"], 1)
        gpu = rows[s]["gpu_seconds"]
        base = rows["cart-" + s.split("-")[1]]["gpu_seconds"]
        ratio = f"{gpu / base:.2f}" if s.startswith("cyl") and gpu and base else ""
        print(f"| {part} | {s} | {c['samples']} | {c['samples_found']} | {c['cells_tested'] / found:.2f} | "
              f"{c['internal_nodes_visited'] / found:.2f} | {c['leaf_nodes_visited'] / found:.2f} | "
              f"{gpu if gpu is None else round(gpu, 3)} | {ratio} |")

print("\nError against time (`cylacc-render --sweep`): each render's linear RGBA against the double-precision"
      " CPU reference at a quarter of the finest step; * marks the Pareto front over GPU time and RMSE."
      " Plots: `sweep-PART/sweep.svg`.\n")
print("| part | structure | step | GPU ms | RMSE | max error | PSNR dB | front |")
print("|---|---|---|---|---|---|---|---|")
for part in parts:
    sweep = load(os.path.join(out, f"sweep-{part}", "sweep.json"))
    for r in sweep["rows"]:
        t = r["gpu_seconds"] if r["gpu_seconds"] is not None else r["wall_seconds"]
        psnr = "inf" if r["psnr"] is None else f"{r['psnr']:.1f}"
        print(f"| {part} | {r['structure']} | {r['step']:.3g} | {t * 1e3:.1f} | {r['rmse']:.2e} | "
              f"{r['max_error']:.2e} | {psnr} | {'*' if r['pareto'] else ''} |")

cavity = os.path.join(out, "sweep-cavity", "sweep.json")
if os.path.exists(cavity):
    sweep = load(cavity)
    versus = sweep["reference"]["renders"][1]["versus_first"]
    valid = load(os.path.join(out, "cavity.validate.json")).get("ok")
    print("\nCell data (OpenFOAM's foamToVTK output of its cavity, `tests/mesh/data/openfoam_cavity_cells.vtu`;"
          f" archive {'valid' if valid else 'INVALID'}): `U:x` averaged to the vertices (ParaView's Cell Data to"
          " Point Data) and piecewise constant (`--interpolation constant`), one range, [-0.25, 0.75] m/s."
          f" The two references differ by RMSE {versus['rmse']:.2e} (max {versus['max_error']:.2e}).\n")
    print("| averaged (trilinear) | piecewise constant |")
    print("|---|---|")
    print("| ![averaged](cavity.trilinear.png) | ![constant](cavity.constant.png) |")

cgns = os.path.join(out, "cgns-sector.validate.json")
if os.path.exists(cgns):
    valid = load(cgns).get("ok")
    print("\nCGNS (`tests/mesh/data/cgns_structured_transient.cgns`: two structured blocks of a sector, a"
          " cell-centred solution at two time steps, a declared rotational periodicity;"
          f" archive {'valid' if valid else 'INVALID'}): the velocity's radial part in the axis frame,"
          " `--field Velocity:radial --interpolation constant --frame 1`.\n")
    print("![CGNS sector](cgns-sector.png)")

passages = [part for part in ("rotor", "diffuser") if os.path.exists(os.path.join(out, f"{part}-passage.validate.json"))]
if passages:
    print("\nOne blade passage for the whole wheel (`synthetic:rotor-passage`, `synthetic:diffuser-passage`, folded"
          " by their declared periodicity; the oracles judge on the wheel replicated from the passage):\n")
    print("| part | copies | archive | wheel cells judged | agreement (worst structure) | picture |")
    print("|---|---|---|---|---|---|")
    for part in passages:
        report = load(os.path.join(out, f"{part}-passage.validate.json"))
        oracle = report.get("details", {}).get("oracle", {})
        wheel = oracle.get("periodic_wheel") or {}
        agreement = min((s["agreement"] for s in oracle.get("structures", [])), default=float("nan"))
        size_mib = os.path.getsize(os.path.join(out, f"{part}-passage.cylacc")) / 2**20
        print(f"| {part} | {wheel.get('copies', '?')} | {size_mib:.1f} MiB, {'valid' if report.get('ok') else 'INVALID'} |"
              f" {wheel.get('cells', '?')} | {agreement * 100:.3f}% | ![{part} wheel]({part}-passage.png) |")
