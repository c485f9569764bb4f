// Pins the section encoders beside their decoders (format/archive/boundary_layout.*,
// format/archive/field_names_section.*): what the bake writes is what SceneArchive reads back, and the
// decoders refuse bytes the encoders cannot have written.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "format/archive/boundary_layout.h"
#include "format/common/error.h"
#include "format/archive/field_names_section.h"
#include "format/archive/scene_archive.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;

namespace {

using Triangle = std::array<std::uint32_t, 3>;

// A small surface over the sample's first vertices: two triangles of one quad.
struct SampleSurface {
    std::vector<Vec3f> positions = {{1, -0.5f, 0}, {2, -0.5f, 0}, {2, 0.5f, 0}, {1, 0.5f, 0}};
    std::vector<std::uint32_t> mesh_vertex = {0, 1, 4, 3};
    std::vector<Triangle> triangles = {{0, 1, 2}, {0, 2, 3}};
    std::uint32_t quads = 1;

    std::vector<std::byte> encode() const { return encode_boundary_surface(positions, mesh_vertex, triangles, quads); }
};

// The sample's mesh and metadata with a boundary_surface section of `surface_bytes`.
std::vector<std::byte> archive_with_surface(std::span<const std::byte> surface_bytes) {
    const test::SampleData data;
    ArchiveWriter w(AxisFrame{});
    w.add(SectionKind::kPositions, std::span(data.positions));
    w.add(SectionKind::kHexes, std::span(data.hexes));
    w.add(SectionKind::kMetadata, std::span(data.metadata.data(), data.metadata.size()));
    w.add(SectionKind::kBoundarySurface, surface_bytes);
    return w.to_bytes();
}

}  // namespace

TEST_CASE("the boundary surface section decodes to the arrays it was encoded from") {
    const SampleSurface surface;
    const std::vector<std::byte> bytes = surface.encode();
    CHECK(bytes.size() == boundary_surface_bytes(4, 2));
    const StoredBoundarySurface s = decode_boundary_surface(bytes, "sample", "boundary");
    CHECK(s.header.vertex_count == 4);
    CHECK(s.header.triangle_count == 2);
    CHECK(s.header.quad_count == 1);
    CHECK(s.header.reserved == 0);
    CHECK(s.positions == surface.positions);
    CHECK(s.mesh_vertex == surface.mesh_vertex);
    CHECK(s.triangles == surface.triangles);

    const StoredBoundarySurface empty = decode_boundary_surface(encode_boundary_surface({}, {}, {}, 0), "", "empty");
    CHECK(empty.header.vertex_count == 0);
    CHECK(empty.positions.empty());
    CHECK(empty.triangles.empty());
}

TEST_CASE("the boundary surface encoder refuses positions and mesh vertices of different counts") {
    const SampleSurface surface;
    const std::vector<std::uint32_t> short_map = {0, 1, 4};
    CHECK_THROWS_AS(encode_boundary_surface(surface.positions, short_map, surface.triangles, 1), std::invalid_argument);
}

TEST_CASE("the boundary surface decoder refuses a length its header does not give, or a reserved field") {
    std::vector<std::byte> bytes = SampleSurface().encode();
    const std::span<const std::byte> all(bytes);
    CHECK_THROWS_WITH(decode_boundary_surface(all.first(10), "a.cylacc", "section 3 (boundary_surface)"),
                      "a.cylacc: section 3 (boundary_surface): shorter than its header");
    CHECK_THROWS_WITH(decode_boundary_surface(all.first(all.size() - 4), "a.cylacc", "s"),
                      "a.cylacc: s: 100 bytes, its header (4 vertices, 2 triangles) needs 104");
    test::poke(bytes, 12, std::uint32_t{7});  // BoundarySurfaceHeader::reserved
    CHECK_THROWS_WITH(decode_boundary_surface(bytes, "a.cylacc", "s"), Catch::EndsWith("needs 104 and a zero reserved field"));
}

TEST_CASE("a boundary surface written into an archive reads back through SceneArchive") {
    const SampleSurface surface;
    const std::vector<std::byte> encoded = surface.encode();
    const std::vector<std::byte> file = archive_with_surface(encoded);
    const SceneArchive scene = SceneArchive::from_bytes(file, "with_surface");
    REQUIRE(scene.has_boundary_surface());
    const StoredBoundarySurface s = scene.boundary_surface();
    CHECK(s.positions == surface.positions);
    CHECK(s.mesh_vertex == surface.mesh_vertex);
    CHECK(s.triangles == surface.triangles);
    CHECK(s.header.quad_count == surface.quads);
}

TEST_CASE("a stored boundary surface naming a vertex the mesh lacks is K061") {
    SampleSurface surface;
    surface.mesh_vertex[2] = 12;  // the sample has 12 vertices
    const std::vector<std::byte> encoded = surface.encode();
    const std::vector<std::byte> file = archive_with_surface(encoded);
    ValidationReport report("bad_surface");
    CHECK_FALSE(SceneArchive::check(Archive::from_bytes(file, "bad_surface"), report).has_value());
    REQUIRE(report.has("K061"));
    CHECK_THROWS_WITH(SceneArchive::from_bytes(file, "bad_surface"),
                      Catch::Contains("K061") && Catch::Contains("surface vertex names mesh vertex 12"));
}

TEST_CASE("field names read back from the JSON they are encoded as") {
    const std::vector<FieldNameEntry> fields = {
        {"pressure", "point", {{0, 0.0}, {3, 0.25}, {7, 1.5}}},
        {"velocity", "point", {{1, 1.0}}},
        {"empty", "point", {}},
    };
    CHECK(parse_field_names(field_names_json(fields).dump(), "names") == fields);
    CHECK(parse_field_names("[]", "names").empty());
}

TEST_CASE("field names give a frame without a time its id, and refuse what the encoder cannot write") {
    const auto parsed = parse_field_names(R"([{"name": "p", "frames": [{"id": 4}]}])", "names");
    REQUIRE(parsed.size() == 1);
    CHECK(parsed[0].association == "point");
    CHECK(parsed[0].frames == std::vector<FieldFrame>{{4, 4.0}});
    CHECK_THROWS_WITH(parse_field_names("{}", "names"), "names: field_names must be a JSON array");
    CHECK_THROWS_WITH(parse_field_names(R"([{"name": "p", "frames": [{"id": 2}, {"id": 1}]}])", "names"),
                      Catch::Contains("out of ascending order"));
    CHECK_THROWS_WITH(parse_field_names(R"([{"name": "p", "frames": []}, {"name": "p", "frames": []}])", "names"),
                      Catch::Contains("repeats the field name 'p'"));
    CHECK_THROWS_WITH(parse_field_names(R"([{"name": "p", "association": "cell", "frames": []}])", "names"),
                      Catch::Contains(".association must be \"point\""));
}

TEST_CASE("field tuple names (1.2) read back with their association and components, and refuse the rest") {
    const std::vector<FieldNameEntry> fields = {
        {"p", "cell", {{0, 0.5}}, 1},
        {"U", "cell", {{0, 0.5}, {2, 1.0}}, 3},
        {"sigma", "point", {{0, 0.5}}, 6},
        {"grad", "cell", {}, 9},
    };
    const std::string text = field_names_json(fields).dump();
    CHECK(parse_field_names(text, "tuples", FieldTable::kTuples) == fields);
    // The encoder writes "components" only when it is not 1.
    CHECK(field_names_json({fields[0]})[0].contains("components") == false);
    CHECK(field_names_json({fields[1]})[0]["components"] == 3);
    // field_names keeps to point scalars: a 1.1 reader must not meet anything else there.
    CHECK_THROWS_WITH(parse_field_names(text, "names"), Catch::Contains(".association must be \"point\""));
    CHECK_THROWS_WITH(parse_field_names(R"([{"name": "U", "components": 3, "frames": []}])", "names"),
                      Catch::Contains("field_names[0].components must be 1"));
    CHECK_THROWS_WITH(
        parse_field_names(R"([{"name": "U", "components": 4, "frames": []}])", "t", FieldTable::kTuples),
        "t: field_tuple_names[0].components must be 1, 3, 6 or 9");
    CHECK_THROWS_WITH(
        parse_field_names(R"([{"name": "U", "components": -3, "frames": []}])", "t", FieldTable::kTuples),
        Catch::Contains("components must be 1, 3, 6 or 9"));
    CHECK_THROWS_WITH(
        parse_field_names(R"([{"name": "U", "association": "face", "frames": []}])", "t", FieldTable::kTuples),
        Catch::Contains("field_tuple_names[0].association must be \"point\" or \"cell\""));
    CHECK_THROWS_WITH(parse_field_names("[1]", "t", FieldTable::kTuples),
                      Catch::Contains("field_tuple_names[0] needs \"name\""));
}
