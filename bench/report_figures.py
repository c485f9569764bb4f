"""The report's plots: the paper's Figure 9 (λ2 sweep) and Figure 10 (sampling-distance sweep) on
cylacc's data, one row of panels per part, written as SVG beside REPORT.md."""
from svg_charts import Panel, Series, Style, write_figure

CARTESIAN, CYLINDRICAL = "#c0392b", "#2471a3"
STYLE = {
    "cartesian_grid": Style(CARTESIAN), "cylindrical_grid": Style(CYLINDRICAL),
    "cartesian_bvh": Style(CARTESIAN, "6,3", "square"), "cylindrical_bvh": Style(CYLINDRICAL, "6,3", "square"),
}
LEAF = {"cartesian_bvh": Style(CARTESIAN, "1.5,2.5", "square"), "cylindrical_bvh": Style(CYLINDRICAL, "1.5,2.5", "square")}
LABEL = {"cartesian_grid": "Cartesian grid", "cylindrical_grid": "cylindrical grid",
         "cartesian_bvh": "Cartesian BVH", "cylindrical_bvh": "cylindrical BVH"}
# cylacc-render's structure names.
RENDER_NAME = {"cart-grid": "cartesian_grid", "cyl-grid": "cylindrical_grid", "cart-bvh": "cartesian_bvh",
               "cyl-bvh": "cylindrical_bvh"}
GRIDS = ("cartesian_grid", "cylindrical_grid")
BVHS = ("cartesian_bvh", "cylindrical_bvh")


def cpu_frame_seconds(frame_samples, queries_per_second):
    """Seconds to locate every sample of the full frame at the measured CPU throughput."""
    return frame_samples / queries_per_second if queries_per_second else None


def figure9(path, parts, threads):
    """Memory, build time, cells tested and CPU frame time against λ2, both grids."""
    panels = []
    for p in parts:
        sweep = p.get("lambda2_sweep")
        if not sweep:
            continue
        l2 = [e["lambda2"] for e in sweep]
        frame_samples = p["sweep_view"]["frame_samples"]
        def series(metric):
            out = []
            for i, name in enumerate(GRIDS):
                out.append(Series(LABEL[name], l2, [metric(e["structures"][i]) for e in sweep], STYLE[name]))
            return out
        name = p["part"]
        panels += [
            Panel(f"{name}: memory", "λ2", "MiB", series(lambda s: s["structure_mib"]), xlog=True, ylog=True, xticks=l2),
            Panel(f"{name}: build time", "λ2", "s", series(lambda s: s["build_seconds"]), xlog=True, xticks=l2),
            Panel(f"{name}: cells tested", "λ2", "per located sample",
                  series(lambda s: s["work"]["per_located_sample"]["cells_tested"]), xlog=True, xticks=l2),
            Panel(f"{name}: CPU frame time", "λ2", f"s, {threads} threads",
                  series(lambda s: cpu_frame_seconds(frame_samples, s["work"]["queries_per_second"])),
                  xlog=True, xticks=l2),
        ]
    if panels:
        write_figure(path, "Figure 9 on cylacc's data: effect of λ2 on the two-level grids", panels, 4,
                     "CPU frame time: the full 768×768 frame's samples at the measured queries/s (best of 3).")
    return bool(panels)


def figure10(path, parts, sweeps, sweep_size):
    """Per part: grid cells and BVH nodes per frame against the step (CPU counts over the full
    frame), Vulkan frame time against the step, and error against frame time."""
    panels = []
    for p in parts:
        steps = p.get("step_sweep")
        if not steps:
            continue
        name = p["part"]
        xs = [e["view"]["step"] for e in steps]
        def per_frame(structure, counter):
            return [next(w for w in e["work"] if w["name"] == structure)["per_frame"][counter] for e in steps]
        grid = [Series(LABEL[s], xs, per_frame(s, "cells_tested"), STYLE[s]) for s in GRIDS]
        bvh = [Series(LABEL[s], xs, per_frame(s, "internal_nodes_visited"), STYLE[s]) for s in BVHS]
        bvh += [Series(f"{LABEL[s]}, leaf nodes", xs, per_frame(s, "leaf_nodes_visited"), LEAF[s]) for s in BVHS]
        panels += [Panel(f"{name}: grid cells tested", "sampling distance (m)", "per frame", grid,
                         xlog=True, ylog=True, xticks=xs),
                   Panel(f"{name}: BVH internal, leaf nodes", "sampling distance (m)", "per frame", bvh,
                         xlog=True, ylog=True, xticks=xs)]
        sweep = sweeps.get(name)
        if sweep:
            by = {}
            for row in sweep["rows"]:
                if not row.get("coherent"):  # the paper's figure: each structure alone
                    by.setdefault(RENDER_NAME[row["structure"]], []).append(row)
            time = [Series(LABEL[s], [r["step"] for r in rows], [r["gpu_seconds"] for r in rows], STYLE[s])
                    for s, rows in by.items()]
            error = [Series(LABEL[s], [r["gpu_seconds"] for r in rows], [r["rmse"] for r in rows], STYLE[s])
                     for s, rows in by.items()]
            sx = sorted({r["step"] for r in sweep["rows"]})
            panels += [Panel(f"{name}: Vulkan frame time", "sampling distance (m)", f"s, {sweep_size}²", time,
                             xlog=True, ylog=True, xticks=sx),
                       Panel(f"{name}: error against time", f"frame time (s), {sweep_size}²", "RMSE, linear RGBA",
                             error, xlog=True, ylog=True)]
        else:
            panels += [Panel(f"{name}: no Vulkan sweep", "", ""), Panel("", "", "")]
    if panels:
        write_figure(path, "Figure 10 on cylacc's data: effect of the sampling distance", panels, 4,
                     "Counts: CPU traversal of the full 768×768 frame. Time and error: the Vulkan sweep "
                     "(cylacc-render --sweep) against the double-precision CPU reference.")
    return bool(panels)
