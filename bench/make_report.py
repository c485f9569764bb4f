#!/usr/bin/env python3
"""Writes bench/results/REPORT.md from the JSON the benchmark programs left in bench/results/
(bench/run_benchmarks.sh runs them all and then this), with the plots fig9.svg and fig10.svg.
Standard library only."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_figures import RENDER_NAME, cpu_frame_seconds, figure9, figure10  # noqa: E402
from report_format import RESULTS, g, load, r, table  # noqa: E402
from report_peers import PEERS_HEADLINE, STRUCTURE_NAMES, place_peers_headline, write_peers  # noqa: E402

PAPER = ("the paper cylacc implements, \"Cylindrical acceleration structures for large hexahedral volume "
         "visualization\", section 7, Tables 2 and 3 (measured there on a GeForce GTX TITAN, 768×768 frames)")


def frame_size(frames):
    f = next((f for fs in frames.values() for f in fs.values()), None)
    return f"{f['size'][0]}×{f['size'][1]}" if f else "no"


def sweep_size(sweeps):
    sw = next(iter(sweeps.values()), None)
    return sw["size"][0] if sw else 0


def frame_time_ratio(part_frames, cartesian, cylindrical, paper_fps):
    """Cylindrical / Cartesian Vulkan frame time, with the paper's (from its frames per second)."""
    if cartesian not in part_frames or cylindrical not in part_frames:
        return ""
    ours = r(part_frames[cylindrical]["gpu_seconds"], part_frames[cartesian]["gpu_seconds"])
    return f"{ours:.2f} ({r(paper_fps['cartesian'], paper_fps['cylindrical']):.2f})"


def render_key(row):
    """A sweep row's or frame's name: the structure's, with "_coherent" for a coherent render."""
    return RENDER_NAME[row["structure"]] + ("_coherent" if row.get("coherent") else "")


def write_sweep(w, sw):
    """Figure 10's frame time and error: the Vulkan sweep's rows, one line per step."""
    ref = sw["reference"]
    w(f"### Figure 10 (Vulkan side): frame time and error, {sw['size'][0]}×{sw['size'][1]}\n")
    w(f"`cylacc-render --sweep` on {sw['device']}: each render timed after an untimed warm-up, its linear "
      f"RGBA compared with the reference, {ref['device']} through {ref['structure']} at step {ref['step']:.3g} m. "
      "Raw: `sweep/PART/sweep.{csv,json,svg,txt}`.\n")
    by_step = {}
    for row in sw["rows"]:
        by_step.setdefault(row["step"], {})[render_key(row)] = row
    names = [n + c for c in ("", "_coherent") for n in RENDER_NAME.values() if any(n + c in v for v in by_step.values())]
    rows = []
    for step in sorted(by_step):
        e = by_step[step]
        any_row = next(iter(e.values()))
        rows.append([f"{step:.3g} m"] + [f"{e[n]['gpu_seconds'] * 1e3:.1f}" if n in e else "" for n in names]
                    + [f"{r(e['cylindrical_grid']['gpu_seconds'], e['cartesian_grid']['gpu_seconds']):.2f}"
                       if "cylindrical_grid" in e and "cartesian_grid" in e else "",
                       f"{r(e['cylindrical_bvh']['gpu_seconds'], e['cartesian_bvh']['gpu_seconds']):.2f}"
                       if "cylindrical_bvh" in e and "cartesian_bvh" in e else "",
                       f"{any_row['rmse']:.3e}", f"{max(x['max_error'] for x in e.values()):.3e}",
                       f"{any_row['psnr']:.1f}",
                       ", ".join(n for n in names if n in e and e[n]["pareto"])])
    w(table(["step"] + [f"{n} ms" for n in names] + ["grids cyl/cart", "BVHs cyl/cart", "RMSE", "max error",
                                                   "PSNR dB", "on the Pareto front"], rows))
    spread = max((abs(x["rmse"] - y["rmse"]) for v in by_step.values() for x in v.values() for y in v.values()),
                 default=0.0)
    w(f"RMSE and PSNR are those of every structure at that step (they differ by at most {spread:.1e}: "
      "each structure finds the same cells), so the structure sets the time and the step sets the error. "
      "`_coherent`: the same structure behind coherent location (each sample walks from the ray's previous "
      "cell first).\n")


def write_frames(w, part_frames, paper):
    """Point 4 of the benchmark: one Vulkan frame per structure at the paper's step."""
    any_frame = next(iter(part_frames.values()))
    w(f"### Vulkan frames, {any_frame['size'][0]}×{any_frame['size'][1]} at the paper's step ({any_frame['step']:.3g} m)\n")
    w(f"`cylacc-render PART.cylacc --structure S --size {any_frame['size'][0]}x{any_frame['size'][1]} --step "
      f"{any_frame['step']:.3g} --no-coherence` on {any_frame['device']} (early termination on, as in the paper; raw: "
      "`frames/PART.S.json`), and without `--no-coherence` (`_coherent`: each sample walks from the ray's "
      "previous cell first; raw: `frames/PART.S.coherent.json`).\n")
    rows = []
    for name, f in part_frames.items():
        c = f["counters"]
        found = c["samples_found"]
        cmp = f.get("compare")
        rows.append([name, f"{f['gpu_seconds']:.2f}", f"{f['wall_seconds']:.2f}", g(c["samples"]), g(found),
                     f"{r(c['cells_tested'], found):.2f}", f"{r(c['internal_nodes_visited'], found):.2f}",
                     f"{r(c['leaf_nodes_visited'], found):.2f}", g(c["rays_terminated"]),
                     f"{cmp['rmse']:.1e}" if cmp else ""])
    w(table(["structure", "GPU s", "wall s", "samples", "located", "cells tested / located",
             "internal nodes / located", "leaf nodes / located", "rays ended early",
             "RMSE against the cylindrical grid's frame"], rows))
    cells = []
    for a, b, t in (("cartesian_grid", "cylindrical_grid", "table2"), ("cartesian_bvh", "cylindrical_bvh", "table3")):
        if a in part_frames and b in part_frames:
            cells.append(f"{'grids' if t == 'table2' else 'BVHs'} {frame_time_ratio(part_frames, a, b, paper[t]['fps'])}")
    w("Cylindrical / Cartesian frame time (the paper's, from its frames per second): " + "; ".join(cells) + ".\n")
    if "cylindrical_grid" in part_frames:
        base = part_frames["cylindrical_grid"]["gpu_seconds"]
        best = min(part_frames.items(), key=lambda kv: kv[1]["gpu_seconds"])
        w(f"Fastest frame: {best[0]}, {r(base, best[1]['gpu_seconds']):.2f}× the cylindrical grid's.\n")


def structures(part):
    return {s["name"]: s for s in part["structures"]}


def work(part):
    return {w["name"]: w for w in part["work"]}


def vulkan_results(part_names):
    """The Vulkan frames (frames/PART.STRUCTURE.json) and sweeps (sweep/PART/sweep.json) by part."""
    frames, sweeps = {}, {}
    for part in part_names:
        for suffix in ("", ".coherent"):
            for render_name, name in RENDER_NAME.items():
                f = load(os.path.join("frames", f"{part}.{render_name}{suffix}.json"))
                if f:
                    frames.setdefault(part, {})[name + suffix.replace(".", "_")] = f
        sw = load(os.path.join("sweep", part, "sweep.json"))
        if sw:
            sweeps[part] = sw
    return frames, sweeps


PAPER_COLUMNS = ["", "Cartesian", "cylindrical", "ratio", "paper Cartesian", "paper cylindrical", "paper ratio"]
def f1(v):
    return f"{v:.1f}"


def f2(v):
    return f"{v:.2f}"


def paper_row(label, a, b, paper, fmt=g):
    """Ours (Cartesian a, cylindrical b) and their ratio beside the paper's."""
    pa, pb = paper["cartesian"], paper["cylindrical"]
    return [label, fmt(a), fmt(b), f"{r(b, a):.2f}", fmt(pa), fmt(pb), f"{r(pb, pa):.2f}"]


def ours_row(label, a, b, fmt):
    """A row the paper has no value for."""
    return [label, fmt(a), fmt(b), f"{r(b, a):.2f}", "", "", ""]


def per_located_row(label, a, b, counter):
    return ours_row(label, a["per_located_sample"][counter], b["per_located_sample"][counter], f2)


def memory_rows(a, b, paper):
    """Table 2's and Table 3's memory and build rows, structure statistics a and b."""
    return [paper_row("memory MiB (paper: MB)", a["structure_mib"], b["structure_mib"], paper["memory_mb"], f1),
            ours_row("memory with mesh MiB", a["total_mib"], b["total_mib"], f1),
            ours_row("bytes per cell", a["bytes_per_cell"], b["bytes_per_cell"], f1),
            ours_row("build s", a["build_seconds"], b["build_seconds"], f2)]


def speed_row(a, b, fps):
    """CPU queries/s of the work a and b beside the paper's GPU frames per second."""
    qa, qb = a["queries_per_second"], b["queries_per_second"]
    return ["CPU M queries/s (paper: GPU fps)", f"{qa / 1e6:.3f}", f"{qb / 1e6:.3f}", f"{r(qb, qa):.2f}",
            f2(fps["cartesian"]), f2(fps["cylindrical"]), f"{r(fps['cylindrical'], fps['cartesian']):.2f}"]


def write_header(w, meta):
    w("# cylacc benchmarks: the paper's Tables 2 and 3 on the synthetic pump, and cylacc beside its peers\n")
    w("Regenerate everything (build, runs, this file) with:\n")
    w("```\n" + meta.get("command", "bench/run_benchmarks.sh") + "\n```\n")
    w("Generated by `bench/run_benchmarks.sh` (it calls `bench/make_report.py` on the JSON in this folder); "
      "the raw outputs are beside this file: `*.txt` (what the programs printed), `*.json` (every figure).\n")


def write_machine(w, meta):
    w("## Machine\n")
    if not meta:
        return
    w(table(["", ""], [
        ["CPU", meta.get("cpu", "?")],
        ["cores (hardware threads)", meta.get("nproc", "?")],
        ["memory", meta.get("memory", "?")],
        ["load average at start", meta.get("load_start", "?")],
        ["load average at end", meta.get("load_end", "?")],
        ["kernel", meta.get("kernel", "?")],
        ["compiler", meta.get("compiler", "?")],
        ["started", meta.get("started", "?")],
        ["driver wall time", f"{meta.get('seconds', 0):.0f} s"],
    ]))
    if meta.get("only"):
        w(f"This run reran only the steps {', '.join(meta['only'])}; the others' figures are those of the "
          "earlier runs named below, on the same machine.\n")
    w("The machine is shared: the load average above counts other users' work, so throughput figures "
      "are noisy (the peers are timed as the best of several runs) and 2-thread scaling drops when other work holds a core. "
      "Counts (cells tested, nodes visited, instructions) do not depend on the load.\n")
    if meta.get("steps"):
        runs = meta.get("step_runs", {})
        w(table(["step", "wall s", "run started", "load average at its start"],
                [[k, f"{v:.0f}", runs.get(k, {}).get("started", meta.get("started", "?")),
                  runs.get(k, {}).get("load_start", meta.get("load_start", "?"))] for k, v in meta["steps"].items()]))


def write_measured(w, pt):
    """What the tables measured: scale, parameters, samples, per part."""
    w("## What was measured\n")
    w(f"Synthetic pump at scale {pt['scale']} (scale 1 = the paper's Table 1 cell counts), λ1 = 1/16, "
      f"λ2 = {pt['lambda2']}, one cell per BVH leaf, {pt['threads']} threads. Samples: the renderer's float "
      "ray path (`bench/bench_support.h`) for the part's default 768×768 view, at the paper's sampling "
      "distances (1.12e-3 diffuser, 3.8e-4 inlet, 1.5e-3 rotor, metres), every sample inside the part's "
      "box, no early termination. Every K-th pixel in x and y is kept (K the largest that leaves each part "
      f"at least {pt.get('min_samples', 0):,} samples; the λ2 and step sweeps use a coarser subset of "
      f"{pt.get('sweep_min_samples', 0):,}+ samples, the same pixels at every step); frame totals are the subset's per-sample means times the full frame's sample count "
      "(counted exactly). All four structures answer the same samples.\n")
    w(table(["part", "cells", "stride K", "samples used", "located", "full-frame samples", "rays hitting the box"],
            [[p["part"], g(p["cells"]), p["view"]["stride"], g(p["view"]["subset_samples"]),
              g(work(p)["cartesian_grid"]["found"]), g(p["view"]["frame_samples"]),
              g(p["view"]["frame_rays_hit"])] for p in pt["parts"]]))
    w("The paper's frame totals come from renders with early ray termination and a transfer function; "
      "ours take every sample, so absolute per-frame totals are not comparable, the "
      "cylindrical/Cartesian ratios are. The paper does not say what its \"memory usage\" MB includes; "
      "ours is the structure alone (MiB), with the mesh in a separate row.\n")


def ratio_row(p, part_frames):
    """One part's cylindrical / Cartesian ratios, each with the paper's in parentheses."""
    s, k, pp = structures(p), work(p), p["paper"]
    t2, t3 = pp["table2"], pp["table3"]
    def pr(d):
        return r(d["cylindrical"], d["cartesian"])
    gc, gy = k["cartesian_grid"], k["cylindrical_grid"]
    bc, by = k["cartesian_bvh"], k["cylindrical_bvh"]
    return ([p["part"],
             f"{r(s['cylindrical_grid']['references'], s['cartesian_grid']['references']):.2f} ({pr(t2['references']):.2f})",
             f"{r(s['cylindrical_grid']['structure_bytes'], s['cartesian_grid']['structure_bytes']):.2f} ({pr(t2['memory_mb']):.2f})",
             f"{r(gy['per_located_sample']['cells_tested'], gc['per_located_sample']['cells_tested']):.2f} ({pr(t2['hexahedra_visited_per_frame']):.2f})",
             f"{r(s['cylindrical_bvh']['bounds_surface_area'], s['cartesian_bvh']['bounds_surface_area']):.2f} ({r(t3['surface_area']['cylindrical'], t3['surface_area']['cartesian']):.2f})",
             f"{r(by['per_located_sample']['internal_nodes_visited'], bc['per_located_sample']['internal_nodes_visited']):.2f} ({pr(t3['internal_nodes_visited_per_frame']):.2f})",
             f"{r(by['per_located_sample']['leaf_nodes_visited'], bc['per_located_sample']['leaf_nodes_visited']):.2f} ({pr(t3['leaf_nodes_visited_per_frame']):.2f})",
             f"{r(gy['queries_per_second'], gc['queries_per_second']):.2f} ({pr(t2['fps']):.2f})",
             f"{r(by['queries_per_second'], bc['queries_per_second']):.2f} ({pr(t3['fps']):.2f})"]
            + [frame_time_ratio(part_frames, a, b, pp[t]["fps"])
               for a, b, t in (("cartesian_grid", "cylindrical_grid", "table2"),
                               ("cartesian_bvh", "cylindrical_bvh", "table3"))])


def write_ratio_headline(w, parts, frames, device):
    w("## Headline: cylindrical / Cartesian ratios, ours beside the paper's\n")
    rows = [ratio_row(p, frames.get(p["part"], {})) for p in parts]
    w(table(["part", "grid references", "grid memory", "grid cells tested / located sample",
             "BVH bounding-volume area", "BVH internal nodes / located sample", "BVH leaf nodes / located sample",
             "grid CPU queries/s", "BVH CPU queries/s", "grid Vulkan frame time", "BVH Vulkan frame time"], rows))
    w(f"Each cell: ours (the paper's, from its Tables 2 and 3; for work the paper's per-frame totals, for "
      f"speed its GPU frames per second, for frame time the inverse ratio of those). Vulkan frame time: "
      f"one {frame_size(frames)} frame per part and structure at the paper's step on {device or 'no device'} "
      f"(section \"Vulkan frames\" of each part). Source of the paper's values: {PAPER}.\n")


def write_figures(w, pt, sweeps):
    """Figures 9 and 10 (written beside the report) and links to the per-part sweep plots."""
    parts = pt["parts"]
    w("## Figures\n")
    if figure9(os.path.join(RESULTS, "fig9.svg"), parts, pt["threads"]):
        w("![Figure 9: λ2 sweep](fig9.svg)\n")
    if figure10(os.path.join(RESULTS, "fig10.svg"), parts, sweeps, sweep_size(sweeps)):
        w("![Figure 10: sampling-distance sweep](fig10.svg)\n")
    if sweeps:
        w("Error against time per part, as `cylacc-render --sweep` plots it (Pareto front marked): "
          + ", ".join(f"[{n}](sweep/{n}/sweep.svg)" for n in sweeps) + ".\n")


def write_table2(w, p):
    s, k, t2 = structures(p), work(p), p["paper"]["table2"]
    sc, sy = s["cartesian_grid"], s["cylindrical_grid"]
    kc, ky = k["cartesian_grid"], k["cylindrical_grid"]
    res = lambda x: "×".join(str(v) for v in x["top_resolution"])
    w("### Table 2: two-level grids\n")
    w(table(PAPER_COLUMNS, [
        ["top grid resolution", res(sc), res(sy), "", t2["top_resolution"]["cartesian"],
         t2["top_resolution"]["cylindrical"], ""],
        ["hexahedra per grid cell",
         f"{sc['refs_per_grid_cell']['min']}–{sc['refs_per_grid_cell']['max']}",
         f"{sy['refs_per_grid_cell']['min']}–{sy['refs_per_grid_cell']['max']}", "",
         f"0–{t2['hexahedra_per_cell_max']['cartesian']}", f"0–{t2['hexahedra_per_cell_max']['cylindrical']}", ""],
        paper_row("number of grid cells", sc["grid_cells"], sy["grid_cells"], t2["grid_cells"]),
        paper_row("hexahedra in total (references)", sc["references"], sy["references"], t2["references"]),
        *memory_rows(sc, sy, t2),
        per_located_row("cells tested per located sample", kc, ky, "cells_tested"),
        paper_row("hexahedra visited per frame", kc["per_frame"]["cells_tested"], ky["per_frame"]["cells_tested"],
                  t2["hexahedra_visited_per_frame"]),
        speed_row(kc, ky, t2["fps"]),
    ]))


def write_table3(w, p):
    s, k, t3 = structures(p), work(p), p["paper"]["table3"]
    bc, by = s["cartesian_bvh"], s["cylindrical_bvh"]
    kbc, kby = k["cartesian_bvh"], k["cylindrical_bvh"]
    w("### Table 3: BVHs\n")
    w(table(PAPER_COLUMNS, [
        ["tree levels", bc["tree_levels"], by["tree_levels"], "", t3["tree_levels"]["cartesian"],
         t3["tree_levels"]["cylindrical"], ""],
        paper_row("number of BVH nodes", bc["nodes"], by["nodes"], t3["nodes"]),
        paper_row("hexahedra in total (leaf references)", bc["bounding_volumes"], by["bounding_volumes"],
                  t3["hexahedra"]),
        *memory_rows(bc, by, t3),
        ["surface area of hexahedra", f2(p["hex_surface_area"]), "", "", f2(t3["surface_area"]["hexahedra"]), "", ""],
        paper_row("surface area of bounding volumes", bc["bounds_surface_area"], by["bounds_surface_area"],
                  t3["surface_area"], f2),
        per_located_row("internal nodes per located sample", kbc, kby, "internal_nodes_visited"),
        per_located_row("leaf nodes per located sample", kbc, kby, "leaf_nodes_visited"),
        paper_row("internal nodes visited per frame", kbc["per_frame"]["internal_nodes_visited"],
                  kby["per_frame"]["internal_nodes_visited"], t3["internal_nodes_visited_per_frame"]),
        paper_row("leaf nodes visited per frame", kbc["per_frame"]["leaf_nodes_visited"],
                  kby["per_frame"]["leaf_nodes_visited"], t3["leaf_nodes_visited_per_frame"]),
        speed_row(kbc, kby, t3["fps"]),
    ]))


def write_located(w, p):
    """How many samples the structures located, and the predicate calls that did not converge."""
    k = work(p)
    kc = k["cartesian_grid"]
    nc = [k[n]["not_converged"] for n in STRUCTURE_NAMES]
    w(f"Located samples: {g(kc['found'])} of {g(kc['queries'])} (all four structures: "
      f"{', '.join(g(k[n]['found']) for n in k)}; the two grids differ on {p['grids_differ']} samples). "
      f"Predicate calls that did not converge (counted as \"not inside\"): {', '.join(g(v) for v in nc)} "
      "(Cartesian grid, cylindrical grid, Cartesian BVH, cylindrical BVH).\n")


def write_lambda2_sweep(w, p, threads):
    sv = p["sweep_view"]
    w(f"### Figure 9: λ2 sweep ({g(sv['subset_samples'])} samples, stride {sv['stride']})\n")
    rows = []
    for e in p["lambda2_sweep"]:
        a, b = e["structures"]
        rows.append([f"{e['lambda2']:g}", f1(a["structure_mib"]), f1(b["structure_mib"]),
                     f"{r(b['structure_mib'], a['structure_mib']):.2f}",
                     f2(a["build_seconds"]), f2(b["build_seconds"]),
                     f2(a["work"]["per_located_sample"]["cells_tested"]),
                     f2(b["work"]["per_located_sample"]["cells_tested"]),
                     f"{r(b['work']['per_located_sample']['cells_tested'], a['work']['per_located_sample']['cells_tested']):.2f}",
                     f"{a['work']['queries_per_second'] / 1e6:.3f}", f"{b['work']['queries_per_second'] / 1e6:.3f}"]
                    + [f2(cpu_frame_seconds(sv["frame_samples"], x["work"]["queries_per_second"])) for x in (a, b)]
                    + [f"{r(a['work']['queries_per_second'], b['work']['queries_per_second']):.2f}"])
    w(table(["λ2", "Cartesian MiB", "cylindrical MiB", "ratio", "Cartesian build s", "cylindrical build s",
             "Cartesian cells tested / located", "cylindrical", "ratio", "Cartesian M q/s", "cylindrical M q/s",
             "Cartesian CPU frame s", "cylindrical CPU frame s", "ratio"], rows))
    w(f"CPU frame time: the full frame's {g(sv['frame_samples'])} samples at the queries/s measured on "
      f"{threads} threads (best of 3 runs); the paper plots GPU frames per second.\n")


def write_step_sweep(w, p):
    sv = p["sweep_view"]
    w(f"### Figure 10 (CPU side): sampling-distance sweep (stride {sv['stride']}), per frame\n")
    rows = []
    for e in p["step_sweep"]:
        kk = {x["name"]: x for x in e["work"]}
        pf = lambda n, c: kk[n]["per_frame"][c]
        rows.append([f"{e['step_multiple']:g}× ({e['view']['step']:.3g} m)", g(e["view"]["frame_samples"]),
                     g(pf("cartesian_grid", "cells_tested")), g(pf("cylindrical_grid", "cells_tested")),
                     f"{r(pf('cylindrical_grid', 'cells_tested'), pf('cartesian_grid', 'cells_tested')):.2f}",
                     g(pf("cartesian_bvh", "internal_nodes_visited")), g(pf("cylindrical_bvh", "internal_nodes_visited")),
                     f"{r(pf('cylindrical_bvh', 'internal_nodes_visited'), pf('cartesian_bvh', 'internal_nodes_visited')):.2f}",
                     g(pf("cartesian_bvh", "leaf_nodes_visited")), g(pf("cylindrical_bvh", "leaf_nodes_visited")),
                     f"{r(pf('cylindrical_bvh', 'leaf_nodes_visited'), pf('cartesian_bvh', 'leaf_nodes_visited')):.2f}"])
    w(table(["step", "frame samples", "Cart. grid cells tested", "cyl. grid", "ratio",
             "Cart. BVH internal", "cyl. BVH", "ratio", "Cart. BVH leaf", "cyl. BVH", "ratio"], rows))


def write_part(w, p, threads, frames, sweeps):
    """One part's section: both tables, the located samples, the sweeps, the Vulkan frames."""
    w(f"## {p['part']}: {g(p['cells'])} cells\n")
    write_table2(w, p)
    write_table3(w, p)
    write_located(w, p)
    if p.get("lambda2_sweep"):
        write_lambda2_sweep(w, p, threads)
    if p.get("step_sweep"):
        write_step_sweep(w, p)
    if p["part"] in sweeps:
        write_sweep(w, sweeps[p["part"]])
    if p["part"] in frames:
        write_frames(w, frames[p["part"]], p["paper"])


def write_callgrind(w, cg):
    """Instruction counts of the query loop and of the CPU renderer's marching loop."""
    w("## Instruction counts (callgrind)\n")
    w(f"`valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*callgrind_queries*'` on "
      f"`paper_tables_bench --callgrind-workload STRUCTURE --parts {cg['part']} --scale {cg['scale']}`: "
      f"{g(cg['samples'])} view samples (the first of the view's thinned samples), one thread, only the query "
      "loop counted. Repeatable figures for comparing changes: they do not move with the machine's load.\n")
    base = cg["structures"][0]["ir"]
    w(table(["structure", "instructions", "per query", "÷ Cartesian grid", "found", "cells tested"],
            [[s["name"], g(s["ir"]), f"{s['ir'] / cg['samples']:.0f}", f"{r(s['ir'], base):.2f}", s.get("found", ""),
              s.get("cells_tested", "")] for s in cg["structures"]]))
    rd = cg.get("renderer")
    if not rd:
        return
    w(f"The CPU reference renderer (`cylacc-render {rd['part']}.cylacc --device cpu --threads 1 --structure S "
      f"--size {rd['size']}x{rd['size']} --no-early-termination`, the {rd['part']} at scale {rd['scale']}; "
      "`--toggle-collect='*render_rows*'`, so only its double-precision marching loop counts: location, "
      "interpolation and compositing):\n")
    base = rd["structures"][0]["ir"]
    w(table(["structure", "instructions", "samples", "per sample", "÷ Cartesian grid", "located", "cells tested"],
            [[s["name"], g(s["ir"]), g(s["counters"]["samples"]), f"{r(s['ir'], s['counters']['samples']):.0f}",
              f"{r(s['ir'], base):.2f}", g(s["counters"]["samples_found"]), g(s["counters"]["cells_tested"])]
             for s in rd["structures"]]))


def write_periodic(w, pr):
    """One blade passage folded against the whole wheel (bench/periodic_bench.py)."""
    m = pr["machine"]
    w("## One passage for the whole wheel (rotational periodicity)\n")
    w(f"`bench/periodic_bench.py`: each bladed part baked whole (`synthetic:PART:S`) and as one passage folded by its "
      f"periodicity (`synthetic:PART-passage:S`, exactly one pitch of it), same structures and frame, alternated, best "
      f"of {pr['rounds']}; then the same view rendered from each on "
      f"{'the Vulkan device (lavapipe without a GPU)' if m['render_device'] == 'gpu' else m['render_device']}. {m['cpu']}, "
      f"{m['cores']} hardware threads, load {m['load_before'][0]:.2f} before and {m['load_after'][0]:.2f} after. "
      "Ratios are within this run.\n")
    w(table(["part", "copies N", "scale", "bake whole / folded", "N/2", "archive folded / whole", "1/N + 5%",
             "frame folded / whole"],
            [[e["part"], e["copies"], e["scale"], f"{e['bake_speedup']:.2f}", f"{e['copies'] / 2:.1f}",
              f"{e['size_share']:.4f}", f"{e['size_allowed']:.4f}", f"{e['render_ratio']:.2f}"] for e in pr["results"]]))


def write_two_float(w, tf):
    """Two-float positions against float32 on the same mesh and path (bench/two_float_bench.py)."""
    w("## Two-float positions against float32\n")
    w(f"`bench/two_float_bench.py`: each mesh baked `--positions float32`, `--positions auto` (as the bake chooses: "
      "two-float where float32 loses cells, only those cells and their neighbours located in double) and "
      "`--positions two-float` (every cell in double) with the same structures, the same points located through "
      f"each by the C++ batch locate, one thread, alternated, best of {tf['rounds']}. {tf['machine']}, load "
      f"{tf['load_before'][0]:.2f} before and {tf['load_after'][0]:.2f} after. Two-float positions cost 12 more "
      "bytes per vertex; points found differ where float32 loses the wall cells' samples, and by a few at the "
      "mesh's boundary, where the float predicate's wider tolerance accepts points just outside. In the wall "
      "sectors, where the archives differ, callgrind counts the instructions of locating the first points of each "
      "set too, which the machine's load does not move; the rotor's and the mixer's auto archives are their float32 "
      "ones, so there the auto column measures the noise of the run.\n")
    rows = []
    for m in tf["meshes"]:
        auto = "float32" if m["stored"]["auto"] == "float32" else f"{m['double_cells']['auto']} / {m['cells']}"
        for r in m["runs"]:
            rate = {p: f"{r['count'] / r['seconds'][p] / 1e6:.2f}" for p in ("float32", "auto", "two-float")}
            rows.append([m["mesh"], auto, r["points"], r["structure"], rate["float32"], rate["auto"],
                         f"{r['time_over_float32']['auto']:.3f}", rate["two-float"],
                         f"{r['time_over_float32']['two-float']:.3f}",
                         (f"{r['callgrind']['over_float32']['auto']:.3f} / {r['callgrind']['over_float32']['two-float']:.3f}"
                          if "callgrind" in r else "same archive" if m["stored"]["auto"] == "float32" else ""),
                         f"{r['found']['float32']} / {r['found']['auto']} / {r['found']['two-float']}",
                         f"{m['bytes_per_vertex']['float32']:.0f} / {m['bytes_per_vertex']['auto']:.0f} / "
                         f"{m['bytes_per_vertex']['two-float']:.0f}"])
    w(table(["mesh", "auto: cells in double", "points", "structure", "float32 M/s", "auto M/s", "time auto / float32",
             "two-float M/s", "time two-float / float32", "instructions auto / two-float over float32 (callgrind)",
             "found float32 / auto / two-float",
             "B per vertex float32 / auto / two-float"], rows))


def write_notes(w):
    """The run's own notes (notes.txt, one a line), where there are any."""
    notes_path = os.path.join(RESULTS, "notes.txt")
    notes = open(notes_path).read().splitlines() if os.path.exists(notes_path) else []
    if notes:
        w("## Notes from this run\n")
        for n in notes:
            w(f"- {n}")
        w("")


def main():
    meta = load("run.json") or {}
    pt = load("paper_tables.json")
    frames, sweeps = vulkan_results([p["part"] for p in pt["parts"]] if pt else [])
    device = next((f["device"] for fs in frames.values() for f in fs.values()), None)
    lines = []
    w = lines.append
    write_header(w, meta)
    write_machine(w, meta)
    if pt:
        write_measured(w, pt)
        write_ratio_headline(w, pt["parts"], frames, device)
        w(PEERS_HEADLINE)
        write_figures(w, pt, sweeps)
        for p in pt["parts"]:
            write_part(w, p, pt["threads"], frames, sweeps)
    place_peers_headline(lines, write_peers(w))
    cg = load("callgrind.json")
    if cg:
        write_callgrind(w, cg)
    pr = load("periodic.json")
    if pr:
        write_periodic(w, pr)
    tf = load("two_float.json")
    if tf:
        write_two_float(w, tf)
    write_notes(w)
    with open(os.path.join(RESULTS, "REPORT.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
