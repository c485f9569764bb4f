#include "preprocess/bake/bake_command.h"

#include <iostream>

#include "format/geometry/axis_frame.h"
#include "format/common/error.h"
#include "format/common/exit_status.h"
#include "format/common/progress.h"
#include "preprocess/bake/archive_baker.h"
#include "preprocess/cli/field_storage.h"
#include "preprocess/cli/mesh_statistics.h"
#include "preprocess/mesh/vtu_writer.h"
#include "preprocess/periodic/periodicity_check.h"
#include "preprocess/structures/structure_params.h"
#include "preprocess/structures/structure_stats.h"

namespace cylacc {
namespace {

const StructureParams kStructureDefaults;

// "OX,OY,OZ,DX,DY,DZ" as --axis reads it.
std::string axis_option_text(const AxisFrame& axis) {
    std::string text;
    for (double v : {axis.origin.x, axis.origin.y, axis.origin.z, axis.e3.x, axis.e3.y, axis.e3.z})
        text.append(text.empty() ? "" : ",").append(option_value_text(v));
    return text;
}

const ToolSpec kBake{
    .name = "cylacc-bake",
    .summary = "convert a hexahedral mesh into a .cylacc archive of cylindrical and Cartesian structures",
    .usage = "INPUT -o OUT.cylacc [options]",
    .description =
        "INPUT is a mesh file (.vtk legacy ASCII or BINARY, .vtu, .pvd time series, .vtkhdf VTK HDF5\n"
        "static or transient, .cgns structured or unstructured zones and time series; a quoted\n"
        "'rotor_*.cgns' reads one CGNS file per step, in the order of their numbers) or the built-in\n"
        "synthetic centrifugal pump, synthetic:PART[:SCALE], PART one of diffuser, inlet, rotor and\n"
        "SCALE the fraction of the paper's cell counts (1 = 3.4M / 0.86M / 2.1M hexahedra); or\n"
        "rotor-passage, diffuser-passage, one pitch of those (2π/7, 2π/12: one blade, cut mid-passage,\n"
        "1/7 and 1/12 of the cells at the same SCALE) that declares its rotational periodicity. A scene\n"
        "file (--scene) may name INPUT and every option below; the command line overrides it.\n"
        "The archive holds only the structures, fields and frames asked for, and is written\n"
        "atomically: a failed or interrupted bake leaves an existing OUT as it was.\n"
        "Point arrays of floats become point fields (a 3-component one its magnitude, NAME_magnitude,\n"
        "or with --point-vectors the vector NAME);\n"
        "cell arrays (CELL_DATA, <CellData>: finite-volume solver output) of 1, 3, 6 or 9 float\n"
        "components become cell fields, a vector or tensor stored once. The report lists the fields\n"
        "stored and every array skipped, with the reason (integer ids, other component counts).\n"
        "The periodicity CGNS zones declare (Periodic_t) is reported by the bake and --dry-run.\n"
        "A mesh that is one of N copies of a sector turned about the axis (one blade passage, a\n"
        "sector with periodic sides) bakes as that sector alone with --periodic N: the bake checks\n"
        "that its periodic boundaries match when turned by 360°/N, and the tools fold every sample\n"
        "into the sector, so the archive answers for the whole wheel at 1/N of its size.\n"
        "\n"
        "Examples:\n"
        "  cylacc-bake synthetic:rotor:0.01 --dry-run          statistics of a small rotor\n"
        "  cylacc-bake pump.pvd --dry-run --json               the same as JSON, for scripts\n"
        "  cylacc-bake rotor.cgns --dry-run                    a CGNS file's zones, fields and periodicity\n"
        "  cylacc-bake stage.vtkhdf -o stage.cylacc --skip-non-hex  a VTKHDF series, non-hexahedra dropped\n"
        "  cylacc-bake synthetic:inlet --export-mesh inlet.vtu  write the part for ParaView\n"
        "  cylacc-bake synthetic:rotor -o rotor.cylacc --structures cyl-bvh --fields pressure --frames 0\n"
        "  cylacc-bake --scene pump.json -o pump.cylacc --stats\n"
        "  cylacc-bake cavity.vtu -o cavity.cylacc                  foamToVTK cell data p and U\n"
        "  cylacc-bake mixer.vtu -o mixer.cylacc --periodic 4       a 90° sector standing for the whole mixer\n"
        "  cylacc-bake synthetic:rotor-passage -o passage.cylacc    one of 7 rotor passages (declared by the part)",
    .options =
        {
            option::text("--output", "FILE.cylacc", "Write the archive to FILE.").with_alias("-o"),
            option::text("--scene", "FILE.json", "Read INPUT and options from a scene file (schemas/scene.schema.json)."),
            option::choice_list("--structures", "LIST",
                                "Structures to build; auto: one grid and one BVH, in the space whose boxes hold "
                                "fewer points on average, measured on the mesh.",
                                choice_names(kAllStructures, structure_name))
                .with_words({"all", "auto"})
                .with_default("all"),
            option::text_list("--fields", "LIST",
                              "Fields to store, point or cell (a cell array named like a point array is NAME_cell).")
                .with_words({"all"})
                .with_default("all"),
            option::text("--frames", "LIST", "Frames to store, e.g. 0,5,10-19, or all.").with_default("all"),
            option::number("--lambda1", "X", "Top-level grid density, cells per mesh cell (the paper's eq. 1 and 2).",
                           NumberSign::positive)
                .with_default(kStructureDefaults.lambda1),
            option::number("--lambda2", "X", "Second-level grid density per top cell.", NumberSign::positive)
                .with_default(kStructureDefaults.lambda2),
            option::integer("--leaf-size", "N", "Cells per BVH leaf.", 1, StructureParams::kMaxBvhLeafSize).with_default(kStructureDefaults.bvh_leaf_size),
            option::flag("--boundary", "Store the boundary surface in the archive (a cold zstd section)."),
            option::flag("--no-neighbours",
                         "Leave out the cell_neighbours section (24 bytes per cell) that coherent location walks: "
                         "renders and batch location then ask the structure for every sample."),
            option::text("--periodic", "N|auto|none",
                         "The mesh is one of N copies of a sector turned by 360°/N about the axis: checked "
                         "against the mesh (refused when its periodic boundaries do not match), stored once, "
                         "folded at every sample. auto: as the input declares (a synthetic passage, a CGNS zone "
                         "periodic onto itself); none: never fold.")
                .with_default("auto"),
            option::number("--periodic-tolerance", "METRES",
                           "Largest vertex mismatch between the periodic boundaries; 0: 1e-6 of the largest radius.",
                           NumberSign::non_negative)
                .with_default(0.0),
            option::text("--positions", "auto|float32|two-float",
                         "How positions are stored. float32: 12 bytes per vertex, cells located in float "
                         "arithmetic. two-float: each position also keeps its float32 residual (24 bytes per "
                         "vertex, 48 significant bits) and every cell is located in double arithmetic, for wall "
                         "cells finer than float32's spacing (7.5e-9 m at 0.1 m from the axis) or of aspect "
                         "ratio beyond 4096. auto: two-float where the mesh has such cells, and only those cells "
                         "and their neighbours located in double, the others in float; float32 otherwise; a "
                         "periodic sector is stored float32.")
                .with_default("auto"),
            option::text("--export-boundary", "FILE", "Also write the boundary surface as .ply or .obj."),
            option::flag("--stats", "Print the paper's statistics per structure (Tables 2 and 3)."),
            option::threads("Threads for bounds and structures; 0 = all.", kStructureDefaults.threads),
            option::flag("--quiet", "Print nothing on success."),
            option::flag("--dry-run", "Read the mesh and print its statistics; write nothing."),
            option::flag("--json", "Print statistics (and, when baking, the bake report) as JSON on stdout instead of text."),
            option::text("--axis", "OX,OY,OZ,DX,DY,DZ", "Axis of the cylindrical frame: a point on it and its direction (any length).")
                .with_default(axis_option_text(AxisFrame{})),
            option::flag("--strict",
                         "Fail (exit 1, nothing written) if storing positions as float32 collapses or folds a "
                         "cell that is valid in the input (cells thinner than float32's spacing, e.g. wall cells "
                         "of 1e-9 m at 0.1 m from the axis, with --positions float32 or in a periodic sector); "
                         "without it the bake warns and stores them."),
            option::flag("--skip-non-hex", "Drop cells that are not hexahedra (and say how many) instead of failing."),
            option::flag("--point-vectors",
                         "Keep 3-component point arrays as vectors (NAME, stored once; render NAME:x, NAME:radial, "
                         "...) instead of their magnitude NAME_magnitude."),
            option::text("--export-mesh", "FILE.vtu", "Also write the mesh as VTU (frame 0 of every field), e.g. for ParaView."),
        },
    .min_positionals = 0,
    .max_positionals = 1,
};

}  // namespace

const ToolSpec& bake_tool_spec() { return kBake; }

BakeConfig make_bake_config(const ParsedArgs& args) {
    BakeConfig config;
    if (args.has("--scene")) apply_scene_file(args.text("--scene"), config);
    if (!args.positionals().empty()) config.input = args.positionals()[0];
    if (args.has("--structures")) apply_structure_list(args.text("--structures"), "--structures", config);
    if (args.has("--fields")) config.fields = parse_field_list(args.text("--fields"), "--fields");
    if (args.has("--frames")) config.frames = parse_frame_list(args.text("--frames"), "--frames");
    if (args.has("--lambda1")) config.structure_params.lambda1 = args.number("--lambda1");
    if (args.has("--lambda2")) config.structure_params.lambda2 = args.number("--lambda2");
    if (args.has("--leaf-size")) config.structure_params.bvh_leaf_size = args.integer<std::uint32_t>("--leaf-size");
    if (args.has("--axis")) config.axis = parse_axis_option(args.text("--axis"));
    if (args.has("--boundary")) config.boundary = true;
    if (args.has("--no-neighbours")) config.neighbours = false;
    if (args.has("--periodic")) config.periodic = parse_periodic(args.text("--periodic"), "--periodic");
    if (args.has("--periodic-tolerance")) config.periodic_tolerance = args.number("--periodic-tolerance");
    if (args.has("--positions")) config.positions = parse_position_storage(args.text("--positions"), "--positions");
    check_bake_config(config, "command line");
    return config;
}

std::vector<std::filesystem::path> bake_targets(const ParsedArgs& args) {
    std::vector<std::filesystem::path> targets;
    for (const char* option : {"--output", "--export-boundary", "--export-mesh"})
        if (args.has(option)) targets.emplace_back(args.text(option));
    return targets;
}

int run_bake(const ParsedArgs& args, std::ostream& out) {
    const std::optional<std::string> output = args.optional_value("--output");
    const BakeConfig config = make_bake_config(args);
    if (!config.input) throw UsageError("no INPUT: give a mesh or synthetic:PART, or a scene file naming one");
    const InputSpec input = parse_input_spec(*config.input);
    if (!args.has("--dry-run") && !args.has("--export-mesh") && !output)
        throw UsageError("nothing to do: give -o OUT.cylacc to bake, --dry-run for statistics or --export-mesh FILE.vtu");
    const bool quiet = args.has("--quiet");

    InputOptions options;
    options.skip_non_hex = args.has("--skip-non-hex");
    options.point_vectors = args.has("--point-vectors");
    Progress load_progress("reading " + input.text, !quiet && Progress::stderr_is_terminal());
    options.progress = [&](double f) { load_progress.update(f); };
    const HexMesh mesh = load_input(input, options);
    load_progress.finish();
    return run_bake(mesh, input.text, input.synthetic ? std::nullopt : std::optional(input.path), config, args, out);
}

int run_bake(const HexMesh& mesh, const std::string& input_text, const std::optional<std::filesystem::path>& input_path,
             const BakeConfig& config, const ParsedArgs& args, std::ostream& out) {
    const std::optional<std::string> output = args.optional_value("--output");
    const unsigned threads = args.integer<unsigned>("--threads");
    const bool quiet = args.has("--quiet");
    const bool json = args.has("--json");
    // A field of a component count the archive does not hold is read but not stored: the bake names it.
    const FieldStoragePlan storage = plan_field_storage(mesh, config.fields);

    if (args.has("--export-mesh")) {
        if (storage.unstored.empty()) {
            write_vtu(mesh, args.text("--export-mesh"), VtuWriteOptions{});
        } else {  // the fields the archive would not hold are left out of the VTU too
            HexMesh exported;
            exported.name = mesh.name;
            exported.vertices = mesh.vertices;
            exported.hexes = mesh.hexes;
            exported.frame_times = mesh.frame_times;
            for (const Field& f : mesh.fields)
                if (unstorable_reason(f).empty()) exported.fields.push_back(f);
            write_vtu(exported, args.text("--export-mesh"), VtuWriteOptions{});
        }
        if (!json && !quiet) std::cerr << "wrote " << args.text("--export-mesh") << "\n";
    }
    if (args.has("--dry-run")) {
        const MeshStatistics stats = compute_mesh_statistics(mesh, config.axis);
        // The periodicity a bake would fold by, checked as the bake checks it.
        const auto periodic = requested_periodicity(mesh, config.axis, config.periodic, config.periodic_tolerance);
        if (json) {
            nlohmann::json j = to_json(stats);
            j["periodic"] = periodic ? periodic->check.to_json() : nlohmann::json(nullptr);
            out << j.dump(2) << "\n";
        } else {
            out << to_text(stats);
            if (periodic)
                out << "periodic       "
                    << (periodic->check.ok() ? periodic->check.summary() : "refused: " + periodic->check.problem) << "\n";
        }
        if (periodic && !periodic->check.ok()) throw InputError(input_text, periodic->refusal());
        return kExitOk;
    }
    if (!output) return kExitOk;

    BakeOptions bake_options;
    bake_options.input_text = input_text;
    bake_options.input_path = input_path;
    bake_options.threads = threads;
    bake_options.progress = !quiet;
    bake_options.strict = args.has("--strict");
    if (args.has("--export-boundary")) bake_options.export_boundary = args.text("--export-boundary");
    BakeConfig stored = config;
    stored.fields = storage.fields;
    const BakeReport report = bake_archive(mesh, stored, bake_options, *output);

    if (json) {
        nlohmann::json j = report.to_json();
        j["unstored_fields"] = unstored_fields_json(storage.unstored);
        j["periodicity"] = periodicity_json(mesh.periodicity);
        out << j.dump(2) << "\n";
    } else {
        if (!quiet) out << report.to_text() << unstored_fields_text(storage.unstored) << periodicity_text(mesh.periodicity);
        if (args.has("--stats")) print_stats_table(out, report.stats);
    }
    return kExitOk;
}

}  // namespace cylacc
