// cylacc-probe: locates points in a .cylacc archive and writes the values of its fields there.
#include <iostream>
#include <limits>
#include <stdexcept>

#include "format/common/command_line.h"
#include "format/common/error.h"
#include "format/common/exit_status.h"
#include "format/archive/scene_archive.h"
#include "runtime/probe/point_probe.h"
#include "runtime/probe/point_table.h"

namespace cylacc {
namespace {

// The tool's defaults are LocateRequest's: the best structure, coherent location, all threads.
const LocateRequest kDefaults;
const ToolSpec kProbe{
    .name = "cylacc-probe", .summary = "locate points in a .cylacc archive and write field values there to CSV or .npy",
    .usage = "ARCHIVE POINTS -o OUT [options]",
    .description =
        "POINTS is a .csv of rows x,y,z (a header line is allowed) or a .npy array of shape (N, 3),\n"
        "in world coordinates. Each point is located through one of the archive's acceleration\n"
        "structures on the CPU (walking from the previous point's cell across the stored cell\n"
        "neighbours first, so lines and planes of points cost little) and every chosen field frame is\n"
        "interpolated there. OUT (.csv or .npy, written atomically) has one row per point: x, y, z,\n"
        "cell (-1 where no cell contains the point), found (1 or 0) and one column per field frame,\n"
        "NaN outside the mesh. The Python module's probe() gives the same values bit for bit.\n"
        "A periodic archive (baked with --periodic N) answers for the whole wheel: a point in copy k\n"
        "of stored cell c gets cell k·M + c (M the stored cells), its id in the wheel replicated copy\n"
        "after copy, and vector components turned with the copy.\n"
        "\n"
        "Examples:\n"
        "  cylacc-probe rotor.cylacc line.csv -o line_values.csv --fields pressure\n"
        "  cylacc-probe rotor.cylacc seeds.npy -o seeds.npy --fields pressure,velocity --frames 0,10\n"
        "  cylacc-probe cavity.cylacc line.csv -o u.csv --fields p,U:x,U:tangential --interpolation constant",
    .options =
        {
            // What goes into the table, the table, then how the points are located.
            option::text_list("--fields", "LIST",
                              "Fields to probe, each NAME or NAME:PART of a vector (magnitude, x, y, z, radial, "
                              "tangential, axial) or tensor (xx ... zz).").with_words({"all"}).with_default("all"),
            option::text_list("--frames", "LIST", "Frames to probe, e.g. 0,10,20, or all.")
                .with_words({"all"})
                .with_default_text("each field's first stored frame"),
            option::text("--output", "OUT", "The table to write: .csv or .npy.").with_alias("-o"),
            option::choice("--structure", "The acceleration structure points are located through.",
                           choice_names(kAllStructures, structure_name))
                .with_default_text("the best stored (cyl-bvh first)"),
            option::choice("--interpolation",
                           "Trilinear, or the paper's inverse distance weighting, of point fields and of cell fields "
                           "averaged to the vertices; constant: a cell field's value in the found cell.",
                           choice_names(kInterpolations, interpolation_name))
                .with_default(interpolation_name(Interpolation::kTrilinear)),
            option::flag("--no-coherence",
                         "Ask the structure for every point instead of walking from the previous point's cell."),
            option::threads("Threads; 0 = all.", kDefaults.threads),
            option::flag("--quiet", "Print nothing on success."),
        },
    .min_positionals = 2,
    .max_positionals = 2,
};

std::uint32_t parse_frame(const std::string& text) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || v > std::numeric_limits<std::uint32_t>::max())
        throw InputError("--frames", "expected frame numbers or all, got '" + text + "'");
    return static_cast<std::uint32_t>(v);
}

// The archive's entry for the field spec `name` ("p", "U:radial"); one that names no field, or a
// part its field lacks, is refused listing what the archive holds.
const FieldNameEntry& field_entry(const SceneArchive& archive, const std::string& name) {
    return archive.field(resolve_field_spec(archive, name, "--fields").name);
}

// The (field, frame) pairs the options name, in the order given: each field at each frame.
std::vector<ProbeField> chosen_fields(const SceneArchive& archive, const ParsedArgs& args) {
    std::vector<std::string> names;
    if (args.text("--fields") == "all")
        for (const FieldNameEntry& f : archive.fields()) names.push_back(f.name);
    else
        names = args.list("--fields");
    std::vector<ProbeField> fields;
    for (const std::string& name : names) {
        const FieldNameEntry& entry = field_entry(archive, name);
        if (!args.has("--frames")) {
            if (!entry.frames.empty()) fields.push_back({name, entry.frames.front().id});
        } else if (args.text("--frames") == "all") {
            for (const FieldFrame& frame : entry.frames) fields.push_back({name, frame.id});
        } else {
            for (const std::string& frame : args.list("--frames")) fields.push_back({name, parse_frame(frame)});
        }
    }
    return fields;
}

int probe(const ParsedArgs& args) {
    if (!args.has("-o")) throw UsageError("missing -o OUT (.csv or .npy)");
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    const std::string points_path = args.positionals()[1];
    const std::vector<Vec3d> world = read_points(points_path);
    const std::vector<ProbeField> fields = chosen_fields(archive, args);

    LocateRequest request;
    if (args.has("--structure")) request.structure = named_value(args.text("--structure"), kAllStructures, structure_name);
    request.coherent = !args.has("--no-coherence");
    request.threads = args.integer<unsigned>("--threads");
    const Interpolation interpolation =
        named_value(args.text("--interpolation"), kInterpolations, interpolation_name);

    const AxisFramePoints points(archive, world);
    PointLocations located = locate_points(archive, points, request);
    const std::vector<double> values = probe_values(archive, points, located, fields, interpolation, request.threads);
    name_wheel_cells(archive, located, request.threads);
    write_probe_table({world, located.cells, probe_column_names(fields), values}, args.text("-o"));
    if (!args.has("--quiet"))
        std::cout << located.counters.found << " of " << world.size() << " points found through "
                  << structure_name(located.structure) << ", " << fields.size() << " field frames, wrote "
                  << args.text("-o") << "\n";
    return kExitOk;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kProbe, argc, argv, cylacc::probe); }
