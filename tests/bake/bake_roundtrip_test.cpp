// Bake → SceneArchive gives back exactly what went in: the mesh as make_cell_mesh makes it, the
// field frames as the input produces them, and each structure as its builder builds it from
// the same stored bounds — all computed here independently of the bake.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "bake_test_support.h"
#include "format/common/error.h"
#include "format/common/version.h"
#include "format/archive/scene_archive.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/structures/structure_builder.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

template <class T>
std::span<const T> one(const T& v) {
    return std::span<const T>(&v, 1);
}

bool same_grid(const TwoLevelGrid& owned, const GridView& view) {
    return same_bytes(one(owned.header), one(view.header)) && same_bytes(std::span<const GridTopCell>(owned.top), view.top) &&
           same_bytes(std::span<const GridLeaf>(owned.leaves), view.leaves) &&
           same_bytes(std::span<const std::uint32_t>(owned.refs), view.refs);
}

bool same_bvh(const Bvh& owned, const BvhView& view) {
    return same_bytes(one(owned.header), one(view.header)) && same_bytes(std::span<const BvhNode>(owned.nodes), view.nodes) &&
           same_bytes(std::span<const std::uint32_t>(owned.refs), view.refs);
}

std::set<std::uint32_t> kinds_in(const SceneArchive& scene) {
    std::set<std::uint32_t> kinds;
    for (const auto& e : scene.archive().sections()) kinds.insert(e.kind);
    return kinds;
}

}  // namespace

TEST_CASE("baked mesh reads back exactly as make_cell_mesh makes it") {
    const SceneArchive scene = SceneArchive::open(baked("full"));
    const CellMesh expected = make_cell_mesh(small_part(), AxisFrame{});
    CellMesh got;
    got.frame = scene.mesh().frame;
    got.positions.assign(scene.mesh().positions.begin(), scene.mesh().positions.end());
    got.hexes.assign(scene.mesh().hexes.begin(), scene.mesh().hexes.end());
    CHECK(got == expected);
    CHECK(scene.metadata()["cells"] == expected.hexes.size());
    CHECK(scene.metadata()["vertices"] == expected.positions.size());
}

TEST_CASE("baked field frames read back exactly as the input produces them") {
    const SceneArchive scene = SceneArchive::open(baked("full"));
    const HexMesh& input = small_part();
    REQUIRE(scene.fields().size() == input.fields.size());
    for (const Field& f : input.fields) {
        const auto it = std::find_if(scene.fields().begin(), scene.fields().end(),
                                     [&](const FieldNameEntry& e) { return e.name == f.name; });
        REQUIRE(it != scene.fields().end());
        CHECK(it->frames.size() == f.frame_count);
        for (std::uint32_t k = 0; k < f.frame_count; ++k) {
            INFO(f.name << " frame " << k);
            const std::vector<float> values = f.frame(k, input.vertices.size());
            const auto stored = scene.field_values(f.name, k);
            CHECK(std::equal(values.begin(), values.end(), stored.begin(), stored.end()));
            // GPU-bindable: the renderer maps frames in place.
            const auto index = scene.field_section(f.name, k);
            REQUIRE(index);
            CHECK((scene.archive().sections()[*index].flags & archive::kSectionGpuBindable) != 0);
        }
    }
}

TEST_CASE("baked structures read back exactly as their builders build them") {
    const SceneArchive scene = SceneArchive::open(baked("full"));
    const CellMesh mesh = make_cell_mesh(small_part(), AxisFrame{});
    const std::vector<CellBounds<float>> bounds = compute_stored_bounds(mesh.view());
    REQUIRE(scene.structures().size() == 4);
    CHECK(same_grid(build_structure(StructureKind::cart_grid, bounds).grid(), *scene.grid(StructureKind::cart_grid)));
    CHECK(same_grid(build_structure(StructureKind::cyl_grid, bounds).grid(), *scene.grid(StructureKind::cyl_grid)));
    CHECK(same_bvh(build_structure(StructureKind::cart_bvh, bounds).bvh(), *scene.bvh(StructureKind::cart_bvh)));
    CHECK(same_bvh(build_structure(StructureKind::cyl_bvh, bounds).bvh(), *scene.bvh(StructureKind::cyl_bvh)));
    // The per-cell bounds are the ones the structures were built from.
    REQUIRE(scene.cell_aabbs().size() == bounds.size());
    for (std::size_t c = 0; c < bounds.size(); ++c) REQUIRE(scene.cell_aabbs()[c] == bounds[c].box);
    std::size_t box = 0;
    for (std::size_t c = 0; c < bounds.size(); ++c)
        for (std::size_t k = 0; k < bounds[c].cyl_count; ++k, ++box) {
            REQUIRE(box < scene.cell_cyl_boxes().size());
            REQUIRE(scene.cell_cyl_boxes()[box] == CellCylBoxRecord{bounds[c].cyl[k], std::uint32_t(c), bounds[c].flags});
        }
    CHECK(box == scene.cell_cyl_boxes().size());
}

TEST_CASE("an archive baked with one structure, field and frame holds nothing else and is smaller") {
    BakeConfig config;
    config.structures = {StructureKind::cyl_bvh};
    config.fields = std::vector<std::string>{"pressure"};
    config.frames = std::vector<std::size_t>{0};
    const auto small = baked("cyl-bvh-pressure-0", config);
    const SceneArchive scene = SceneArchive::open(small);
    using K = SectionKind;
    const std::set<std::uint32_t> expected = {
        std::uint32_t(K::kMetadata),    std::uint32_t(K::kPositions),     std::uint32_t(K::kHexes),
        std::uint32_t(K::kCellNeighbours),
        std::uint32_t(K::kCellCylBoxes), std::uint32_t(K::kFieldNames),   std::uint32_t(K::kFieldValues),
        std::uint32_t(K::kCylBvhHeader), std::uint32_t(K::kCylBvhNodes),  std::uint32_t(K::kCylBvhLeafRefs),
        std::uint32_t(K::kBakeMetadata)};
    CHECK(kinds_in(scene) == expected);
    std::size_t field_sections = 0;
    for (const auto& e : scene.archive().sections())
        if (e.kind == std::uint32_t(K::kFieldValues)) {
            ++field_sections;
            CHECK(e.frame_id == 0);
            CHECK(e.field_id == 0);
        }
    CHECK(field_sections == 1);
    REQUIRE(scene.fields().size() == 1);
    CHECK(scene.fields()[0].name == "pressure");
    CHECK(scene.structures() == std::vector<StructureKind>{StructureKind::cyl_bvh});
    CHECK_FALSE(scene.grid(StructureKind::cyl_grid));
    CHECK(std::filesystem::file_size(small) < std::filesystem::file_size(baked("full")));
}

TEST_CASE("unknown field and frame names fail before anything is written, listing what the mesh has") {
    BakeConfig config;
    config.fields = std::vector<std::string>{"pressure", "temperature"};
    const auto path = test_dir() / "never.cylacc";
    try {
        bake_archive(small_part(), config, quiet_options(), path);
        FAIL("no error");
    } catch (const InputError& e) {
        const std::string what = e.what();
        CHECK(what.find("'temperature'") != std::string::npos);
        CHECK(what.find("pressure (frames 0-2)") != std::string::npos);
        CHECK(what.find("velocity (frames 0-2)") != std::string::npos);
    }
    config.fields.reset();
    config.frames = std::vector<std::size_t>{1, 7};
    try {
        bake_archive(small_part(), config, quiet_options(), path);
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("no frame 7; it has frames 0-2") != std::string::npos);
    }
    CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("SceneArchive names the fields and frames it has when asked for others") {
    const SceneArchive scene = SceneArchive::open(baked("full"));
    CHECK_THROWS_WITH(scene.field_values("temperature", 0), Catch::Contains("the archive holds pressure, velocity"));
    CHECK_THROWS_WITH(scene.field_values("pressure", 9), Catch::Contains("holds frames 0, 1, 2"));
}

TEST_CASE("vertices no cell uses are dropped, with their field values, and the rest keep their order") {
    HexMesh mesh;
    mesh.name = "cube with a stray vertex";
    // Vertex 2 is used by no cell; the cube's corners are the others.
    mesh.vertices = {{1, 0, 0}, {2, 0, 0}, {9, 9, 9}, {2, 1, 0}, {1, 1, 0}, {1, 0, 1}, {2, 0, 1}, {2, 1, 1}, {1, 1, 1}};
    mesh.hexes = {{0, 1, 3, 4, 5, 6, 7, 8}};
    Field f;
    f.name = "id";
    f.frame_count = 1;
    f.read = [](std::size_t, std::span<float> out) {
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = float(i);
    };
    mesh.fields.push_back(f);
    const auto path = test_dir() / "stray.cylacc";
    const BakeReport report = bake_archive(mesh, {}, quiet_options(), path);
    CHECK(report.dropped_vertices == 1);
    const SceneArchive scene = SceneArchive::open(path);
    REQUIRE(scene.vertex_count() == 8);
    CHECK(scene.mesh().hexes[0] == Hex{0, 1, 2, 3, 4, 5, 6, 7});
    // Stored in the archive's frame, whose θ = 0 the bake turned into the empty arc beside the cube.
    const Vec3f stored = scene.mesh().positions[2];
    const Vec3d world = scene.mesh().frame.to_world({stored.x, stored.y, stored.z});
    CHECK(length(world - Vec3d{2, 1, 0}) < 1e-6);
    const auto ids = scene.field_values("id", 0);
    CHECK(std::vector<float>(ids.begin(), ids.end()) == std::vector<float>{0, 1, 3, 4, 5, 6, 7, 8});
}

TEST_CASE("the boundary surface is stored when asked and reads back as extracted") {
    BakeConfig config;
    config.boundary = true;
    config.structures = {StructureKind::cart_bvh};
    config.frames = std::vector<std::size_t>{0};
    const SceneArchive scene = SceneArchive::open(baked("boundary", config));
    REQUIRE(scene.has_boundary_surface());
    const StoredBoundarySurface s = scene.boundary_surface();
    CHECK(s.header.vertex_count == s.positions.size());
    const BoundarySurface expected = extract_boundary_surface(scene.mesh());
    CHECK(s.triangles == expected.triangles());
    CHECK(s.mesh_vertex == expected.mesh_vertex);
    CHECK(s.header.quad_count == expected.quads.size());
    for (std::size_t i = 0; i < s.positions.size(); ++i) REQUIRE(s.positions[i] == scene.mesh().positions[s.mesh_vertex[i]]);
    CHECK_FALSE(SceneArchive::open(baked("full")).has_boundary_surface());
}

TEST_CASE("the bake metadata records the tool, the input and every parameter") {
    BakeConfig config;
    config.structure_params.lambda1 = 0.125;
    config.structures = {StructureKind::cart_grid};
    config.frames = std::vector<std::size_t>{0};
    const SceneArchive scene = SceneArchive::open(baked("lambda", config));
    const auto& b = scene.bake_metadata();
    CHECK(b["tool_version"] == std::string(version()));
    CHECK(b["input"]["text"] == "synthetic:inlet:0.002");
    CHECK(b["parameters"]["lambda1"] == 0.125);
    CHECK(b["parameters"]["structures"] == nlohmann::json::array({"cart-grid"}));
    CHECK(b["time"].get<std::string>().size() == 20);
    CHECK(b["build_seconds"].contains("cart-grid"));
}
