// cylacc-bake: mesh in, .cylacc archive out (or, with --dry-run, statistics only).
#include <iostream>

#include "format/axis_frame.h"
#include "format/command_line.h"
#include "format/error.h"
#include "format/exit_status.h"
#include "format/progress.h"
#include "preprocess/bake/archive_baker.h"
#include "preprocess/bake/interrupt_cleanup.h"
#include "preprocess/cli/bake_config.h"
#include "preprocess/cli/mesh_input.h"
#include "preprocess/cli/mesh_statistics.h"
#include "preprocess/mesh/vtu_writer.h"
#include "preprocess/structures/structure_stats.h"

namespace cylacc {
namespace {

const ToolSpec kBake{
    .name = "cylacc-bake",
    .summary = "convert a hexahedral mesh into a .cylacc archive of cylindrical and Cartesian structures",
    .usage = "INPUT -o OUT.cylacc [options]",
    .description =
        "INPUT is a mesh file (.vtk legacy ASCII or BINARY, .vtu, .pvd time series) or the built-in\n"
        "synthetic centrifugal pump, synthetic:PART[:SCALE], PART one of diffuser, inlet, rotor and\n"
        "SCALE the fraction of the paper's cell counts (1 = 3.4M / 0.86M / 2.1M hexahedra). A scene\n"
        "file (--scene) may name INPUT and every option below; the command line overrides it.\n"
        "The archive holds only the structures, fields and frames asked for, and is written\n"
        "atomically: a failed or interrupted bake leaves an existing OUT as it was.\n"
        "\n"
        "Examples:\n"
        "  cylacc-bake synthetic:rotor:0.01 --dry-run          statistics of a small rotor\n"
        "  cylacc-bake pump.pvd --dry-run --json               the same as JSON, for scripts\n"
        "  cylacc-bake synthetic:inlet --export-mesh inlet.vtu  write the part for ParaView\n"
        "  cylacc-bake synthetic:rotor -o rotor.cylacc --structures cyl-bvh --fields pressure --frames 0\n"
        "  cylacc-bake --scene pump.json -o pump.cylacc --stats",
    .options =
        {
            {"-o", "FILE.cylacc", "Write the archive to FILE (same as --output)."},
            {"--output", "FILE.cylacc", "Write the archive to FILE."},
            {"--scene", "FILE.json", "Read INPUT and options from a scene file (schemas/scene.schema.json)."},
            {"--structures", "LIST", "Structures to build: cart-grid, cyl-grid, cart-bvh, cyl-bvh, comma-separated, or all.", "all"},
            {"--fields", "LIST", "Point fields to store, comma-separated, or all.", "all"},
            {"--frames", "LIST", "Frames to store, e.g. 0,5,10-19, or all.", "all"},
            {"--lambda1", "X", "Top-level grid density, cells per mesh cell (the paper's eq. 1 and 2).", "0.0625"},
            {"--lambda2", "X", "Second-level grid density per top cell.", "4"},
            {"--leaf-size", "N", "Cells per BVH leaf.", "1"},
            {"--boundary", "", "Store the boundary surface in the archive (a cold zstd section)."},
            {"--export-boundary", "FILE", "Also write the boundary surface as .ply or .obj."},
            {"--stats", "", "Print the paper's statistics per structure (Tables 2 and 3)."},
            {"--threads", "N", "Threads for bounds and structures; 0 = all.", "0"},
            {"--quiet", "", "Print nothing on success."},
            {"--dry-run", "", "Read the mesh and print its statistics; write nothing."},
            {"--json", "", "Print statistics (and, when baking, the bake report) as JSON on stdout instead of text."},
            {"--axis", "OX,OY,OZ,DX,DY,DZ",
             "Axis of the cylindrical frame: a point on it and its direction (any length).", "0,0,0,0,0,1"},
            {"--skip-non-hex", "", "Drop cells that are not hexahedra (and say how many) instead of failing."},
            {"--export-mesh", "FILE.vtu", "Also write the mesh as VTU (frame 0 of every field), e.g. for ParaView."},
        },
    .min_positionals = 0,
    .max_positionals = 1,
};

// The scene file first, then every option given on the command line over it.
BakeConfig make_config(const ParsedArgs& args) {
    BakeConfig config;
    if (args.has("--scene")) apply_scene_file(args.value("--scene"), config);
    if (!args.positionals().empty()) config.input = args.positionals()[0];
    if (args.has("--structures")) config.structures = parse_structure_list(args.value("--structures"), "--structures");
    if (args.has("--fields")) config.fields = parse_field_list(args.value("--fields"), "--fields");
    if (args.has("--frames")) config.frames = parse_frame_list(args.value("--frames"), "--frames");
    config.lambda1 = args.number("--lambda1", config.lambda1);
    config.lambda2 = args.number("--lambda2", config.lambda2);
    if (args.has("--leaf-size")) {
        const long long n = args.integer("--leaf-size", 1);
        if (n < 1 || n > 64) throw InputError("--leaf-size", "must be in [1, 64], got " + std::to_string(n));
        config.leaf_size = static_cast<unsigned>(n);
    }
    if (args.has("--axis")) config.axis = parse_axis_option(args.value("--axis"));
    if (args.has("--boundary")) config.boundary = true;
    check_bake_config(config, "command line");
    return config;
}

int bake(const ParsedArgs& args) {
    const std::optional<std::string> output =
        args.has("-o") ? args.optional_value("-o") : args.optional_value("--output");
    std::vector<std::filesystem::path> targets;
    if (output) targets.emplace_back(*output);
    if (args.has("--export-boundary")) targets.emplace_back(args.value("--export-boundary"));
    if (args.has("--export-mesh")) targets.emplace_back(args.value("--export-mesh"));
    // Before any thread exists, so that every thread inherits the blocked signals.
    install_interrupt_cleanup(targets);

    const BakeConfig config = make_config(args);
    if (!config.input) throw UsageError("no INPUT: give a mesh or synthetic:PART, or a scene file naming one");
    const InputSpec input = parse_input_spec(*config.input);
    if (!args.has("--dry-run") && !args.has("--export-mesh") && !output)
        throw UsageError("nothing to do: give -o OUT.cylacc to bake, --dry-run for statistics or --export-mesh FILE.vtu");
    const long long threads = args.integer("--threads", 0);
    if (threads < 0 || threads > 1024) throw InputError("--threads", "must be in [0, 1024], got " + std::to_string(threads));
    const bool quiet = args.has("--quiet");
    const bool json = args.has("--json");

    InputOptions options;
    options.skip_non_hex = args.has("--skip-non-hex");
    Progress load_progress("reading " + input.text, !quiet && Progress::stderr_is_terminal());
    options.progress = [&](double f) { load_progress.update(f); };
    const HexMesh mesh = load_input(input, options);
    load_progress.finish();

    if (args.has("--export-mesh")) {
        write_vtu(mesh, args.value("--export-mesh"), VtuWriteOptions{});
        if (!json && !quiet) std::cerr << "wrote " << args.value("--export-mesh") << "\n";
    }
    if (args.has("--dry-run")) {
        const MeshStatistics stats = compute_mesh_statistics(mesh, config.axis);
        if (json) std::cout << to_json(stats).dump(2) << "\n";
        else std::cout << to_text(stats);
        return kExitOk;
    }
    if (!output) return kExitOk;

    BakeOptions bake_options;
    bake_options.input_text = input.text;
    if (!input.synthetic) bake_options.input_path = input.path;
    bake_options.threads = static_cast<unsigned>(threads);
    bake_options.progress = !quiet;
    if (args.has("--export-boundary")) bake_options.export_boundary = args.value("--export-boundary");
    const BakeReport report = bake_archive(mesh, config, bake_options, *output);

    if (json) {
        std::cout << report.to_json().dump(2) << "\n";
    } else {
        if (!quiet) std::cout << report.to_text();
        if (args.has("--stats")) print_stats_table(std::cout, report.stats);
    }
    return kExitOk;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kBake, argc, argv, cylacc::bake); }
