// The geometry layer at full scale: time to compute the stored cylindrical bounds of every
// cell, the CGAL exact cross-check of those bounds (violations, worst r_min slack, time), and
// the predicate's outcomes (inside, outside by the box, outside by Newton converged or stopped
// early, not converged) and Newton's iterations per outcome over the predicate calls a real
// point-location workload makes (every candidate cell of the cylindrical grid leaf that holds
// a sample point), each with the early exits and without them (HexMode::kFullIterations), and
// the verdicts they change. Two workloads: points half in random cells and half uniform in the
// part's box, in float (the GPU's arithmetic) and double (the CPU path); and the samples of the
// default 768×768 view along its rays (bench/bench_support.h), in float.
//
//   geometry_bench [--scale S] [--parts diffuser,inlet,rotor|none] [--mesh FILE]... [--points N]
//                  [--exact-cells N] [--threads N]
//
// --exact-cells 0 (the default) checks every cell; the check runs over all threads, each on
// its own slice of the cells. A mesh file is prepared as cylacc-bake stores it (the seam turn
// included) and sampled at cylacc-render's default step, the pump at the paper's.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_options.h"
#include "bench/bench_support.h"
#include "format/geometry/hex_predicate.h"
#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/exact/exact_bounds_check.h"
#include "preprocess/structures/two_level_grid_builder.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace {

using namespace cylacc;
using bench::Clock;
using bench::seconds_since;
struct Options : bench::PumpRun {
    std::vector<std::string> meshes;
    std::size_t points = 1'000'000;
    std::size_t exact_cells = 0;  // 0: every cell

    Options() = default;
    explicit Options(const ParsedArgs& args)
        : PumpRun(args),
          meshes(args.all("--mesh")),
          points(args.integer<std::size_t>("--points")),
          exact_cells(args.integer<std::size_t>("--exact-cells")) {}
};

const Options kDefaults;

const ToolSpec kGeometryBench = bench::pump_program(
    "geometry_bench", "stored bounds, the CGAL exact check and the predicate's outcomes on the synthetic pump",
    {
        option::text("--mesh", "FILE", "Also a mesh file cylacc-bake reads, named by its stem.").with_repeats(),
        option::integer("--points", "N", "Sample points of each predicate workload.", 1).with_default(kDefaults.points),
        option::integer("--exact-cells", "N", "Cells the exact check covers, an evenly strided sample beyond; 0 = all.", 0)
            .with_default(kDefaults.exact_cells),
    },
    bench::parts_option().with_words({"none"}));

// The exact check over `threads` slices of the cells, merged.
ExactCheckReport exact_check_parallel(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds,
                                      std::size_t max_cells, unsigned threads) {
    const std::size_t n = mesh.hexes.size();
    std::vector<ExactCheckReport> parts(threads);
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t)
        workers.emplace_back([&, t] {
            const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
            CellMeshView slice = mesh;
            slice.hexes = mesh.hexes.subspan(lo, hi - lo);
            ExactCheckConfig config;
            config.max_cells = max_cells ? std::max<std::size_t>(1, max_cells / threads) : 0;
            parts[t] = check_bounds_exact(slice, bounds.subspan(lo, hi - lo), config);
            parts[t].worst_r_min_cell += lo;
        });
    for (auto& w : workers) w.join();
    ExactCheckReport total;
    double slack_sum = 0;
    for (const ExactCheckReport& p : parts) {
        total.cells_checked += p.cells_checked;
        total.violations += p.violations;
        total.r_min_violations += p.r_min_violations;
        total.theta_violations += p.theta_violations;
        total.axis_violations += p.axis_violations;
        total.theta_undecided += p.theta_undecided;
        total.axis_cells += p.axis_cells;
        total.inverted_cells += p.inverted_cells;
        slack_sum += p.mean_r_min_slack * double(p.cells_checked);
        if (p.worst_r_min_slack >= total.worst_r_min_slack) {
            total.worst_r_min_slack = p.worst_r_min_slack;
            total.worst_r_min_cell = p.worst_r_min_cell;
        }
        total.seconds = std::max(total.seconds, p.seconds);
    }
    total.mean_r_min_slack = total.cells_checked ? slack_sum / double(total.cells_checked) : 0;
    return total;
}

constexpr int kHistogramBins = 34;  // iterations 0..32, and one bin for "more"
constexpr int kOutcomes = 5;        // HexOutcome
constexpr int kTimingRuns = 3;      // the machine is shared
constexpr std::array<const char*, kOutcomes> kOutcomeNames = {"inside", "outside-box", "outside-converged",
                                                               "outside-early", "not-converged"};

struct NewtonStats {
    std::array<std::array<std::uint64_t, kHistogramBins>, kOutcomes> histogram{};  // [outcome][iterations]
    std::array<std::uint64_t, kOutcomes> calls{}, iterations{};
    std::uint64_t verdict_changes = 0;  // calls the full iterations decided otherwise (early exits only)
    double seconds = 0;
};

// Every candidate cell of the cylindrical grid leaf that holds each point, in `mode`; with
// `compare`, also the calls on which kFullIterations, having converged, gives another verdict.
template <class T>
NewtonStats newton_workload(const CellMeshView& mesh, const GridView& grid, std::span<const Vec3f> points,
                            HexMode mode, bool compare) {
    NewtonStats stats;
    const auto t = Clock::now();
    for (const Vec3f& p : points) {
        const std::uint32_t leaf = grid_find_leaf(grid, structure_coordinates(grid.header.space, p));
        if (leaf == kNoGridLeaf) continue;
        for (std::uint32_t r = grid.leaves[leaf].start; r < grid.leaves[leaf].end; ++r) {
            const Hex& hex = mesh.hexes[grid.refs[r]];
            std::array<Vec3<T>, 8> corners;
            for (int k = 0; k < 8; ++k) {
                const Vec3f& v = mesh.positions[hex[k]];
                corners[k] = {T(v.x), T(v.y), T(v.z)};
            }
            const Vec3<T> pt{T(p.x), T(p.y), T(p.z)};
            const HexLocation<T> loc = locate_in_hex(corners, pt, mode);
            const auto outcome = static_cast<std::size_t>(loc.outcome);
            ++stats.calls[outcome];
            stats.iterations[outcome] += static_cast<std::uint64_t>(loc.iterations);
            ++stats.histogram[outcome][static_cast<std::size_t>(std::min(loc.iterations, kHistogramBins - 1))];
            if (!compare) continue;
            const HexLocation<T> full = locate_in_hex(corners, pt, HexMode::kFullIterations);
            if (full.converged && full.inside != loc.inside) ++stats.verdict_changes;
        }
    }
    stats.seconds = seconds_since(t);
    return stats;
}

void print_newton(const char* what, const NewtonStats& s) {
    std::uint64_t calls = 0, iterations = 0;
    for (int o = 0; o < kOutcomes; ++o) calls += s.calls[o], iterations += s.iterations[o];
    std::printf("    Newton (%s): %llu predicate calls in %.2f s, %.3f iterations per call, %llu verdict changes\n", what,
                static_cast<unsigned long long>(calls), s.seconds, calls ? double(iterations) / double(calls) : 0.0,
                static_cast<unsigned long long>(s.verdict_changes));
    std::printf("      %-18s %10s %8s %14s\n", "outcome", "calls", "share", "iterations/call");
    for (int o = 0; o < kOutcomes; ++o)
        std::printf("      %-18s %10llu %7.3f%% %14.3f\n", kOutcomeNames[o], static_cast<unsigned long long>(s.calls[o]),
                    calls ? 100.0 * double(s.calls[o]) / double(calls) : 0.0,
                    s.calls[o] ? double(s.iterations[o]) / double(s.calls[o]) : 0.0);
    std::printf("      iterations");
    for (int o = 0; o < kOutcomes; ++o) std::printf(" %17s", kOutcomeNames[o]);
    std::printf("\n");
    for (int b = 0; b < kHistogramBins; ++b) {
        std::uint64_t row = 0;
        for (int o = 0; o < kOutcomes; ++o) row += s.histogram[o][b];
        if (!row) continue;
        std::printf("      %3d%s      ", b, b == kHistogramBins - 1 ? "+" : " ");
        for (int o = 0; o < kOutcomes; ++o) std::printf(" %17llu", static_cast<unsigned long long>(s.histogram[o][b]));
        std::printf("\n");
    }
}

// The workload in float and double, with the early exits (the default) and without them.
template <class T>
void newton_report(const char* precision, const CellMeshView& mesh, const GridView& grid, std::span<const Vec3f> points) {
    // Timed without the comparison, the two modes in turn, each the best of kTimingRuns runs.
    NewtonStats full, early;
    for (int run = 0; run < kTimingRuns; ++run) {
        const NewtonStats f = newton_workload<T>(mesh, grid, points, HexMode::kFullIterations, false);
        const NewtonStats e = newton_workload<T>(mesh, grid, points, HexMode::kBoxReject, false);
        if (run == 0 || f.seconds < full.seconds) full = f;
        if (run == 0 || e.seconds < early.seconds) early = e;
    }
    early.verdict_changes = newton_workload<T>(mesh, grid, points, HexMode::kBoxReject, true).verdict_changes;
    print_newton((std::string(precision) + ", full iterations").c_str(), full);
    print_newton((std::string(precision) + ", early exits").c_str(), early);
}

// Half inside random cells (random parametric coordinates mapped through the trilinear map),
// half uniform in the part's box, so both accepting and rejecting calls are counted.
std::vector<Vec3f> mixed_points(const bench::PreparedPart& part, std::size_t count) {
    const CellMeshView cells = part.mesh.view();
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const AabbD& box = part.box;
    std::vector<Vec3f> points(count);
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (i % 2 == 0) {
            const std::size_t c = std::min(cells.hexes.size() - 1, std::size_t(unit(rng) * double(cells.hexes.size())));
            const auto corners = stored_corners(cells, c);
            const double u = unit(rng), v = unit(rng), w = unit(rng);
            Vec3d p{};
            for (int k = 0; k < 8; ++k) {
                const double wk = (kHexCornerUvw[k][0] ? u : 1 - u) * (kHexCornerUvw[k][1] ? v : 1 - v) *
                                  (kHexCornerUvw[k][2] ? w : 1 - w);
                p += wk * corners[k];
            }
            points[i] = {float(p.x), float(p.y), float(p.z)};
        } else {
            points[i] = {float(box.lo.x + unit(rng) * (box.hi.x - box.lo.x)),
                         float(box.lo.y + unit(rng) * (box.hi.y - box.lo.y)),
                         float(box.lo.z + unit(rng) * (box.hi.z - box.lo.z))};
        }
    }
    return points;
}

void run_part(const Options& o, const bench::PreparedPart& part, double view_step, unsigned threads) {
    const CellMeshView cells = part.mesh.view();
    std::printf("\n%s: %zu cells; stored bounds in %.2f s (%.0f cells/s)\n", part.name.c_str(), cells.hexes.size(),
                part.bounds_seconds, double(cells.hexes.size()) / part.bounds_seconds);

    auto t = Clock::now();
    const ExactCheckReport exact = exact_check_parallel(cells, part.bounds, o.exact_cells, threads);
    std::printf("    CGAL exact check: %zu cells in %.1f s wall (%.1f us per cell per thread), %zu violations "
                "(r_min %zu, theta %zu, axis %zu), %zu theta undecided, %zu axis cells, %zu inverted\n",
                exact.cells_checked, seconds_since(t), 1e6 * exact.seconds * threads / double(exact.cells_checked),
                exact.violations, exact.r_min_violations, exact.theta_violations, exact.axis_violations,
                exact.theta_undecided, exact.axis_cells, exact.inverted_cells);
    std::printf("    r_min slack (exact - stored) / exact: worst %.3g (cell %zu), mean %.3g\n", exact.worst_r_min_slack,
                exact.worst_r_min_cell, exact.mean_r_min_slack);

    const TwoLevelGrid grid = build_two_level_grid(part.bounds, StructureSpace::kCylindrical);
    const std::vector<Vec3f> mixed = mixed_points(part, o.points);
    std::printf("    predicate workload: candidates of the cylindrical grid leaf of %zu points, half in random cells, "
                "half uniform in the box (one thread)\n", mixed.size());
    newton_report<float>("float", cells, grid.view(), mixed);
    newton_report<double>("double", cells, grid.view(), mixed);

    bench::ViewConfig view{.step = view_step};
    view.stride = bench::stride_for(part.box, view, o.points);
    const bench::ViewSamples samples = bench::make_view_samples(part.box, view);
    std::printf("    predicate workload: candidates of the cylindrical grid leaf of %zu view-ray samples (768x768 default "
                "view, stride %u, step %g; one thread)\n", samples.points.size(), view.stride, view.step);
    newton_report<float>("float", cells, grid.view(), samples.points);
}

int run(const Options& o) {
    const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    std::printf("machine: %s\nscale %g, %zu sample points, threads %u\n", bench::machine_info().line().c_str(), o.scale,
                o.points, threads);
    for (PumpPart part : o.parts) run_part(o, bench::prepare_part(part, o.scale, threads), bench::paper_step(part), threads);
    for (const std::string& path : o.meshes) {
        const bench::PreparedPart part = bench::prepare_mesh_file(path, threads);
        run_part(o, part, default_step_for(part.box), threads);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return bench::run_program(kGeometryBench, argc, argv, run); }
