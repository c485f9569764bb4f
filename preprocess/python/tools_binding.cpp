// cylacc._core's tools: bake (of a mesh file or of arrays), validate and render. Bake and render
// take their options as the tools' command-line words (the Python package turns keyword
// arguments into them) and parse them with the tools' own tables (preprocess/bake/bake_command.h,
// runtime/render/render_command.h), so both accept what the tools accept, with the same messages.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "binding.h"
#include "format/common/error.h"
#include "preprocess/bake/bake_command.h"
#include "preprocess/validate/archive_validator.h"
#include "runtime/render/render_command.h"

namespace cylacc::python {
namespace {

// Runs a bake with `args` (cylacc-bake's words, --json among them) and returns what it printed.
std::string bake(const std::vector<std::string>& args) {
    const ParsedArgs parsed = parse_command_line(bake_tool_spec(), args);
    std::ostringstream out;
    nb::gil_scoped_release unlocked;
    run_bake(parsed, out);
    return out.str();
}

using Vertices = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using Cells = nb::ndarray<const std::int64_t, nb::shape<-1, 8>, nb::c_contig, nb::device::cpu>;
using Values = nb::ndarray<const float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

// A mesh from arrays: world positions, VTK_HEXAHEDRON connectivity and one frame per field.
HexMesh mesh_from_arrays(const std::string& name, const Vertices& vertices, const Cells& cells,
                         const std::vector<std::string>& field_names, const std::vector<Values>& field_values) {
    if (field_names.size() != field_values.size())
        throw InputError(name, "got " + std::to_string(field_names.size()) + " field names and " +
                                   std::to_string(field_values.size()) + " value arrays");
    HexMesh mesh;
    mesh.name = name;
    const std::size_t n = vertices.shape(0);
    mesh.vertices.resize(n);
    for (std::size_t i = 0; i < n; ++i) mesh.vertices[i] = {vertices(i, 0), vertices(i, 1), vertices(i, 2)};
    mesh.hexes.resize(cells.shape(0));
    for (std::size_t c = 0; c < cells.shape(0); ++c)
        for (std::size_t k = 0; k < 8; ++k) {
            const std::int64_t v = cells(c, k);
            if (v < 0 || std::uint64_t(v) >= n)
                throw InputError(name, "cell " + std::to_string(c) + " names vertex " + std::to_string(v) + " of " +
                                           std::to_string(n));
            mesh.hexes[c][k] = static_cast<std::uint32_t>(v);
        }
    mesh.input_cell_types[kVtkHexahedron] = mesh.hexes.size();
    for (std::size_t f = 0; f < field_names.size(); ++f) {
        if (field_values[f].shape(0) != n)
            throw InputError(name, "field '" + field_names[f] + "' has " + std::to_string(field_values[f].shape(0)) +
                                       " values for " + std::to_string(n) + " points");
        std::vector<float> values(field_values[f].data(), field_values[f].data() + n);
        mesh.fields.push_back({field_names[f], 1, [values = std::move(values)](std::size_t, std::span<float> out) {
                                   std::memcpy(out.data(), values.data(), values.size() * sizeof(float));
                               }});
    }
    check_mesh(mesh, name);
    return mesh;
}

std::string bake_arrays(const std::string& name, const Vertices& vertices, const Cells& cells,
                        const std::vector<std::string>& field_names, const std::vector<Values>& field_values,
                        const std::vector<std::string>& args) {
    const ParsedArgs parsed = parse_command_line(bake_tool_spec(), args);
    const BakeConfig config = make_bake_config(parsed);
    HexMesh mesh = mesh_from_arrays(name, vertices, cells, field_names, field_values);
    std::ostringstream out;
    nb::gil_scoped_release unlocked;
    run_bake(mesh, name, std::nullopt, config, parsed, out);
    return out.str();
}

std::string validate(const std::filesystem::path& path, bool exact, std::size_t oracle,
                     const std::optional<std::string>& structure, std::uint64_t seed, unsigned threads) {
    ValidateConfig config;
    config.exact = exact;
    config.oracle_points = oracle;
    if (structure) {
        config.structure = parse_structure_name(*structure);
        if (!config.structure)
            throw InputError("structure", "expected one of " + structure_names("or") + ", got '" + *structure + "'");
    }
    config.seed = seed;
    config.threads = threads;
    nb::gil_scoped_release unlocked;
    return validate_scene_archive(path, config).to_json().dump();
}

// cylacc-render's options that write files or sweep: the tool's, not a render to an array's.
constexpr const char* kToolOnlyRenderOptions[] = {"--output", "--png", "--json", "--stats", "--sweep", "--steps",
                                                  "--structures", "--interpolations", "--reference-step", "--out-dir"};

nb::tuple render(ArchiveHandle& archive, const std::vector<std::string>& args) {
    const ParsedArgs parsed = parse_command_line(render_tool_spec(), args);
    for (const char* option : kToolOnlyRenderOptions)
        if (parsed.has(option))
            throw UsageError(std::string(option) + " is cylacc-render's; render() returns the image and its statistics");
    const RenderRequest request = make_render_request(parsed);
    RenderOutcome outcome;
    {
        nb::gil_scoped_release unlocked;
        outcome = render_archive(archive.scene, request);
    }
    const Image& image = outcome.result.image;
    std::vector<float> rgba(image.pixel_count() * 4);
    if (!rgba.empty()) std::memcpy(rgba.data(), image.rgba_pixels().data(), rgba.size() * sizeof(float));
    return nb::make_tuple(owned_array<float>(std::move(rgba), {image.height(), image.width(), 4}),
                          to_json(outcome).dump());
}

}  // namespace

void bind_tools(nb::module_& m) {
    m.def("bake", &bake, nb::arg("args"));
    m.def("bake_arrays", &bake_arrays, nb::arg("name"), nb::arg("vertices"), nb::arg("cells"), nb::arg("field_names"),
          nb::arg("field_values"), nb::arg("args"));
    m.def("validate", &validate, nb::arg("path"), nb::arg("exact"), nb::arg("oracle"), nb::arg("structure").none(),
          nb::arg("seed"), nb::arg("threads"));
    m.def("render", &render, nb::arg("archive"), nb::arg("args"));
}

}  // namespace cylacc::python
