// cylacc-bake: mesh in, .cylacc archive out (or, with --dry-run, statistics only).
#include <iostream>

#include "format/axis_frame.h"
#include "format/command_line.h"
#include "format/error.h"
#include "format/exit_status.h"
#include "format/progress.h"
#include "preprocess/cli/mesh_input.h"
#include "preprocess/cli/mesh_statistics.h"
#include "preprocess/mesh/vtu_writer.h"

namespace cylacc {
namespace {

const ToolSpec kBake{
    .name = "cylacc-bake",
    .summary = "convert a hexahedral mesh into a .cylacc archive of cylindrical and Cartesian structures",
    .usage = "INPUT [options]",
    .description =
        "INPUT is a mesh file (.vtk legacy ASCII or BINARY, .vtu, .pvd time series) or the built-in\n"
        "synthetic centrifugal pump, synthetic:PART[:SCALE], PART one of diffuser, inlet, rotor and\n"
        "SCALE the fraction of the paper's cell counts (1 = 3.4M / 0.86M / 2.1M hexahedra).\n"
        "\n"
        "Examples:\n"
        "  cylacc-bake synthetic:rotor:0.01 --dry-run          statistics of a small rotor\n"
        "  cylacc-bake pump.pvd --dry-run --json               the same as JSON, for scripts\n"
        "  cylacc-bake synthetic:inlet --export-mesh inlet.vtu  write the part for ParaView",
    .options =
        {
            {"--dry-run", "", "Read the mesh and print its statistics; write nothing."},
            {"--json", "", "Print statistics as JSON on stdout instead of text."},
            {"--axis", "OX,OY,OZ,DX,DY,DZ",
             "Axis of the cylindrical frame: a point on it and its direction (any length).", "0,0,0,0,0,1"},
            {"--skip-non-hex", "", "Drop cells that are not hexahedra (and say how many) instead of failing."},
            {"--export-mesh", "FILE.vtu", "Also write the mesh as VTU (frame 0 of every field), e.g. for ParaView."},
        },
    .min_positionals = 1,
    .max_positionals = 1,
};

int bake(const ParsedArgs& args) {
    const InputSpec input = parse_input_spec(args.positionals()[0]);
    const AxisFrame frame = args.has("--axis") ? parse_axis_option(args.value("--axis")) : AxisFrame{};
    if (!args.has("--dry-run") && !args.has("--export-mesh"))
        throw UsageError("nothing to do: give --dry-run for statistics or --export-mesh FILE.vtu");

    InputOptions options;
    options.skip_non_hex = args.has("--skip-non-hex");
    Progress load_progress("reading " + input.text);
    options.progress = [&](double f) { load_progress.update(f); };
    const HexMesh mesh = load_input(input, options);
    load_progress.finish();

    if (args.has("--export-mesh")) {
        write_vtu(mesh, args.value("--export-mesh"), VtuWriteOptions{});
        if (!args.has("--json")) std::cerr << "wrote " << args.value("--export-mesh") << "\n";
    }
    if (args.has("--dry-run")) {
        const MeshStatistics stats = compute_mesh_statistics(mesh, frame);
        if (args.has("--json")) std::cout << to_json(stats).dump(2) << "\n";
        else std::cout << to_text(stats);
    }
    return kExitOk;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kBake, argc, argv, cylacc::bake); }
