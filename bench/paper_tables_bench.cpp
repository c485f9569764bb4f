// The paper's Tables 2 and 3 and Figures 9 and 10 (CPU side) on the synthetic pump: per part,
// the four structures (λ1 = 1/16, λ2 = 4, one cell per BVH leaf), their Table 2/3 rows beside the
// paper's own values, and the work each does over one common set of view-ray samples — cells
// tested per located sample (grids), internal and leaf nodes visited per located sample (BVHs),
// frame totals, and CPU query throughput, all measured in the same run. Cylindrical figures are
// printed as ratios to their Cartesian counterparts, the paper's "Ratio" rows.
//
//   paper_tables_bench [--scale S] [--parts diffuser,inlet,rotor] [--threads N]
//                      [--size 768] [--min-samples 1000000] [--stride K]
//                      [--lambda2-sweep 1,2,4,8,16] [--step-sweep 0.5,1,2,4]
//                      [--sweep-min-samples 250000] [--json FILE]
//   paper_tables_bench --callgrind-workload STRUCTURE [--callgrind-samples 20000]
//                      [--scale 0.01] [--parts rotor]
//
// Samples: bench/bench_support.h (the renderer's float ray path, the part's default camera, the
// paper's sampling distance, no early termination). --stride K keeps every K-th pixel in x and
// y; by default K is the largest that still gives --min-samples samples, and frame totals are
// per-sample means times the full frame's exact sample count. The sweeps repeat the queries many
// times, so they use a coarser subset of their own (--sweep-min-samples at the paper's step; the
// same pixels at every step). The λ2 sweep's throughput is the best of 3 runs: the report turns
// it into a CPU frame time.
//
// --callgrind-workload runs only the queries of one structure on one thread, in
// callgrind_queries(), for `valgrind --tool=callgrind --collect-atstart=no
// --toggle-collect='*callgrind_queries*'`: instructions per query that do not move with the
// machine's load.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_options.h"
#include "bench/bench_support.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/structures/structure_stats.h"

namespace {

using namespace cylacc;
using namespace cylacc::bench;

// The structures' parameters: the paper's, StructureParams' defaults.
constexpr StructureParams kStructureDefaults{};

// ---- The paper's values (section 7, Tables 2 and 3), per part: diffuser, inlet, rotor.

struct PaperTable2 {
    const char* top_res[2];
    std::uint32_t per_cell_max[2];
    double grid_cells[2], references[2], memory_mb[2], visited[2], fps[2];
};
struct PaperTable3 {
    std::uint32_t levels[2];
    double nodes[2], hexahedra[2], memory_mb[2];
    double area_hex, area_cart, area_cyl;
    double internal_visited[2], leaf_visited[2], fps[2];
};
constexpr PaperTable2 kPaperTable2[3] = {
    {{"88x88x28", "17x323x38"}, {154, 115}, {28248118, 28190022}, {234495582, 143348566}, {1139.2, 782.6},
     {16624898, 9743971}, {12.80, 17.39}},
    {{"36x36x42", "19x61x45"}, {108, 60}, {6467778, 6938619}, {41774805, 30853798}, {214.3, 175.3},
     {21469156, 12620823}, {14.86, 17.96}},
    {{"113x113x11", "54x218x12"}, {165, 126}, {23858462, 22535140}, {229291796, 147278914}, {1083.7, 753.0},
     {15108410, 13512711}, {18.61, 20.24}},
};
constexpr PaperTable3 kPaperTable3[3] = {
    {{31, 31}, {6888647, 6907577}, {3444324, 3453789}, {309.5, 310.5}, 42.66, 87.13, 49.10,
     {229709037, 125911725}, {5702405, 3638955}, {7.55, 11.37}},
    {{27, 27}, {1712983, 1725155}, {856492, 862578}, {76.9, 77.5}, 9.78, 14.21, 10.72,
     {215910139, 99607091}, {5830747, 3967473}, {9.50, 16.53}},
    {{32, 31}, {4295709, 4312835}, {2147855, 2156418}, {193.0, 193.7}, 19.25, 41.07, 33.01,
     {99384906, 87071167}, {5981982, 5148690}, {12.16, 13.92}},
};

nlohmann::json paper_json(PumpPart part) {
    const PaperTable2& a = kPaperTable2[static_cast<int>(part)];
    const PaperTable3& b = kPaperTable3[static_cast<int>(part)];
    auto pair = [](const double (&v)[2]) { return nlohmann::json{{"cartesian", v[0]}, {"cylindrical", v[1]}}; };
    return {
        {"source", "paper section 7, Tables 2 and 3"},
        {"table2",
         {{"top_resolution", {{"cartesian", a.top_res[0]}, {"cylindrical", a.top_res[1]}}},
          {"hexahedra_per_cell_max", {{"cartesian", a.per_cell_max[0]}, {"cylindrical", a.per_cell_max[1]}}},
          {"grid_cells", pair(a.grid_cells)},
          {"references", pair(a.references)},
          {"memory_mb", pair(a.memory_mb)},
          {"hexahedra_visited_per_frame", pair(a.visited)},
          {"fps", pair(a.fps)}}},
        {"table3",
         {{"tree_levels", {{"cartesian", b.levels[0]}, {"cylindrical", b.levels[1]}}},
          {"nodes", pair(b.nodes)},
          {"hexahedra", pair(b.hexahedra)},
          {"memory_mb", pair(b.memory_mb)},
          {"surface_area", {{"hexahedra", b.area_hex}, {"cartesian", b.area_cart}, {"cylindrical", b.area_cyl}}},
          {"internal_nodes_visited_per_frame", pair(b.internal_visited)},
          {"leaf_nodes_visited_per_frame", pair(b.leaf_visited)},
          {"fps", pair(b.fps)}}},
    };
}

// ---- Options.

struct Options : PumpRun {
    std::uint32_t size = 768;
    std::uint64_t min_samples = 1000000;
    std::uint32_t stride = 0;  // 0: from min_samples
    std::uint64_t sweep_min_samples = 250000;  // the sweeps' own, coarser pixel subset (at 1x the step)
    std::vector<double> lambda2_sweep, step_sweep;  // empty: no sweep
    std::string json_path;
    std::string callgrind_structure;
    std::uint64_t callgrind_samples = 20000;
    bool callgrind_coherent = false;

    Options() = default;
    explicit Options(const ParsedArgs& args)
        : PumpRun(args),
          size(args.integer<std::uint32_t>("--size")),
          min_samples(args.integer<std::uint64_t>("--min-samples")),
          stride(args.integer<std::uint32_t>("--stride")),
          sweep_min_samples(args.integer<std::uint64_t>("--sweep-min-samples")),
          json_path(args.value("--json")),
          callgrind_structure(args.value("--callgrind-workload")),
          callgrind_samples(args.integer<std::uint64_t>("--callgrind-samples")),
          callgrind_coherent(args.has("--callgrind-coherent")) {
        if (args.has("--lambda2-sweep")) lambda2_sweep = args.numbers("--lambda2-sweep");
        if (args.has("--step-sweep")) step_sweep = args.numbers("--step-sweep");
    }
};

const Options kDefaults;

const ToolSpec kPaperTablesBench = pump_program(
    "paper_tables_bench", "the paper's Tables 2 and 3 and Figures 9 and 10 (CPU side) on the synthetic pump",
    {
        option::integer("--size", "N", "Side of the view in pixels.", 1, 0xffffffffLL).with_default(kDefaults.size),
        option::integer("--min-samples", "N", "Samples of the view subset at least.", 1).with_default(kDefaults.min_samples),
        option::integer("--stride", "K", "Every K-th pixel in x and y; 0 = from --min-samples.", 0, 0xffffffffLL)
            .with_default(kDefaults.stride),
        option::number_list("--lambda2-sweep", "LIST", "Second-level densities to sweep.", NumberSign::positive),
        option::number_list("--step-sweep", "LIST", "Multiples of the paper's sampling distance to sweep.", NumberSign::positive),
        option::integer("--sweep-min-samples", "N", "Samples of the sweeps' own subset at least.", 1)
            .with_default(kDefaults.sweep_min_samples),
        option::text("--json", "FILE", "Also write the results as JSON."),
        option::choice("--callgrind-workload", "Run only the queries of this structure, on one thread, for callgrind.",
                       choice_names(kAllStructures, structure_key)),
        option::integer("--callgrind-samples", "N", "Queries of the callgrind workload.", 1)
            .with_default(kDefaults.callgrind_samples),
        option::flag("--callgrind-coherent", "The callgrind workload locates coherently, over the cells' face neighbours."),
    });

// ---- Work over a sample set.

struct Work {
    LocateCounters counters;
    double seconds = 0.0;
    std::vector<std::uint32_t> answers;

    double per_located(std::uint64_t v) const { return ratio(double(v), double(counters.found)); }
    double qps() const { return ratio(double(counters.queries), seconds); }
};

Work run_queries(const Structure& s, const PreparedPart& part, const std::vector<Vec3f>& points, unsigned threads,
                 bool keep_answers) {
    Work w;
    w.answers.resize(points.size());
    const auto t = Clock::now();
    s.locate(part.mesh.view(), points, w.answers, w.counters, threads);
    w.seconds = seconds_since(t);
    if (!keep_answers) w.answers = {};
    return w;
}

// Kept out of line so that callgrind can collect exactly this function.
[[gnu::noinline]] LocateCounters callgrind_queries(const Structure& s, const CellMeshView& mesh,
                                                    std::span<const Vec3f> points, std::span<std::uint32_t> out,
                                                    std::span<const std::uint32_t> neighbours) {
    LocateCounters c;
    s.locate(mesh, points, out, c, 1, neighbours);
    return c;
}

std::string grouped(double v) {
    const auto n = static_cast<long long>(std::llround(v));
    std::string digits = std::to_string(n < 0 ? -n : n), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i != 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return (n < 0 ? "-" : "") + out;
}
std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
std::string res_string(const StructureStats& s) {
    return std::to_string(s.top_resolution[0]) + "x" + std::to_string(s.top_resolution[1]) + "x" +
           std::to_string(s.top_resolution[2]);
}

// One row: label, ours (Cartesian, cylindrical, ratio), the paper's (Cartesian, cylindrical, ratio).
void row(const std::string& label, const std::string& c, const std::string& y, const std::string& r,
         const std::string& pc, const std::string& py, const std::string& pr) {
    std::printf("%-34s %16s %16s %7s | %14s %14s %7s\n", label.c_str(), c.c_str(), y.c_str(), r.c_str(), pc.c_str(),
                py.c_str(), pr.c_str());
}
void row_num(const std::string& label, double c, double y, double pc, double py, bool counts = true) {
    auto f = [&](double v) { return counts ? grouped(v) : fmt("%.2f", v); };
    row(label, f(c), f(y), fmt("%.2f", ratio(y, c)), pc > 0 ? f(pc) : "-", py > 0 ? f(py) : "-",
        pc > 0 ? fmt("%.2f", ratio(py, pc)) : "-");
}
void row_ours(const std::string& label, double c, double y, const char* f) {
    row(label, fmt(f, c), fmt(f, y), fmt("%.2f", ratio(y, c)), "", "", "");
}

nlohmann::json work_json(const Structure& s, const Work& w, const ViewSamples& v) {
    const LocateCounters& c = w.counters;
    const double scale = v.frame_scale();
    nlohmann::json j = {
        {"name", s.name()},
        {"queries", c.queries},
        {"found", c.found},
        {"cells_tested", c.cells_tested},
        {"internal_nodes_visited", c.internal_nodes_visited},
        {"leaf_nodes_visited", c.leaf_nodes_visited},
        {"not_converged", c.not_converged},
        {"invalid_references", c.invalid_references},
        {"seconds", w.seconds},
        {"queries_per_second", w.qps()},
        {"per_located_sample",
         {{"cells_tested", w.per_located(c.cells_tested)},
          {"internal_nodes_visited", w.per_located(c.internal_nodes_visited)},
          {"leaf_nodes_visited", w.per_located(c.leaf_nodes_visited)}}},
        {"per_frame",
         {{"cells_tested", double(c.cells_tested) * scale},
          {"internal_nodes_visited", double(c.internal_nodes_visited) * scale},
          {"leaf_nodes_visited", double(c.leaf_nodes_visited) * scale}}},
    };
    return j;
}

nlohmann::json view_json(const ViewSamples& v) {
    return {{"width", v.view.width},           {"height", v.view.height},
            {"step", v.view.step},             {"stride", v.view.stride},
            {"subset_rays", v.rays},           {"subset_rays_hit", v.rays_hit},
            {"subset_samples", v.points.size()}, {"frame_samples", v.frame_samples},
            {"frame_rays_hit", v.frame_rays_hit}, {"truncated_rays", v.truncated_rays}};
}

int callgrind_workload(const Options& opt) {
    const StructureKind kind = structure_kind_by_key(opt.callgrind_structure);
    const PumpPart part_id = opt.parts.front();
    const PreparedPart part = prepare_part(part_id, opt.scale, 1);
    const Structure s = build_measured(kind, part, {.threads = 1});
    ViewConfig view{.width = opt.size, .height = opt.size, .step = paper_step(part_id)};
    view.stride = stride_for(part.box, view, opt.callgrind_samples);
    ViewSamples v = make_view_samples(part.box, view);
    if (v.points.size() > opt.callgrind_samples) v.points.resize(opt.callgrind_samples);
    std::vector<std::uint32_t> out(v.points.size());
    std::vector<CellNeighbourRow> rows;
    if (opt.callgrind_coherent) rows = compute_face_neighbours(part.mesh.view());
    const LocateCounters c = callgrind_queries(s, part.mesh.view(), v.points, out, flat_neighbours(rows));
    std::printf("callgrind workload: %s%s on %s scale %g (%zu cells), %zu view samples (stride %u, step %g), one thread\n",
                s.name().c_str(), opt.callgrind_coherent ? " (coherent)" : "", part.name.c_str(), opt.scale, part.mesh.hexes.size(), v.points.size(), view.stride,
                view.step);
    std::printf("queries %llu found %llu cells_tested %llu internal %llu leaf %llu\n",
                static_cast<unsigned long long>(c.queries), static_cast<unsigned long long>(c.found),
                static_cast<unsigned long long>(c.cells_tested),
                static_cast<unsigned long long>(c.internal_nodes_visited),
                static_cast<unsigned long long>(c.leaf_nodes_visited));
    return 0;
}

// ---- One part: the tables, the located samples, the sweeps.

// Memory, memory with the mesh, bytes per cell and build time, the rows both tables share.
void print_memory_rows(const StructureStats& c, const StructureStats& y, const double (&paper_mb)[2]) {
    row_num("memory MiB (structure; paper MB)", c.structure_mib(), y.structure_mib(), paper_mb[0], paper_mb[1], false);
    row_ours("memory with mesh MiB", c.total_mib(), y.total_mib(), "%.1f");
    row_ours("bytes per cell", double(c.structure_bytes) / double(c.cells), double(y.structure_bytes) / double(y.cells),
             "%.1f");
    row_ours("build s", c.build_seconds, y.build_seconds, "%.2f");
}

void print_fps_row(const Work& c, const Work& y, const double (&paper_fps)[2]) {
    row("CPU queries/s (M) | paper GPU fps", fmt("%.3f", c.qps() / 1e6), fmt("%.3f", y.qps() / 1e6),
        fmt("%.2f", ratio(y.qps(), c.qps())), fmt("%.2f", paper_fps[0]), fmt("%.2f", paper_fps[1]),
        fmt("%.2f", ratio(paper_fps[1], paper_fps[0])));
}

// Table 2 from the grids (st[0], st[1]) and their work; fs scales the subset to the frame.
void print_table2(const std::vector<Structure>& st, const std::vector<Work>& work, double fs, const PaperTable2& p2) {
    const StructureStats &g0 = st[0].stats, &g1 = st[1].stats;
    row("Table 2 (two-level grids)", "Cartesian", "cylindrical", "ratio", "paper Cart.", "paper cyl.", "ratio");
    row("top grid resolution", res_string(g0), res_string(g1), "", p2.top_res[0], p2.top_res[1], "");
    row("hexahedra per grid cell", std::to_string(g0.refs_per_cell_min) + "-" + std::to_string(g0.refs_per_cell_max),
        std::to_string(g1.refs_per_cell_min) + "-" + std::to_string(g1.refs_per_cell_max), "",
        "0-" + std::to_string(p2.per_cell_max[0]), "0-" + std::to_string(p2.per_cell_max[1]), "");
    row_num("number of grid cells", double(g0.grid_cells), double(g1.grid_cells), p2.grid_cells[0], p2.grid_cells[1]);
    row_num("hexahedra in total (references)", double(g0.references), double(g1.references), p2.references[0],
            p2.references[1]);
    print_memory_rows(g0, g1, p2.memory_mb);
    row_ours("cells tested per located sample", work[0].per_located(work[0].counters.cells_tested),
             work[1].per_located(work[1].counters.cells_tested), "%.2f");
    row_num("hexahedra visited per frame", double(work[0].counters.cells_tested) * fs,
            double(work[1].counters.cells_tested) * fs, p2.visited[0], p2.visited[1]);
    print_fps_row(work[0], work[1], p2.fps);
    std::printf("\n");
}

// Table 3 from the BVHs (st[2], st[3]) and their work.
void print_table3(const std::vector<Structure>& st, const std::vector<Work>& work, double fs, const PaperTable3& p3,
                  double hex_area) {
    const StructureStats &b0 = st[2].stats, &b1 = st[3].stats;
    row("Table 3 (BVHs)", "Cartesian", "cylindrical", "ratio", "paper Cart.", "paper cyl.", "ratio");
    row("tree levels", std::to_string(b0.tree_levels), std::to_string(b1.tree_levels), "",
        std::to_string(p3.levels[0]), std::to_string(p3.levels[1]), "");
    row_num("number of BVH nodes", double(b0.nodes), double(b1.nodes), p3.nodes[0], p3.nodes[1]);
    row_num("hexahedra in total (leaf refs)", double(b0.bounding_volumes), double(b1.bounding_volumes),
            p3.hexahedra[0], p3.hexahedra[1]);
    print_memory_rows(b0, b1, p3.memory_mb);
    row("surface area: hexahedra", fmt("%.4g", hex_area), "", "", fmt("%.2f", p3.area_hex), "", "");
    row("surface area: bounding volumes", fmt("%.4g", b0.bounds_area), fmt("%.4g", b1.bounds_area),
        fmt("%.2f", ratio(b1.bounds_area, b0.bounds_area)), fmt("%.2f", p3.area_cart), fmt("%.2f", p3.area_cyl),
        fmt("%.2f", ratio(p3.area_cyl, p3.area_cart)));
    row_ours("internal nodes per located sample", work[2].per_located(work[2].counters.internal_nodes_visited),
             work[3].per_located(work[3].counters.internal_nodes_visited), "%.2f");
    row_ours("leaf nodes per located sample", work[2].per_located(work[2].counters.leaf_nodes_visited),
             work[3].per_located(work[3].counters.leaf_nodes_visited), "%.2f");
    row_ours("cells tested per located sample", work[2].per_located(work[2].counters.cells_tested),
             work[3].per_located(work[3].counters.cells_tested), "%.2f");
    row_num("internal nodes visited per frame", double(work[2].counters.internal_nodes_visited) * fs,
            double(work[3].counters.internal_nodes_visited) * fs, p3.internal_visited[0], p3.internal_visited[1]);
    row_num("leaf nodes visited per frame", double(work[2].counters.leaf_nodes_visited) * fs,
            double(work[3].counters.leaf_nodes_visited) * fs, p3.leaf_visited[0], p3.leaf_visited[1]);
    print_fps_row(work[2], work[3], p3.fps);
}

// The located samples per structure. The grids return the lowest-numbered containing cell, so
// they must agree exactly; a BVH may pick another cell where two share a face, so only its
// found count is compared. Returns the samples on which the grids differ.
std::uint64_t print_located(const std::vector<Work>& work, std::size_t samples) {
    std::uint64_t grid_differ = 0;
    for (std::size_t i = 0; i < samples; ++i) grid_differ += work[0].answers[i] != work[1].answers[i] ? 1 : 0;
    auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    std::printf("\nlocated samples: %llu %llu %llu %llu of %zu (grids differ on %llu); "
                "not converged %llu %llu %llu %llu\n\n",
                u(work[0].counters.found), u(work[1].counters.found), u(work[2].counters.found),
                u(work[3].counters.found), samples, u(grid_differ), u(work[0].counters.not_converged),
                u(work[1].counters.not_converged), u(work[2].counters.not_converged),
                u(work[3].counters.not_converged));
    return grid_differ;
}

// What one part's sweeps run on.
struct PartRun {
    const Options& opt;
    const PreparedPart& part;
    unsigned threads;
    ViewConfig view;              // the tables' view
    ViewConfig sweep_view;        // the sweeps' coarser pixel subset
    ViewSamples sweep_samples;    // its samples at the paper's step
};

// Figure 10 (CPU side): the same pixels at other sampling distances, into pj["step_sweep"].
void step_sweep(const PartRun& r, const std::vector<Structure>& st, nlohmann::json& pj) {
    std::printf("sampling-distance sweep (Figure 10), stride %u; per frame (x full-frame samples / subset):\n",
                r.sweep_view.stride);
    std::printf("%-8s %12s %14s %14s %6s %14s %14s %6s %14s %14s %6s\n", "step x", "frame smpl", "cart grid cells",
                "cyl grid cells", "ratio", "cart internal", "cyl internal", "ratio", "cart leaf", "cyl leaf", "ratio");
    for (double m : r.opt.step_sweep) {
        ViewConfig v2 = r.sweep_view;
        v2.step = r.view.step * m;
        const ViewSamples s2 = make_view_samples(r.part.box, v2);
        const double f2 = s2.frame_scale();
        nlohmann::json sj = {{"step_multiple", m}, {"view", view_json(s2)}};
        std::vector<Work> w2;
        for (const Structure& s : st) {
            w2.push_back(run_queries(s, r.part, s2.points, r.threads, false));
            sj["work"].push_back(work_json(s, w2.back(), s2));
        }
        const double gc0 = double(w2[0].counters.cells_tested) * f2, gc1 = double(w2[1].counters.cells_tested) * f2;
        const double in0 = double(w2[2].counters.internal_nodes_visited) * f2,
                     in1 = double(w2[3].counters.internal_nodes_visited) * f2;
        const double lf0 = double(w2[2].counters.leaf_nodes_visited) * f2,
                     lf1 = double(w2[3].counters.leaf_nodes_visited) * f2;
        std::printf("%-8g %12s %14s %14s %6.2f %14s %14s %6.2f %14s %14s %6.2f\n", m,
                    grouped(double(s2.frame_samples)).c_str(), grouped(gc0).c_str(), grouped(gc1).c_str(),
                    ratio(gc1, gc0), grouped(in0).c_str(), grouped(in1).c_str(), ratio(in1, in0),
                    grouped(lf0).c_str(), grouped(lf1).c_str(), ratio(lf1, lf0));
        pj["step_sweep"].push_back(sj);
    }
    std::printf("\n");
}

// Figure 9: λ2 for both grids, over the sweep samples, into pj["lambda2_sweep"]. The default
// λ2 is measured on the grids already built; then everything is freed, since the finest grids
// take gigabytes.
void lambda2_sweep(const PartRun& r, std::vector<Structure>& st, nlohmann::json& pj) {
    struct Entry {
        double mib = 0, secs = 0, cps = 0, qps = 0;
        nlohmann::json json;
    };
    // Throughput is the best of a few runs: it turns into the figure's frame time, and the
    // machine is shared.
    constexpr int kThroughputRuns = 3;
    const std::vector<Vec3f>& points = r.sweep_samples.points;
    auto measure = [&](const Structure& s) {
        Work w = run_queries(s, r.part, points, r.threads, false);
        for (int run = 1; run < kThroughputRuns; ++run)
            w.seconds = std::min(w.seconds, run_queries(s, r.part, points, r.threads, false).seconds);
        Entry e{s.stats.structure_mib(), s.stats.build_seconds, w.per_located(w.counters.cells_tested), w.qps(),
                s.stats.to_json()};
        e.json["work"] = work_json(s, w, r.sweep_samples);
        return e;
    };
    Entry at_default[2];
    for (int i = 0; i < 2; ++i) at_default[i] = measure(st[static_cast<std::size_t>(i)]);
    st.clear();
    std::printf("lambda2 sweep (Figure 9), %zu samples (stride %u):\n", points.size(), r.sweep_view.stride);
    std::printf("%-8s %10s %10s %6s %9s %9s %10s %10s %6s %10s %10s %6s\n", "lambda2", "cart MiB", "cyl MiB", "ratio",
                "cart s", "cyl s", "cart c/smp", "cyl c/smp", "ratio", "cart Mq/s", "cyl Mq/s", "ratio");
    for (double l2 : r.opt.lambda2_sweep) {
        nlohmann::json lj = {{"lambda2", l2}};
        Entry e[2];
        for (int i = 0; i < 2; ++i) {
            e[i] = l2 == kStructureDefaults.lambda2 ? at_default[i]
                                           : measure(build_measured(kAllStructures[static_cast<std::size_t>(i)], r.part,
                                                                    {.lambda2 = l2, .threads = r.threads}));
            lj["structures"].push_back(e[i].json);
        }
        std::printf("%-8g %10.1f %10.1f %6.2f %9.2f %9.2f %10.2f %10.2f %6.2f %10.3f %10.3f %6.2f\n", l2, e[0].mib,
                    e[1].mib, ratio(e[1].mib, e[0].mib), e[0].secs, e[1].secs, e[0].cps, e[1].cps,
                    ratio(e[1].cps, e[0].cps), e[0].qps / 1e6, e[1].qps / 1e6, ratio(e[1].qps, e[0].qps));
        std::fflush(stdout);
        pj["lambda2_sweep"].push_back(lj);
    }
    std::printf("\n");
}

// Builds the four structures for one part, prints and returns its tables, work and sweeps.
nlohmann::json run_part(const Options& opt, PumpPart part_id, unsigned threads) {
    const PreparedPart part = prepare_part(part_id, opt.scale, threads);
    const int pi = static_cast<int>(part_id);
    std::printf("== %s: %zu cells, %zu vertices (mesh %.2f s, bounds %.2f s)\n", part.name.c_str(),
                part.mesh.hexes.size(), part.mesh.positions.size(), part.mesh_seconds, part.bounds_seconds);

    std::vector<Structure> st;
    for (StructureKind kind : kAllStructures) st.push_back(build_measured(kind, part, {.threads = threads}));
    const double hex_area = hex_surface_area(part.mesh.view());

    ViewConfig view{.width = opt.size, .height = opt.size, .step = paper_step(part_id), .stride = opt.stride};
    if (view.stride == 0) view.stride = stride_for(part.box, view, opt.min_samples);
    const ViewSamples samples = make_view_samples(part.box, view);
    auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    std::printf("view: step %g, stride %u: %zu samples on %llu of %llu rays; full frame %llu samples on %llu rays "
                "(%llu truncated)\n\n",
                view.step, view.stride, samples.points.size(), u(samples.rays_hit), u(samples.rays),
                u(samples.frame_samples), u(samples.frame_rays_hit), u(samples.truncated_rays));

    std::vector<Work> work;
    for (const Structure& s : st) work.push_back(run_queries(s, part, samples.points, threads, true));
    print_table2(st, work, samples.frame_scale(), kPaperTable2[pi]);
    print_table3(st, work, samples.frame_scale(), kPaperTable3[pi], hex_area);
    const std::uint64_t grid_differ = print_located(work, samples.points.size());

    nlohmann::json pj = {{"part", part.name},
                         {"cells", part.mesh.hexes.size()},
                         {"vertices", part.mesh.positions.size()},
                         {"mesh_seconds", part.mesh_seconds},
                         {"bounds_seconds", part.bounds_seconds},
                         {"box", {{"lo", {part.box.lo.x, part.box.lo.y, part.box.lo.z}},
                                  {"hi", {part.box.hi.x, part.box.hi.y, part.box.hi.z}}}},
                         {"hex_surface_area", hex_area},
                         {"view", view_json(samples)},
                         {"grids_differ", grid_differ},
                         {"paper", paper_json(part_id)}};
    for (std::size_t i = 0; i < st.size(); ++i) {
        nlohmann::json s = st[i].stats.to_json();
        s["hex_surface_area"] = hex_area;
        s["build_peak_mib"] = st[i].build_peak_mib;
        pj["structures"].push_back(s);
        pj["work"].push_back(work_json(st[i], work[i], samples));
    }
    work.clear();

    if (opt.step_sweep.empty() && opt.lambda2_sweep.empty()) return pj;
    PartRun r{opt, part, threads, view, view, {}};
    r.sweep_view.stride = std::max(view.stride, stride_for(part.box, view, opt.sweep_min_samples));
    r.sweep_samples = make_view_samples(part.box, r.sweep_view);
    pj["sweep_view"] = view_json(r.sweep_samples);
    if (!opt.step_sweep.empty()) step_sweep(r, st, pj);
    if (!opt.lambda2_sweep.empty()) lambda2_sweep(r, st, pj);
    return pj;
}

int run(const Options& opt) {
    if (!opt.callgrind_structure.empty()) return callgrind_workload(opt);

    const MachineInfo machine = machine_info();
    const unsigned threads = opt.threads ? opt.threads : std::max(1u, machine.hardware_threads);
    std::printf("machine: %s\n", machine.line().c_str());
    std::printf("input: synthetic pump, scale %g; lambda1 1/16, lambda2 4, BVH leaf 1; %ux%u view, default camera, "
                "the paper's sampling distances, no early termination; %u threads\n",
                opt.scale, opt.size, opt.size, threads);
    std::printf("ratio = cylindrical / Cartesian (the paper's 'Ratio' rows); paper values from its Tables 2 and 3\n\n");

    nlohmann::json report = {{"bench", "paper_tables"},
                             {"machine", machine.to_json()},
                             {"scale", opt.scale},
                             {"threads", threads},
                             {"lambda1", kStructureDefaults.lambda1},
                             {"lambda2", kStructureDefaults.lambda2},
                             {"leaf_size", kStructureDefaults.bvh_leaf_size},
                             {"min_samples", opt.min_samples},
                             {"sweep_min_samples", opt.sweep_min_samples}};
    report["command"] = opt.command;
    const auto run_start = Clock::now();
    for (PumpPart part_id : opt.parts) {
        report["parts"].push_back(run_part(opt, part_id, threads));
        std::fflush(stdout);
    }
    report["seconds"] = seconds_since(run_start);
    report["peak_resident_mib"] = run_peak_mib();
    std::printf("total %.1f s; process peak resident %.0f MiB\n", seconds_since(run_start), run_peak_mib());
    if (!opt.json_path.empty()) std::ofstream(opt.json_path) << report.dump(1) << '\n';
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return bench::run_program(kPaperTablesBench, argc, argv, run); }
