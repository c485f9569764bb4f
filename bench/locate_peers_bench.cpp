// CPU point location: cylacc's four structures beside the Embree point queries a user would pick
// (bench/peers/embree_point_query.h: first hit, and first hit after a per-thread last-cell hint)
// and the validator's oracle (preprocess/oracles/cell_oracle.h) on the same view-ray samples, one
// thread and all threads, with build time and memory per cell; and the inputs VTK's locators need
// to answer the same queries (bench/peers/vtk_locators.py reads them). Throughput ratios are
// against the best peer measured here (per thread count, the oracle left out) and, once the VTK
// results exist, against the best of all by bench/make_report.py.
//
//   locate_peers_bench [--scale S] [--parts diffuser,inlet,rotor] [--mesh FILE]... [--skip-non-hex]
//                      [--points N] [--distribution view-rays|uniform] [--seed K]
//                      [--threads N] [--repeats 3] [--work-dir DIR] [--json FILE]
//
// --parts none leaves the pump out; each --mesh adds a mesh file cylacc-bake reads (a real-world
// mesh: the tests' OpenFOAM mixer, bench/meshes/), in the world frame, named by its stem;
// --skip-non-hex drops a mesh file's other cells, as cylacc-bake's option does.
// Points, the same for every locator: with view-rays (the default), the samples of the part's
// 768×768 default view at the paper's sampling distance (bench/bench_support.h; for a mesh file,
// cylacc-render's default step, the diagonal / 512), every K-th pixel with K the largest that
// still gives N samples; with uniform, N points uniform in the box of the stored positions, drawn
// from --seed (the same points for the same seed, part and N), where no two follow each other.
// Written to DIR/PART/: mesh.vtu (the stored float32 positions, exact as Float64, in the axis
// frame, which is the world frame for the pump), points.f32 (N×3 little-endian float32),
// cylacc.u32 (the two-level Cartesian grid's answer per point: the lowest-numbered containing
// cell, 0xffffffff for none), and meta.json.
//
// The Embree peers test each candidate with the float predicate the structures use and stop at
// the first containing cell, as the structures do; their memory is what Embree's device reports
// allocating, plus their copy of the boxes. The oracle tests each candidate with the
// double-precision predicate and finds the lowest-numbered containing cell (written for
// exactness, not speed); its memory is the rise in resident memory over its build.
#include <embree3/rtcore.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_options.h"
#include "bench/bench_support.h"
#include "bench/peers/embree_point_query.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/mesh/vtu_writer.h"
#include "preprocess/oracles/cell_oracle.h"

namespace {

using namespace cylacc;
using namespace cylacc::bench;

// Where the points are drawn: along the default view's rays, or uniform in the bounding box.
enum class PointDistribution { view_rays, uniform };
constexpr PointDistribution kPointDistributions[] = {PointDistribution::view_rays, PointDistribution::uniform};
constexpr const char* point_distribution_name(PointDistribution d) {
    return d == PointDistribution::uniform ? "uniform" : "view-rays";
}

struct Options : bench::PumpRun {
    std::vector<std::string> meshes;
    bool skip_non_hex = false;
    std::uint64_t points = 200000;
    PointDistribution distribution = PointDistribution::view_rays;
    std::uint64_t seed = 24301;  // cylacc-validate's default seed
    unsigned repeats = 3;  // each timing is the best of this many runs: the machine is shared
    std::string work_dir = "bench-work";
    std::string json_path;

    Options() = default;
    explicit Options(const ParsedArgs& args)
        : PumpRun(args),
          meshes(args.all("--mesh")),
          skip_non_hex(args.has("--skip-non-hex")),
          points(args.integer<std::uint64_t>("--points")),
          distribution(named_value(args.text("--distribution"), kPointDistributions, point_distribution_name)),
          seed(args.integer<std::uint64_t>("--seed")),
          repeats(args.integer<unsigned>("--repeats")),
          work_dir(args.text("--work-dir")),
          json_path(args.value("--json")) {}
};

const Options kDefaults;

const ToolSpec kLocatePeersBench = bench::pump_program(
    "locate_peers_bench", "CPU point location: cylacc's structures beside Embree's point queries, and inputs for VTK's",
    {
        option::text("--mesh", "FILE", "Also a mesh file cylacc-bake reads, named by its stem.").with_repeats(),
        option::flag("--skip-non-hex", "Drop a mesh file's cells that are not hexahedra instead of failing."),
        option::integer("--points", "N", "Points per input.", 1).with_default(kDefaults.points),
        option::choice("--distribution", "Points along the default view's rays, or uniform in the bounding box.",
                       choice_names(kPointDistributions, point_distribution_name))
            .with_default(point_distribution_name(kDefaults.distribution)),
        option::integer("--seed", "K", "Seed of the uniform points.", 0).with_default(kDefaults.seed),
        option::integer("--repeats", "N", "Each timing is the best of N runs.", 1).with_default(kDefaults.repeats),
        option::text("--work-dir", "DIR", "Where the inputs of the VTK peer go.").with_default(kDefaults.work_dir),
        option::text("--json", "FILE", "Also write the results as JSON."),
    },
    bench::parts_option().with_words({"none"}));

template <class T>
void write_raw(const std::filesystem::path& path, const std::vector<T>& v) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

struct Timing {
    double seconds = 0.0;
    std::uint64_t queries = 0, found = 0;
    double qps() const { return ratio(double(queries), seconds); }
};

// What one input's locators are measured on.
struct Bench {
    const PreparedPart& part;
    const std::vector<Vec3f>& points;
    const std::vector<unsigned>& thread_counts;  // 1, then all
    unsigned repeats;
};

// The best of `repeats` runs of run(threads), which returns its counters, per thread count;
// each thread count's best goes into `runs`.
template <class Run>
std::vector<Timing> best_timings(const Bench& b, Run&& run, nlohmann::json& runs) {
    std::vector<Timing> timings;
    for (unsigned th : b.thread_counts) {
        decltype(run(th)) c{};
        double best = 0.0;
        for (unsigned r = 0; r < b.repeats; ++r) {
            const auto t = Clock::now();
            c = run(th);
            const double sec = seconds_since(t);
            best = r == 0 ? sec : std::min(best, sec);
        }
        timings.push_back({best, c.queries, c.found});
        runs.push_back({{"threads", th}, {"seconds", timings.back().seconds},
                        {"queries_per_second", timings.back().qps()}, {"found", c.found},
                        {"cells_tested", c.cells_tested}});
    }
    return timings;
}

// The share of answers equal to the reference's.
double agreement(const std::vector<std::uint32_t>& answers, const std::vector<std::uint32_t>& reference) {
    std::uint64_t agree = 0;
    for (std::size_t k = 0; k < answers.size(); ++k) agree += answers[k] == reference[k] ? 1 : 0;
    return ratio(double(agree), double(answers.size()));
}

// cells_per_found: cylacc's cells tested per located point (0: not counted, as for the peers).
void print_row(const char* name, double build_s, double bytes_per_cell, const std::vector<Timing>& timings,
               double agree, double cells_per_found = 0.0) {
    std::printf("%-26s %9.2f %10.1f %9llu %12.0f %12.0f %8.2f %9.4f", name, build_s, bytes_per_cell,
                static_cast<unsigned long long>(timings[0].found), timings[0].qps(), timings.back().qps(),
                ratio(timings.back().qps(), timings[0].qps()), agree);
    if (cells_per_found > 0.0) std::printf(" %8.2f", cells_per_found);
    std::printf("\n");
}

// cylacc's structures, in kAllStructures order, each built once and measured into pj["cylacc"]
// alone and then with coherent location over the mesh's cell_neighbours (name + "_coherent"; its
// bytes include the neighbour table's, 24 per cell). Returns the Cartesian grid's answers: the
// reference every locator's agreement is measured against.
std::vector<std::uint32_t> measure_structures(const Bench& b, nlohmann::json& pj) {
    const CellMeshView mv = b.part.mesh.view();
    const double cells = double(b.part.mesh.hexes.size());
    const auto neighbours_start = Clock::now();
    const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mv);
    const double neighbours_seconds = seconds_since(neighbours_start);
    std::vector<std::uint32_t> reference(b.points.size());
    for (StructureKind kind : kAllStructures) {
        const Structure s = build_measured(kind, b.part, {.threads = b.thread_counts.back()});
        for (const bool coherent : {false, true}) {
            const std::span<const std::uint32_t> neighbours = coherent ? flat_neighbours(rows) : std::span<const std::uint32_t>{};
            const std::string name = s.name() + (coherent ? "_coherent" : "");
            const double build_s = s.stats.build_seconds + (coherent ? neighbours_seconds : 0.0);
            const std::uint64_t bytes = s.bytes() + (coherent ? rows.size() * sizeof(CellNeighbourRow) : 0);
            std::vector<std::uint32_t> out(b.points.size());
            nlohmann::json sj = {{"name", name}, {"structure", s.name()}, {"coherent", coherent},
                                 {"build_seconds", build_s}, {"bytes", bytes}, {"bytes_per_cell", double(bytes) / cells},
                                 {"build_peak_mib", s.build_peak_mib}};
            LocateCounters work;
            const std::vector<Timing> timings = best_timings(b, [&](unsigned th) {
                LocateCounters c;
                s.locate(mv, b.points, out, c, th, neighbours);
                work = c;
                return c;
            }, sj["runs"]);
            if (kind == StructureKind::cart_grid && !coherent) reference = out;
            const double agree = agreement(out, reference);
            const double cells_per_found = ratio(double(work.cells_tested), double(work.found));
            sj["agreement_with_cartesian_grid"] = agree;
            sj["cells_tested_per_found"] = cells_per_found;
            sj["hint_hits"] = work.hint_hits;
            sj["walk_steps"] = work.walk_steps;
            sj["fallbacks"] = work.fallbacks;
            sj["walks"] = work.walks;
            sj["walk_estimates"] = work.walk_estimates;
            sj["estimates_per_found"] = ratio(double(work.walk_estimates), double(work.found));
            print_row(name.c_str(), build_s, double(bytes) / cells, timings, agree, cells_per_found);
            pj["cylacc"].push_back(sj);
        }
    }
    return reference;
}

// A peer's name and its timings per thread count: what the best peer is chosen from.
struct PeerResult {
    std::string name;
    std::vector<Timing> timings;
};

// The validator's oracle (Embree's point query over the cells, double predicate, lowest
// containing cell), into pj["peers"] with the role "oracle": it is timed and shown, and no
// throughput ratio is taken against it.
void measure_oracle(const Bench& b, const std::vector<std::uint32_t>& reference, nlohmann::json& pj) {
    const double cells = double(b.part.mesh.hexes.size());
    const double rss0 = resident_mib();
    const auto t = Clock::now();
    const CellOracle oracle(b.part.mesh.view(), {.threads = b.thread_counts.back()});
    const double build_s = seconds_since(t);
    const double mib = resident_mib() - rss0;
    std::vector<std::uint32_t> out(b.points.size());
    nlohmann::json ej = {{"name", "embree_point_query"}, {"role", "oracle"}, {"build_seconds", build_s},
                         {"resident_rise_mib", mib}, {"bytes_per_cell", mib * 1048576.0 / cells},
                         {"predicate", "double"}};
    const std::vector<Timing> timings =
        best_timings(b, [&](unsigned th) { return oracle.query_batch(b.points, out, th); }, ej["runs"]);
    ej["agreement_with_cartesian_grid"] = agreement(out, reference);
    print_row("oracle (embree, dbl)", build_s, mib * 1048576.0 / cells, timings, agreement(out, reference));
    pj["peers"].push_back(ej);
}

// The Embree point queries over the stored cell boxes with the float predicate and first-hit exit
// (bench/peers/embree_point_query.h), without and with the per-thread last-cell hint, into
// pj["peers"] with the role "peer". Returns their timings.
std::vector<PeerResult> measure_embree_peers(const Bench& b, const std::vector<std::uint32_t>& reference,
                                             nlohmann::json& pj) {
    const double cells = double(b.part.mesh.hexes.size());
    const double rss0 = resident_mib();
    const auto t = Clock::now();
    const EmbreePointQuery peer(b.part.mesh.view(), b.part.bounds);
    const double build_s = seconds_since(t);
    const double mib = resident_mib() - rss0;
    const double bytes_per_cell = double(peer.bytes()) / cells;
    std::vector<PeerResult> results;
    for (const bool hinted : {false, true}) {
        const std::string name = hinted ? "embree_first_hit_hint" : "embree_first_hit";
        std::vector<std::uint32_t> out(b.points.size());
        nlohmann::json ej = {{"name", name}, {"role", "peer"}, {"build_seconds", build_s},
                             {"resident_rise_mib", mib}, {"embree_bytes", peer.bytes()},
                             {"bytes_per_cell", bytes_per_cell}, {"predicate", "float"},
                             {"build_quality", "high"}, {"last_cell_hint", hinted}};
        const std::vector<Timing> timings = best_timings(b, [&](unsigned th) {
            return peer.locate_batch(b.points, out, th, hinted);
        }, ej["runs"]);
        ej["agreement_with_cartesian_grid"] = agreement(out, reference);
        print_row(hinted ? "embree + hint" : "embree first hit", build_s, bytes_per_cell, timings,
                  agreement(out, reference));
        pj["peers"].push_back(ej);
        results.push_back({name, timings});
    }
    return results;
}

// Per thread count, the fastest of `peers`, into pj["best_peer"]; then each structure's
// throughput over it, printed and into its "throughput_over_best_peer".
void report_ratios(const Bench& b, const std::vector<PeerResult>& peers, nlohmann::json& pj) {
    std::vector<double> best_qps;
    std::printf("best peer:");
    for (std::size_t k = 0; k < b.thread_counts.size(); ++k) {
        const PeerResult* best = &peers.front();
        for (const PeerResult& p : peers)
            if (p.timings[k].qps() > best->timings[k].qps()) best = &p;
        best_qps.push_back(best->timings[k].qps());
        pj["best_peer"].push_back({{"threads", b.thread_counts[k]}, {"name", best->name},
                                   {"queries_per_second", best_qps.back()}});
        std::printf("  %u thread%s %s", b.thread_counts[k], b.thread_counts[k] == 1 ? "" : "s", best->name.c_str());
    }
    std::printf("\ncylacc / best peer throughput (1 thread, %u threads):", b.thread_counts.back());
    for (auto& sj : pj["cylacc"]) {
        std::printf("  %s", sj["name"].get<std::string>().c_str());
        for (std::size_t k = 0; k < best_qps.size(); ++k) {
            const double q = ratio(sj["runs"][k]["queries_per_second"].get<double>(), best_qps[k]);
            sj["throughput_over_best_peer"].push_back(q);
            std::printf(" %.2f", q);
        }
    }
    std::printf("\n\n");
}

// The points every locator answers for one input, and what the report says of them.
struct BenchPoints {
    std::vector<Vec3f> points;
    nlohmann::json description;  // into the part's JSON: "view" for view rays, "uniform" otherwise
    std::string line;            // the printed summary
};

// `count` points uniform in `box`, from `seed`: the same points for the same box, count and seed.
std::vector<Vec3f> uniform_points(const AabbD& box, std::uint64_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Vec3f> points(count);
    for (Vec3f& p : points)
        for (int a = 0; a < 3; ++a) p[a] = static_cast<float>(box.lo[a] + unit(rng) * (box.hi[a] - box.lo[a]));
    return points;
}

BenchPoints draw_points(const Options& opt, const PreparedPart& part, std::optional<PumpPart> pump_part) {
    if (opt.distribution == PointDistribution::uniform) {
        char line[160];
        std::snprintf(line, sizeof line, "%llu points uniform in the bounding box (seed %llu)",
                      static_cast<unsigned long long>(opt.points), static_cast<unsigned long long>(opt.seed));
        return {uniform_points(part.box, opt.points, opt.seed),
                {{"uniform", {{"seed", opt.seed}, {"samples", opt.points}}}}, line};
    }
    ViewConfig view{.step = pump_part ? paper_step(*pump_part) : default_step_for(part.box)};
    view.stride = stride_for(part.box, view, opt.points);
    ViewSamples samples = make_view_samples(part.box, view);
    char line[160];
    std::snprintf(line, sizeof line, "%zu samples (stride %u, step %g)", samples.points.size(), view.stride, view.step);
    nlohmann::json description = {{"view", {{"step", view.step}, {"stride", view.stride}, {"samples", samples.points.size()}}}};
    return {std::move(samples.points), std::move(description), line};
}

int run(const Options& opt) {
    const MachineInfo machine = machine_info();
    const unsigned all = opt.threads ? opt.threads : std::max(1u, machine.hardware_threads);
    std::vector<unsigned> thread_counts{1};
    if (all > 1) thread_counts.push_back(all);
    std::printf("machine: %s\n", machine.line().c_str());
    const bool uniform = opt.distribution == PointDistribution::uniform;
    const std::string threads_text = all > 1 ? "threads 1 and " + std::to_string(all) : std::string("1 thread");
    std::printf("input: synthetic pump, scale %g, and %zu mesh files; %llu%s; "
                "%s, best of %u runs; Embree %d.%d.%d point query\n\n",
                opt.scale, opt.meshes.size(), static_cast<unsigned long long>(opt.points),
                uniform ? " points uniform in the bounding box"
                        : "+ samples of the 768x768 default view at the paper's step (a mesh file's: diagonal / 512)",
                threads_text.c_str(), opt.repeats, RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
    nlohmann::json report = {{"bench", "locate_peers"}, {"machine", machine.to_json()}, {"scale", opt.scale},
                             {"threads", thread_counts}, {"repeats", opt.repeats},
                             {"distribution", point_distribution_name(opt.distribution)}};
    report["command"] = opt.command;

    // The pump's parts, then the mesh files, one at a time.
    const std::size_t inputs = opt.parts.size() + opt.meshes.size();
    for (std::size_t input = 0; input < inputs; ++input) {
        const bool pump = input < opt.parts.size();
        const PreparedPart part = pump ? prepare_part(opt.parts[input], opt.scale, all)
                                       : prepare_mesh_file(opt.meshes[input - opt.parts.size()], all, opt.skip_non_hex);
        const BenchPoints drawn = draw_points(opt, part, pump ? std::optional(opt.parts[input]) : std::nullopt);
        const std::vector<Vec3f>& pts = drawn.points;
        std::printf("== %s: %zu cells; %s\n", part.name.c_str(), part.mesh.hexes.size(), drawn.line.c_str());

        const std::filesystem::path dir = std::filesystem::path(opt.work_dir) / part.name;
        std::filesystem::create_directories(dir);
        const auto t = Clock::now();
        write_vtu(stored_mesh_as_hex_mesh(part), dir / "mesh.vtu");
        const double vtu_seconds = seconds_since(t);
        write_raw(dir / "points.f32", pts);

        nlohmann::json pj = {{"part", part.name}, {"source", pump ? "synthetic pump" : opt.meshes[input - opt.parts.size()]},
                             {"cells", part.mesh.hexes.size()},
                             {"vertices", part.mesh.positions.size()}, {"vtu_seconds", vtu_seconds}};
        pj.update(drawn.description);
        std::printf("%-26s %9s %10s %9s %12s %12s %8s %9s %8s\n", "locator", "build s", "bytes/cell", "found",
                    "q/s 1 thread", "q/s threads", "scaling", "agree", "cells/found");

        const Bench bench{part, pts, thread_counts, opt.repeats};
        const std::vector<std::uint32_t> reference = measure_structures(bench, pj);
        write_raw(dir / "cylacc.u32", reference);
        measure_oracle(bench, reference, pj);
        report_ratios(bench, measure_embree_peers(bench, reference, pj), pj);

        nlohmann::json meta = {{"part", part.name}, {"cells", part.mesh.hexes.size()}, {"points", pts.size()},
                               {"mesh", "mesh.vtu"}, {"points_file", "points.f32"}, {"cylacc_answers", "cylacc.u32"},
                               {"no_cell", kNoCell}, {"frame", "axis frame = world (axis z through the origin)"}};
        std::ofstream(dir / "meta.json") << meta.dump(1) << '\n';
        report["parts"].push_back(pj);
        std::fflush(stdout);
    }
    if (!opt.json_path.empty()) std::ofstream(opt.json_path) << report.dump(1) << '\n';
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return bench::run_program(kLocatePeersBench, argc, argv, run); }
