// Cell-centred, vector and tensor fields (archive version 1.2, format/archive/field_spec.h):
// what the bake stores reads back exactly, a vector's parts are what their definitions give when
// computed here independently, the vertex average is VTK's vtkCellDataToPointData on a foamToVTK
// file (tests/mesh/data/openfoam_cavity_cells.vtu.json), and probes sample a cell field piecewise
// constant or averaged.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "bake_test_support.h"
#include "format/archive/field_spec.h"
#include "format/archive/scene_archive.h"
#include "format/common/error.h"
#include "preprocess/mesh/mesh_reader.h"
#include "runtime/probe/point_probe.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

std::filesystem::path cell_field_archive() { return baked("cell-fields", {}, small_part_with_cell_fields()); }

std::filesystem::path source_file(const std::string& relative) {
    return std::filesystem::path(CYLACC_SOURCE_DIR) / relative;
}

std::string slurp_text(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The foamToVTK cavity (cell data p and U only), baked once.
const SceneArchive& cavity() {
    static const SceneArchive archive = [] {
        const auto path = test_dir() / "cavity.cylacc";
        BakeOptions options = quiet_options();
        options.input_text = "openfoam_cavity_cells.vtu";
        bake_archive(read_mesh(source_file("tests/mesh/data/openfoam_cavity_cells.vtu")), {}, options, path);
        return SceneArchive::open(path);
    }();
    return archive;
}

}  // namespace

TEST_CASE("cell fields and vectors bake into field_tuples and read back as stored, point scalars as before") {
    const HexMesh& mesh = small_part_with_cell_fields();
    const SceneArchive archive = SceneArchive::open(cell_field_archive());
    const std::size_t frames = mesh.fields.front().frame_count;
    // field_names keeps the point scalars (what a 1.1 reader reads), field_tuple_names the rest.
    REQUIRE(archive.fields().size() == mesh.fields.size());
    REQUIRE(archive.archive().find(SectionKind::kFieldNames));
    REQUIRE(archive.archive().find(SectionKind::kFieldTupleNames));
    for (const Field& f : mesh.fields) {
        INFO("field " << f.name);
        const FieldNameEntry& entry = archive.field(f.name);
        CHECK(entry.per_cell() == (f.centre == FieldCentre::cell));
        CHECK(entry.components == f.components);
        REQUIRE(entry.frames.size() == frames);
        const bool point_scalar = f.centre == FieldCentre::vertex && f.components == 1;
        for (std::size_t k = 0; k < frames; ++k) {
            const std::vector<float> want = f.frame(k, mesh.vertices.size(), mesh.hexes.size());
            const std::span<const float> got = archive.field_values(f.name, static_cast<std::uint32_t>(k));
            // The synthetic part uses every vertex, so the bake keeps the input's order.
            REQUIRE(got.size() == want.size());
            CHECK(std::equal(got.begin(), got.end(), want.begin()));
            const auto section = archive.field_section(f.name, static_cast<std::uint32_t>(k));
            REQUIRE(section);
            CHECK(archive.archive().sections()[*section].kind ==
                  static_cast<std::uint32_t>(point_scalar ? SectionKind::kFieldValues : SectionKind::kFieldTuples));
        }
    }
    CHECK(archive.archive().header().minor == archive::kMinorVersion);
}

TEST_CASE("a non-finite cell value is refused by the bake, naming the field, frame and cell") {
    HexMesh mesh = small_part();
    mesh.fields.push_back({"bad", mesh.fields.front().frame_count,
                           [](std::size_t, std::span<float> out) {
                               std::fill(out.begin(), out.end(), 1.0f);
                               out[5] = std::nanf("");
                           },
                           FieldCentre::cell, 1});
    const auto path = test_dir() / "nan-cell.cylacc";
    CHECK_THROWS_WITH(bake_archive(mesh, {}, quiet_options(), path),
                      Catch::Contains("field 'bad' frame 0: cell 5 holds a non-finite value"));
    CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("field specs name a vector's parts and refuse what a field does not have") {
    const SceneArchive archive = SceneArchive::open(cell_field_archive());
    CHECK(resolve_field_spec(archive, "cellv").part == FieldPart::kDefault);
    CHECK(resolve_field_spec(archive, "cellv:y").component == 1);
    CHECK(resolve_field_spec(archive, "cellv:2").component == 2);
    CHECK(resolve_field_spec(archive, "cellv:tangential").part == FieldPart::kTangential);
    CHECK_THROWS_WITH(resolve_field_spec(archive, "cellp:x"),
                      "--field: field 'cellp' has 1 component; 'x' is not one of its parts (a scalar field takes no part)");
    CHECK_THROWS_WITH(resolve_field_spec(archive, "cellv:xx"),
                      Catch::Contains("field 'cellv' has 3 components; 'xx' is not one of its parts (magnitude, 0-2, "
                                      "radial, tangential, axial, x, y, z)"));
    CHECK_THROWS_WITH(resolve_field_spec(archive, "cellv:w"), Catch::Contains("unknown field part 'w'"));
    CHECK_THROWS_WITH(resolve_field_spec(archive, "nothing:x"),
                      Catch::Contains("the archive has no field 'nothing'; it has pressure, velocity, cellp, cellv, pointv"));
    CHECK_THROWS_WITH(sample_field(archive, archive.field("pressure"), resolve_field_spec(archive, "pressure"), 0,
                                   Interpolation::kCellConstant),
                      Catch::Contains("'constant' samples a cell field; 'pressure' holds point values"));
}

TEST_CASE("a vector's magnitude, components and axis-frame components are their definitions") {
    const SceneArchive archive = SceneArchive::open(cell_field_archive());
    const CellMeshView mesh = archive.mesh();
    const AxisFrame& frame = mesh.frame;
    for (const char* name : {"cellv", "pointv"}) {
        const FieldNameEntry& field = archive.field(name);
        const std::span<const float> stored = archive.field_values(name, 1);
        const std::size_t count = stored.size() / 3;
        const auto part = [&](const std::string& suffix) {
            return field_spec_scalars(mesh, field, resolve_field_spec(archive, std::string(name) + ":" + suffix), stored);
        };
        const std::vector<float> magnitude = part("magnitude"), x = part("x"), z = part("z");
        const std::vector<float> radial = part("radial"), tangential = part("tangential"), axial = part("axial");
        for (std::size_t i = 0; i < count; ++i) {
            INFO(name << " value " << i);
            const Vec3d u{stored[3 * i], stored[3 * i + 1], stored[3 * i + 2]};
            CHECK(magnitude[i] == float(std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z)));
            CHECK(x[i] == stored[3 * i]);
            CHECK(z[i] == stored[3 * i + 2]);
            // Where: the vertex, or the cell's corner mean, in the axis frame.
            Vec3d q{0, 0, 0};
            if (field.per_cell()) {
                for (std::uint32_t v : mesh.hexes[i]) q = q + Vec3d{mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z};
                q = (1.0 / 8.0) * q;
            } else {
                q = {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z};
            }
            // e_r = (x e1 + y e2) / r, e_θ = (−y e1 + x e2) / r: the vector's world components
            // projected, with the axis frame's unit vectors in world coordinates; on the axis
            // itself (r = 0) θ is taken as 0, so e_r = e1 and e_θ = e2.
            const double r = std::hypot(q.x, q.y);
            const double c = r == 0 ? 1.0 : q.x / r, s = r == 0 ? 0.0 : q.y / r;
            const Vec3d e_r = c * frame.e1 + s * frame.e2;
            const Vec3d e_t = -s * frame.e1 + c * frame.e2;
            CHECK(double(radial[i]) == Approx(dot(u, e_r)).margin(1e-6));
            CHECK(double(tangential[i]) == Approx(dot(u, e_t)).margin(1e-6));
            CHECK(axial[i] == float(dot(u, frame.e3)));
            // The three are an orthonormal decomposition: they keep the magnitude.
            CHECK(std::hypot(double(radial[i]), double(tangential[i]), double(axial[i])) ==
                  Approx(double(magnitude[i])).epsilon(1e-6));
        }
    }
}

TEST_CASE("the vertex average of the foamToVTK cavity's cell data is vtkCellDataToPointData's, to the bit") {
    const nlohmann::json expected =
        nlohmann::json::parse(slurp_text(source_file("tests/mesh/data/openfoam_cavity_cells.vtu.json")));
    const SceneArchive& archive = cavity();
    REQUIRE(archive.mesh().positions.size() == expected["points"].get<std::size_t>());  // no vertex dropped
    for (const auto& [name, want] : expected["cell_data_to_point_data"].items()) {
        INFO("field " << name);
        const FieldNameEntry& field = archive.field(name);
        REQUIRE(field.per_cell());
        const std::size_t n = field.components;
        REQUIRE(want["components"].get<std::size_t>() == n);
        const std::vector<float> averaged = average_cells_to_vertices(archive.mesh(), archive.field_values(name, 0), field.components);
        for (std::size_t k = 0; k < n; ++k) {
            double sum = 0;
            for (std::size_t v = 0; v < averaged.size() / n; ++v) sum += averaged[v * n + k];
            CHECK(sum == Approx(want["sum"][k].get<double>()).epsilon(1e-12));
        }
        for (const auto& [index, tuple] : want["samples"].items())
            for (std::size_t k = 0; k < n; ++k) {
                INFO("vertex " << index << " component " << k);
                CHECK(averaged.at(std::stoul(index) * n + k) == static_cast<float>(tuple[k].get<double>()));
            }
    }
}

TEST_CASE("probes sample a cell field piecewise constant, or averaged and interpolated like a point field") {
    const SceneArchive& archive = cavity();
    const CellMeshView mesh = archive.mesh();
    // Each cell's corner mean (inside the cell) and a few vertices, in world coordinates.
    std::vector<Vec3d> points;
    for (std::size_t c = 0; c < mesh.hexes.size(); c += 37) {
        Vec3d q{0, 0, 0};
        for (std::uint32_t v : mesh.hexes[c]) q = q + Vec3d{mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z};
        points.push_back(mesh.frame.to_world((1.0 / 8.0) * q));
    }
    const AxisFramePoints at(archive, points);
    const PointLocations found = locate_points(archive, at, {});
    const std::vector<ProbeField> fields = {{"p", 0}, {"U:x", 0}, {"U:magnitude", 0}};
    const std::vector<double> constant = probe_values(archive, at, found, fields, Interpolation::kCellConstant);
    const std::vector<double> averaged = probe_values(archive, at, found, fields, Interpolation::kTrilinear);
    const std::span<const float> p = archive.field_values("p", 0), u = archive.field_values("U", 0);
    const std::vector<float> p_vertices = average_cells_to_vertices(mesh, p);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::uint32_t cell = found.cells[i];
        REQUIRE(cell == 37 * i);  // a corner mean lies in its own cell of this box-shaped mesh
        CHECK(constant[i * 3] == double(p[cell]));
        CHECK(constant[i * 3 + 1] == double(u[3 * cell]));
        const double ux = u[3 * cell], uy = u[3 * cell + 1], uz = u[3 * cell + 2];
        CHECK(constant[i * 3 + 2] == double(float(std::sqrt(ux * ux + uy * uy + uz * uz))));
        // Averaged: the cell's corners hold the vertex means, and the interpolant is their
        // trilinear mix, here at the cell's centre (u, v, w near 1/2 on this uniform grid).
        double corner_mean = 0;
        for (std::uint32_t v : mesh.hexes[cell]) corner_mean += p_vertices[v];
        CHECK(averaged[i * 3] == Approx(corner_mean / 8).margin(1e-6));
        differ += averaged[i * 3] != constant[i * 3];
    }
    CHECK(differ > points.size() / 2);  // the two samplings are different fields
}
