// Every corpus case through the exact check and the accepted-point property, plus what each
// case is about (the axis flags, the seam split, the C shape, ...).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tests/bounds/bounds_checks.h"
#include "tests/bounds/corpus.h"

namespace cylacc {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

CellBounds<double> exact_of(const CellMesh& mesh, std::size_t c) {
    return compute_cell_bounds(stored_corners(mesh.view(), c));
}

bool full_circle(const CellBounds<float>& b) {
    return b.cyl_count == 1 && b.cyl[0].r_min == 0 && b.cyl[0].theta_min == 0 && b.cyl[0].theta_max >= kTwoPi;
}

}  // namespace

TEST_CASE("corpus: axis through the interior") {
    const CellMesh mesh = corpus::axis_inside_cells();
    const auto stored = compute_stored_bounds(mesh.view());
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        CHECK((exact_of(mesh, c).flags & kCellOnAxis) != 0);
        CHECK(full_circle(stored[c]));
    }
    test::check_mesh_properties("axis_inside", mesh, 20000);
}

TEST_CASE("corpus: axis touching a vertex") {
    const CellMesh mesh = corpus::axis_vertex_cells();
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const CellBounds<double> e = exact_of(mesh, c);
        CHECK((e.flags & kCellOnAxis) != 0);
        CHECK(e.cyl[0].r_min == 0);
    }
    test::check_mesh_properties("axis_vertex", mesh, 20000);
}

TEST_CASE("corpus: axis along or through an edge") {
    const CellMesh mesh = corpus::axis_edge_cells();
    CHECK((exact_of(mesh, 0).flags & kCellOnAxis) != 0);
    CHECK((exact_of(mesh, 1).flags & kCellOnAxis) != 0);
    CHECK((exact_of(mesh, 2).flags & kCellOnAxis) != 0);
    // 1e-6 away from the axis is not on it, and its r_min is that distance (float32 of 1e-6).
    const CellBounds<double> near = exact_of(mesh, 3);
    CHECK((near.flags & kCellOnAxis) == 0);
    CHECK(near.cyl[0].r_min == Approx(static_cast<double>(1e-6f)).epsilon(1e-12));
    CHECK(near.cyl[0].theta_max - near.cyl[0].theta_min == Approx(std::numbers::pi).epsilon(1e-5));
    test::check_mesh_properties("axis_edge", mesh, 20000);
}

TEST_CASE("corpus: axis in a face") {
    const CellMesh mesh = corpus::axis_face_cells();
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) CHECK((exact_of(mesh, c).flags & kCellOnAxis) != 0);
    test::check_mesh_properties("axis_face", mesh, 20000);
}

TEST_CASE("corpus: straddling the seam by a hair") {
    const CellMesh mesh = corpus::seam_hair_cells();
    const auto stored = compute_stored_bounds(mesh.view());
    for (std::size_t c : {0u, 1u, 2u}) {
        const CellBounds<double> e = exact_of(mesh, c);
        CHECK((e.flags & kCellCrossesSeam) != 0);
        CHECK(e.cyl_count == 2);
        CHECK(stored[c].cyl_count == 2);
        // The two boxes hug the seam: neither reaches far past the cell's own angles.
        CHECK(stored[c].cyl[0].theta_min > kTwoPi - 0.31);
        CHECK(stored[c].cyl[1].theta_max < 0.21);
    }
    CHECK(exact_of(mesh, 0).cyl[1].theta_max == Approx(1e-7).epsilon(1e-3));
    // Short of the seam in exact terms; whether the stored boxes split depends on the padding,
    // and the point property below is what decides correctness.
    CHECK((exact_of(mesh, 3).flags & kCellCrossesSeam) == 0);
    CHECK((exact_of(mesh, 4).flags & kCellCrossesSeam) == 0);
    test::check_mesh_properties("seam_hair", mesh, 20000);
}

TEST_CASE("corpus: C-shaped cells span more than pi without the axis") {
    const CellMesh mesh = corpus::c_shaped_cells();
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const CellBounds<double> e = exact_of(mesh, c);
        CHECK((e.flags & (kCellOnAxis | kCellInverted | kCellDegenerate)) == 0);
        double span = e.cyl[0].theta_max - e.cyl[0].theta_min;
        if (e.cyl_count == 2) span += e.cyl[1].theta_max - e.cyl[1].theta_min;
        CHECK(span == Approx(190 * std::numbers::pi / 180).epsilon(1e-6));  // 20° + 50° + 120°
        CHECK(e.cyl[0].r_min > 0);
    }
    test::check_mesh_properties("c_shaped", mesh, 40000);
}

TEST_CASE("corpus: twisted cells near the axis") {
    const CellMesh mesh = corpus::twisted_cells(1000, 11);
    test::check_mesh_properties("twisted", mesh, 300);
}

TEST_CASE("corpus: needle and pancake cells of aspect 1e6") {
    const CellMesh mesh = corpus::needle_pancake_cells();
    test::check_mesh_properties("needle_pancake", mesh, 20000);
}

TEST_CASE("corpus: tiny cells at radius 1e4") {
    const CellMesh mesh = corpus::tiny_far_cells();
    // At radius 1e4 float32 spacing is ~1e-3: the size-1e-6 cells collapse and are flagged.
    const CellBounds<double> e = exact_of(mesh, 0);
    CHECK((e.flags & kCellDegenerate) != 0);
    CHECK((exact_of(mesh, mesh.hexes.size() - 1).flags & kCellDegenerate) == 0);
    test::check_mesh_properties("tiny_far", mesh, 6000);
}

TEST_CASE("corpus: nearly degenerate and inverted cells") {
    const CellMesh mesh = corpus::degenerate_inverted_cells();
    CHECK((exact_of(mesh, 0).flags & kCellDegenerate) != 0);
    CHECK((exact_of(mesh, 1).flags & kCellDegenerate) != 0);
    CHECK((exact_of(mesh, 2).flags & (kCellInverted | kCellDegenerate)) == 0);  // a prism is fine
    CHECK((exact_of(mesh, 3).flags & kCellInverted) != 0);
    CHECK((exact_of(mesh, 4).flags & kCellInverted) != 0);
    CHECK((exact_of(mesh, 5).flags & kCellInverted) != 0);
    const CellQuality mirrored = assess_cell(stored_corners(mesh.view(), 6));
    CHECK(!mirrored.inverted);
    CHECK(mirrored.volume == Approx(-1.0).epsilon(1e-6));
    CHECK(assess_cell(stored_corners(mesh.view(), 2)).volume == Approx(0.5).epsilon(1e-6));
    // Valid by the corners-and-centre test, folded by the certificate, so bounded by all corners.
    const CellQuality folded = assess_cell(stored_corners(mesh.view(), 7));
    CHECK(folded.nine_point_valid);
    CHECK(folded.validity == CellValidity::kInvalid);
    CHECK((exact_of(mesh, 7).flags & kCellInverted) != 0);
    test::check_mesh_properties("degenerate_inverted", mesh, 20000);
}

TEST_CASE("corpus: huge coordinates near the supported limit") {
    const CellMesh mesh = corpus::huge_cells();
    CHECK((exact_of(mesh, 2).flags & kCellOnAxis) != 0);
    test::check_mesh_properties("huge", mesh, 20000);
}

}  // namespace cylacc
