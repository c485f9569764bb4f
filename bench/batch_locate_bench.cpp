// batch_locate_bench: the C++ batch locate (format/geometry/locate.h's locate_batch) of the points
// of a .npy or .csv file through one structure of an archive, timed alone, best of --repeats: the
// baseline that bench/python_locate_bench.py measures cylacc's Python locate against.
#include <iostream>

#include "bench_support.h"
#include "format/common/command_line.h"
#include "format/common/exit_status.h"
#include "runtime/probe/point_probe.h"
#include "runtime/probe/point_table.h"

namespace cylacc {
namespace {

// Its options are those of cylacc-probe's location, less the fields.
const ToolSpec kBench{
    .name = "batch_locate_bench", .summary = "time the C++ batch locate of a file of points in an archive",
    .usage = "ARCHIVE POINTS [options]",
    .description = "Prints one JSON object: the machine, the structure, the points found and the best seconds.",
    .options =
        {
            option::choice("--structure", "The structure to locate through.", choice_names(kAllStructures, structure_name))
                .with_default_text("the best stored"),
            option::integer("--repeats", "N", "Timed runs; the best is reported.", 1, 1000).with_default(3),
            option::flag("--no-coherence", "Ask the structure for every point."),
            option::flag("--uvw", "Also keep each point's parametric coordinates, as Python's locate returns them."),
            option::threads("Threads; 0 = all.", 0),
        },
    .min_positionals = 2,
    .max_positionals = 2,
};

int run(const ParsedArgs& args) {
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    // Converted into the axis frame before the clock starts: the baseline is the location alone.
    const std::vector<Vec3d> world = read_points(args.positionals()[1]);
    const AxisFramePoints view(archive, world);
    std::vector<SplitPoint> points(view.size());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = view[i];
    std::optional<StructureKind> requested;
    if (args.has("--structure")) requested = named_value(args.text("--structure"), kAllStructures, structure_name);
    const StructureKind kind = choose_structure(archive, requested);
    const std::span<const std::uint32_t> neighbours =
        args.has("--no-coherence") ? std::span<const std::uint32_t>{} : archive.cell_neighbours();
    const unsigned threads = args.integer<unsigned>("--threads");
    std::vector<std::uint32_t> cells(points.size());
    std::vector<Vec3f> uvw(args.has("--uvw") ? points.size() : 0);
    double best = 1e300;
    LocateCounters counters;
    for (int r = 0; r < args.integer<int>("--repeats"); ++r) {
        counters = {};
        const auto start = bench::Clock::now();
        if (const std::optional<GridView> grid = archive.grid(kind))
            locate_batch(*grid, archive.mesh(), points, cells, counters, threads, neighbours, uvw);
        else
            locate_batch(*archive.bvh(kind), archive.mesh(), points, cells, counters, threads, neighbours, uvw);
        best = std::min(best, bench::seconds_since(start));
    }
    std::cout << nlohmann::json{{"machine", bench::machine_info().to_json()},
                                {"structure", structure_name(kind)},
                                {"points", points.size()},
                                {"found", counters.found},
                                {"best_seconds", best}}
                     .dump()
              << "\n";
    return kExitOk;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kBench, argc, argv, cylacc::run); }
