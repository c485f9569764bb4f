// Pins --structures auto (preprocess/structures/space_choice.*): the space whose stored boxes hold
// fewer points on average is measured on the mesh, and the bake stores one grid and one BVH in it.
#include <catch2/catch.hpp>

#include "bake_test_support.h"
#include "format/archive/scene_archive.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/structures/space_choice.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

// An n×n×n block of unit cubes aligned with the world axes, with its corner at `lo`.
HexMesh aligned_block(int n, Vec3d lo) {
    HexMesh mesh;
    mesh.name = "aligned block";
    const auto id = [&](int i, int j, int k) { return static_cast<std::uint32_t>((k * (n + 1) + j) * (n + 1) + i); };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) mesh.vertices.push_back({lo.x + i, lo.y + j, lo.z + k});
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                mesh.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                                      id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
    return mesh;
}

SpaceChoice choice_for(const HexMesh& input) {
    const CellMesh mesh = make_cell_mesh(input, AxisFrame{});
    return choose_structure_space(mesh.view(), compute_stored_bounds(mesh.view()));
}

}  // namespace

TEST_CASE("a Cartesian-aligned block chooses Cartesian: its boxes are its cells") {
    const SpaceChoice c = choice_for(aligned_block(6, {3, 3, 0}));
    CHECK(c.space == StructureSpace::kCartesian);
    CHECK(c.cartesian_boxes_per_point == Approx(1).epsilon(1e-2));  // only the float padding
    CHECK(c.cylindrical_boxes_per_point > 1.05);
}

TEST_CASE("the pump chooses cylindrical: its cells follow the axis") {
    for (PumpPart part : {PumpPart::diffuser, PumpPart::inlet, PumpPart::rotor}) {
        INFO(pump_part_name(part));
        const SpaceChoice c = choice_for(make_pump_part(part, {.scale = 0.002, .frame_count = 1, .fields = false}));
        CHECK(c.space == StructureSpace::kCylindrical);
        CHECK(c.cylindrical_boxes_per_point < c.cartesian_boxes_per_point);
        CHECK(c.cylindrical_boxes_per_point >= 1.0);
    }
}

TEST_CASE("bake with structures auto stores one grid and one BVH in the chosen space") {
    BakeConfig config;
    config.choose_space = true;
    const auto path = test_dir() / "auto_block.cylacc";
    const BakeReport report = bake_archive(aligned_block(4, {3, 3, 0}), config, quiet_options(), path);
    REQUIRE(report.space_choice);
    CHECK(report.space_choice->space == StructureSpace::kCartesian);
    const SceneArchive scene = SceneArchive::open(path);
    CHECK(scene.structures() == std::vector<StructureKind>{StructureKind::cart_grid, StructureKind::cart_bvh});
    CHECK(report.to_text().find("structures auto: cartesian") != std::string::npos);
}
