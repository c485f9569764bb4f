// make_cell_mesh and compute_stored_bounds at the input boundary: the axis frame transform,
// non-finite and out-of-range input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "format/common/error.h"
#include "tests/bounds/bounds_checks.h"
#include "tests/bounds/corpus.h"

namespace cylacc {
namespace {

HexMesh unit_hex_mesh() {
    HexMesh mesh;
    mesh.name = "unit.vtu";
    for (const Vec3d& p : corpus::box_cell({1, 1, 1}, {2, 2, 2})) mesh.vertices.push_back(p);
    mesh.hexes.push_back({0, 1, 2, 3, 4, 5, 6, 7});
    return mesh;
}

}  // namespace

TEST_CASE("mesh builder: a mesh offset to 1e6 around a tilted axis keeps its precision") {
    Vec3d origin, direction;
    const HexMesh world = corpus::far_tilted_mesh(origin, direction);
    AxisFrame frame;
    REQUIRE(make_axis_frame(origin, direction, frame));
    const CellMesh mesh = make_cell_mesh(world, frame);
    REQUIRE(mesh.positions.size() == world.vertices.size());
    // Independent reference: the generator's own radii 0.5, 0.75, 1 and heights 0, 0.4, 0.8.
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3f p = mesh.positions[i];
        const double r = std::hypot(double(p.x), double(p.y));
        const double ring = 0.5 + 0.25 * double(i % 3), height = 0.4 * double(i / 36);
        CHECK(std::abs(r - ring) < 1e-7);
        CHECK(std::abs(double(p.z) - height) < 1e-7);
    }
    const ExactCheckReport report = test::check_mesh_properties("far_tilted", mesh, 3000);
    // 12 sectors of 30°, ring cells from r = 0.5: r_min of each sector cell is the chord
    // distance 0.5·cos 15° (padding makes stored r_min a little lower).
    const auto stored = compute_stored_bounds(mesh.view());
    CHECK(stored[0].cyl[0].r_min <= 0.5 * std::cos(M_PI / 12));
    CHECK(stored[0].cyl[0].r_min > 0.5 * std::cos(M_PI / 12) * (1 - 1e-3));
    CHECK(report.axis_cells == 0);
}

TEST_CASE("mesh builder: NaN and Inf coordinates are rejected naming the vertex") {
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()}) {
        HexMesh mesh = unit_hex_mesh();
        mesh.vertices[5].y = bad;
        try {
            (void)make_cell_mesh(mesh, AxisFrame{});
            FAIL("no InputError");
        } catch (const InputError& e) {
            CHECK(e.subject() == "unit.vtu");
            CHECK_THAT(e.problem(), Catch::Contains("vertex 5") && Catch::Contains("non-finite"));
        }
    }
    CellMesh stored = make_cell_mesh(unit_hex_mesh(), AxisFrame{});
    stored.positions[3].z = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(compute_stored_bounds(stored.view()),
                      Catch::Contains("position 3") && Catch::Contains("non-finite"));
}

TEST_CASE("mesh builder: coordinates beyond 2^40 are rejected and up to it accepted") {
    HexMesh mesh = unit_hex_mesh();
    mesh.vertices[2] = {3e38, 1, 1};  // near FLT_MAX
    CHECK_THROWS_AS(make_cell_mesh(mesh, AxisFrame{}), InputError);
    mesh.vertices[2] = {1.2e12, 1, 1};  // just past 2^40 ≈ 1.0995e12
    CHECK_THROWS_WITH(make_cell_mesh(mesh, AxisFrame{}), Catch::Contains("vertex 2") && Catch::Contains("2^40"));
    mesh.vertices[2] = {1.0e12, 1, 1};
    CHECK_NOTHROW(make_cell_mesh(mesh, AxisFrame{}));
    mesh.hexes[0][7] = 8;
    CHECK_THROWS_WITH(make_cell_mesh(mesh, AxisFrame{}), Catch::Contains("cell 0 refers to vertex 8"));
}

TEST_CASE("mesh builder: stored bounds are the same on one thread and many") {
    const CellMesh mesh = corpus::twisted_cells(5000, 3);
    CHECK(compute_stored_bounds(mesh.view(), 1) == compute_stored_bounds(mesh.view(), 2));
}

}  // namespace cylacc
