// Pins preprocess/bounds/seam_placement.*: θ = 0 turned into the widest arc no cell covers, so a
// sector mesh has no seam cells and a θ extent of its own width; a mesh that covers the circle
// keeps its frame.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/bounds/seam_placement.h"
#include "tests/bounds/corpus.h"

using namespace cylacc;

namespace {

constexpr double kPi = std::numbers::pi;

// A ring sector of nt × 2 cells over θ ∈ [t0, t1] (radians, t0 may be negative), r ∈ [1, 2].
CellMesh sector(double t0, double t1, int nt) {
    std::vector<corpus::Corners> cells;
    for (int j = 0; j < nt; ++j)
        for (int i = 0; i < 2; ++i)
            cells.push_back(corpus::sector_cell(1 + 0.5 * i, 1.5 + 0.5 * i, t0 + (t1 - t0) * j / nt,
                                                t0 + (t1 - t0) * (j + 1) / nt, 0, 0.3));
    return corpus::mesh_of_cells(cells);
}

struct SeamCount {
    std::size_t seam_cells = 0;
    double theta_min = 1e9, theta_max = -1e9;
};

SeamCount count_seam(const CellMesh& mesh) {
    SeamCount c;
    for (const CellBounds<float>& b : compute_stored_bounds(mesh.view())) {
        c.seam_cells += (b.flags & kCellCrossesSeam) != 0;
        for (std::uint8_t k = 0; k < b.cyl_count; ++k) {
            c.theta_min = std::min(c.theta_min, double(b.cyl[k].theta_min));
            c.theta_max = std::max(c.theta_max, double(b.cyl[k].theta_max));
        }
    }
    return c;
}

// The mesh's corners again, in `frame` instead of the one they were made in.
CellMesh in_frame(const CellMesh& mesh, const AxisFrame& frame) {
    CellMesh out = mesh;
    out.frame = frame;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3f p = mesh.positions[i];
        const Vec3d local = frame.to_local(mesh.frame.to_world({p.x, p.y, p.z}));
        out.positions[i] = {float(local.x), float(local.y), float(local.z)};
    }
    return out;
}

}  // namespace

TEST_CASE("a sector across θ = 0 is turned so that no cell crosses the seam") {
    const CellMesh mesh = sector(-0.5, 0.5, 10);
    const SeamCount before = count_seam(mesh);
    CHECK(before.seam_cells >= 2);  // the columns that meet at θ = 0 are split
    CHECK(before.theta_max - before.theta_min > 2 * kPi - 1e-3);

    const SeamPlacement seam = place_seam(compute_stored_bounds(mesh.view()), mesh.frame);
    CHECK(seam.gap == Approx(2 * kPi - 1).margin(5e-4));  // less the stored boxes' padding
    CHECK(seam.turn == Approx(kPi).margin(5e-4));  // the middle of the empty arc [0.5, 2π − 0.5]
    // A half turn, exactly: e1 and e2 change sign and nothing else.
    CHECK(seam.frame.e1 == -1.0 * mesh.frame.e1);
    CHECK(seam.frame.e2 == -1.0 * mesh.frame.e2);
    const SeamCount after = count_seam(in_frame(mesh, seam.frame));
    CHECK(after.seam_cells == 0);
    CHECK(after.theta_min == Approx(kPi - 0.5).margin(5e-4));
    CHECK(after.theta_max == Approx(kPi + 0.5).margin(5e-4));
}

TEST_CASE("the turned frame is the input frame rotated about its axis") {
    AxisFrame frame;
    REQUIRE(make_axis_frame({1, 2, 3}, {1, 1, 1}, frame));
    const AxisFrame turned = turn_about_axis(frame, 0.7);
    CHECK(turned.origin == frame.origin);
    CHECK(turned.e3 == frame.e3);
    CHECK(dot(turned.e1, turned.e2) == Approx(0).margin(1e-15));
    CHECK(dot(cross(turned.e1, turned.e2), turned.e3) == Approx(1));
    // A point at θ = 0.7 in the input frame is at θ = 0 in the turned one.
    const Vec3d p = frame.to_world({std::cos(0.7), std::sin(0.7), 0.25});
    const Vec3d q = turned.to_local(p);
    CHECK(q.x == Approx(1));
    CHECK(q.y == Approx(0).margin(1e-15));
    CHECK(q.z == Approx(0.25));
}

TEST_CASE("the turn is the quarter turn nearest the empty arc's middle when the arc holds one, else its middle") {
    // Empty arc [1.0, 2π − 0.2]: its middle, π + 0.4, is 0.4 from the half turn, which lies in it.
    const CellMesh wide = sector(-0.2, 1.0, 12);
    CHECK(place_seam(compute_stored_bounds(wide.view()), wide.frame).turn == kPi);
    // Empty arc [0.3, 1.0] (the cells cover the rest): no quarter turn inside, so its middle.
    const CellMesh ring_with_notch = sector(1.0, 2 * kPi + 0.3, 48);
    const SeamPlacement notch = place_seam(compute_stored_bounds(ring_with_notch.view()), ring_with_notch.frame);
    CHECK(notch.turn == Approx(0.65).margin(5e-4));
    CHECK(notch.gap == Approx(0.7).margin(5e-4));
}

TEST_CASE("meshes that cover the circle keep their frame") {
    for (const CellMesh& mesh : {sector(0, 2 * kPi, 24), corpus::axis_inside_cells(), sector(-0.5, 0.5 - 2e-4 + 2 * kPi, 24)}) {
        const SeamPlacement seam = place_seam(compute_stored_bounds(mesh.view()), mesh.frame);
        CHECK(seam.turn == 0);
        CHECK(seam.gap == 0);
        CHECK(seam.frame == mesh.frame);
    }
}
