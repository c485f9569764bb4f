// Builds the four acceleration structures for the synthetic pump's parts and reports, per
// part and structure, wall time, peak memory, cells per second and the paper's rows
// (Tables 2 and 3), beside Embree's own BVH builder (rtcBuildBVH, binary, binned SAH) on the
// same cell AABBs in the same run. Optionally locates random points inside cells through each
// structure and reports the paper's work counters per sample.
//
//   structures_build_bench [--scale S] [--parts diffuser,inlet,rotor] [--threads N]
//                          [--queries N] [--json FILE]
#include <embree3/rtcore.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_options.h"
#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/structures/structure_builder.h"
#include "preprocess/structures/structure_stats.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace {

using namespace cylacc;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

// Peak resident memory since the last reset_peak_memory(), in MiB (Linux: VmHWM, reset through
// clear_refs; elsewhere the process peak from getrusage).
void reset_peak_memory() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
}
double peak_memory_mib() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;
}
// The largest peak seen by any measurement, since resetting VmHWM resets ru_maxrss too.
double g_run_peak_mib = 0.0;
double process_peak_mib() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return std::max(g_run_peak_mib, static_cast<double>(ru.ru_maxrss) / 1024.0);
}

// ---- Embree's builder as the baseline: a plain binary tree in its thread-local allocator.
struct EmbreeNode {
    bool leaf = false;
    RTCBounds bounds[2];
    EmbreeNode* child[2] = {nullptr, nullptr};
    unsigned prim = 0;
};
void* embree_create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
    return new (rtcThreadLocalAlloc(alloc, sizeof(EmbreeNode), 16)) EmbreeNode;
}
void embree_set_children(void* node, void** children, unsigned int count, void*) {
    for (unsigned i = 0; i < count && i < 2; ++i) static_cast<EmbreeNode*>(node)->child[i] = static_cast<EmbreeNode*>(children[i]);
}
void embree_set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
    for (unsigned i = 0; i < count && i < 2; ++i) static_cast<EmbreeNode*>(node)->bounds[i] = *bounds[i];
}
void* embree_create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t, void*) {
    auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(EmbreeNode), 16)) EmbreeNode;
    n->leaf = true;
    n->prim = prims[0].primID;
    return n;
}

double embree_build_seconds(RTCDevice device, const std::vector<CellBounds<float>>& bounds) {
    std::vector<RTCBuildPrimitive> prims(bounds.size());
    for (std::size_t i = 0; i < bounds.size(); ++i) {
        const AabbF& b = bounds[i].box;
        prims[i] = {b.lo.x, b.lo.y, b.lo.z, 0, b.hi.x, b.hi.y, b.hi.z, static_cast<unsigned>(i)};
    }
    const auto start = Clock::now();  // Embree may reorder the array, so time from a fresh copy
    RTCBVH bvh = rtcNewBVH(device);
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;
    args.maxBranchingFactor = 2;
    args.maxDepth = 48;
    args.minLeafSize = 1;
    args.maxLeafSize = 1;
    args.bvh = bvh;
    args.primitives = prims.data();
    args.primitiveCount = prims.size();
    args.primitiveArrayCapacity = prims.size();
    args.createNode = embree_create_node;
    args.setNodeChildren = embree_set_children;
    args.setNodeBounds = embree_set_bounds;
    args.createLeaf = embree_create_leaf;
    void* root = rtcBuildBVH(&args);
    const double t = seconds_since(start);
    if (root == nullptr) std::fprintf(stderr, "rtcBuildBVH failed: %d\n", static_cast<int>(rtcGetDeviceError(device)));
    rtcReleaseBVH(bvh);
    return t;
}

// Points strictly inside random cells (trilinear map of random parameters).
std::vector<Vec3f> inside_points(const CellMesh& mesh, std::size_t n) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::size_t> cell(0, mesh.hexes.size() - 1);
    std::uniform_real_distribution<double> unit(0.02, 0.98);
    std::vector<Vec3f> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Hex& h = mesh.hexes[cell(rng)];
        const double u = unit(rng), v = unit(rng), w = unit(rng);
        const double wt[8] = {(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), u * v * (1 - w), (1 - u) * v * (1 - w),
                              (1 - u) * (1 - v) * w,       u * (1 - v) * w,       u * v * w,       (1 - u) * v * w};
        double p[3] = {0, 0, 0};
        for (int k = 0; k < 8; ++k) {
            const Vec3f c = mesh.positions[h[static_cast<std::size_t>(k)]];
            p[0] += wt[k] * c.x;
            p[1] += wt[k] * c.y;
            p[2] += wt[k] * c.z;
        }
        out.push_back({static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
    }
    return out;
}

struct Options : bench::PumpRun {
    std::size_t queries = 0;
    std::string json_path;

    Options() = default;
    explicit Options(const ParsedArgs& args)
        : PumpRun(args), queries(args.integer<std::size_t>("--queries")), json_path(args.value("--json")) {}
};

const Options kDefaults;

const ToolSpec kStructuresBuildBench = bench::pump_program(
    "structures_build_bench", "build the four structures for the synthetic pump beside Embree's BVH builder",
    {
        option::integer("--queries", "N", "Points inside cells to locate through each structure; 0 = none.", 0)
            .with_default(kDefaults.queries),
        option::text("--json", "FILE", "Also write the results as JSON."),
    });

int run(const Options& opt) {
    const unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
    std::printf("machine: %s, %u hardware threads; building on %u threads\n", cpu_model().c_str(),
                std::thread::hardware_concurrency(), threads);
    std::printf("input: synthetic pump, scale %g; Embree %d.%d.%d rtcBuildBVH (binary, medium quality, leaf size 1)\n\n",
                opt.scale, RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
    const std::string config = "threads=" + std::to_string(threads);
    RTCDevice device = rtcNewDevice(config.c_str());
    nlohmann::json report = nlohmann::json::array();
    const auto run_start = Clock::now();
    double total_build = 0.0;

    for (PumpPart part : opt.parts) {
        const std::string name(pump_part_name(part));
        auto t = Clock::now();
        const HexMesh hm = make_pump_part(part, {.scale = opt.scale, .frame_count = 1, .threads = threads, .fields = false});
        const CellMesh mesh = make_cell_mesh(hm, AxisFrame{});
        const double t_mesh = seconds_since(t);
        t = Clock::now();
        const std::vector<CellBounds<float>> bounds = compute_stored_bounds(mesh.view(), threads);
        const double t_bounds = seconds_since(t);
        const double n = static_cast<double>(mesh.hexes.size());
        std::printf("== %s: %zu cells, %zu vertices (mesh %.2f s, bounds %.2f s)\n", name.c_str(), mesh.hexes.size(),
                    mesh.positions.size(), t_mesh, t_bounds);

        const double embree_s = embree_build_seconds(device, bounds);
        std::vector<StructureStats> stats;
        std::vector<double> peaks;
        std::vector<Vec3f> points;
        if (opt.queries) points = inside_points(mesh, opt.queries);
        std::vector<LocateCounters> work;
        std::vector<double> locate_s;
        const CellMeshView mv = mesh.view();
        for (StructureKind kind : kAllStructures) {
            reset_peak_memory();
            const double before = peak_memory_mib();
            const BuiltStructure s = build_structure(kind, bounds, {.threads = threads});
            const double peak = peak_memory_mib();
            g_run_peak_mib = std::max(g_run_peak_mib, peak);
            peaks.push_back(peak - before);
            stats.push_back(s.stats(mv, bounds));
            total_build += stats.back().build_seconds;
            if (!points.empty()) {
                std::vector<std::uint32_t> out(points.size());
                LocateCounters c;
                const auto q = Clock::now();
                s.locate_batch(mv, points, out, c, threads);
                locate_s.push_back(seconds_since(q));
                work.push_back(c);
            }
        }
        const double hex_area = hex_surface_area(mv);
        for (StructureStats& s : stats) s.hex_area = hex_area;

        print_stats_table(std::cout, stats);
        std::printf("%-28s", "build peak above start MiB");
        for (double p : peaks) std::printf(" %20.1f", p);
        std::printf("\n%-28s", "cells per second (M)");
        for (const StructureStats& s : stats) std::printf(" %20.2f", n / s.build_seconds / 1e6);
        std::printf("\n%-28s", "build time / Embree");
        for (const StructureStats& s : stats) std::printf(" %20.2f", s.build_seconds / embree_s);
        std::printf("\n%-28s %20.3f s (%.2f M cells/s)\n", "Embree rtcBuildBVH", embree_s, n / embree_s / 1e6);
        if (!points.empty()) {
            std::printf("%-28s", "cells tested per sample");
            for (const LocateCounters& c : work) std::printf(" %20.2f", double(c.cells_tested) / double(c.queries));
            std::printf("\n%-28s", "nodes visited per sample");
            for (const LocateCounters& c : work)
                std::printf(" %20.2f", double(c.internal_nodes_visited + c.leaf_nodes_visited) / double(c.queries));
            std::printf("\n%-28s", "found / queries");
            for (const LocateCounters& c : work) std::printf(" %20.4f", double(c.found) / double(c.queries));
            std::printf("\n%-28s", "locate us per sample");
            for (std::size_t i = 0; i < work.size(); ++i) std::printf(" %20.3f", locate_s[i] * 1e6 / double(work[i].queries));
            std::printf("\n");
        }
        std::printf("\n");
        nlohmann::json part_json = {{"part", name}, {"cells", mesh.hexes.size()}, {"embree_seconds", embree_s}};
        for (std::size_t i = 0; i < stats.size(); ++i) {
            nlohmann::json s = stats[i].to_json();
            s["build_peak_mib"] = peaks[i];
            s["embree_ratio"] = stats[i].build_seconds / embree_s;
            part_json["structures"].push_back(s);
        }
        report.push_back(part_json);
    }
    std::printf("all structures built in %.1f s of %.1f s wall; process peak memory %.0f MiB\n", total_build,
                seconds_since(run_start), process_peak_mib());
    rtcReleaseDevice(device);
    if (!opt.json_path.empty()) std::ofstream(opt.json_path) << report.dump(2) << '\n';
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return bench::run_program(kStructuresBuildBench, argc, argv, run); }
