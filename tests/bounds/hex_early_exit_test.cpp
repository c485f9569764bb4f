// The predicate's early "outside" exits (format/geometry/hex_predicate.h, exits A and B) against
// the algorithm without them (HexMode::kFullIterations) and against the double predicate, on
// the curved and extreme corpus cells and on cells of the synthetic pump: no verdict changes,
// the exits really fire, "not converged" becomes rare, and an outside verdict's (u, v, w)
// names the face the point lies beyond.
#include <catch2/catch.hpp>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "format/geometry/cell_neighbours.h"
#include "format/geometry/hex_predicate.h"
#include "format/geometry/locate.h"
#include "preprocess/synthetic/synthetic_pump.h"
#include "tests/bounds/bounds_checks.h"
#include "tests/bounds/corpus.h"

namespace cylacc {
namespace {

constexpr double kTauF = HexPredicateTraits<float>::kTau;

template <class T>
std::array<Vec3<T>, 8> corners_as(const std::array<Vec3d, 8>& c) {
    std::array<Vec3<T>, 8> out;
    for (int i = 0; i < 8; ++i) out[i] = {T(c[i].x), T(c[i].y), T(c[i].z)};
    return out;
}

// Points in and around a cell, rounded to float as a query is: anywhere in the parameter box
// [−0.6, 1.6]³, within 6τ of a face, outside a face by τ to ½ (log-uniform), uniform in the
// cell's AABB grown by a tenth of its size, and inside the cell.
std::vector<Vec3f> points_around(const std::array<Vec3d, 8>& c, std::size_t count, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0, 1);
    Vec3d lo = c[0], hi = c[0];
    for (const Vec3d& p : c)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    const Vec3d grow = 0.1 * (hi - lo);
    std::vector<Vec3f> out;
    for (std::size_t n = 0; n < count; ++n) {
        Vec3d uvw{unit(rng), unit(rng), unit(rng)};
        const int axis = static_cast<int>(n / 5 % 3);
        const bool upper = n / 15 % 2 != 0;
        switch (n % 5) {
            case 0:
                for (int k = 0; k < 3; ++k) uvw[k] = -0.6 + 2.2 * uvw[k];
                break;
            case 1: uvw[axis] = (upper ? 1.0 : 0.0) + (unit(rng) - 0.5) * 12 * kTauF; break;
            case 2: {
                const double depth = kTauF * std::pow(0.5 / kTauF, unit(rng));
                uvw[axis] = upper ? 1 + depth : -depth;
                break;
            }
            default: break;  // 3: replaced below; 4: inside
        }
        Vec3d p = test::trilinear(c, uvw);
        if (n % 5 == 3)
            for (int k = 0; k < 3; ++k) p[k] = lo[k] - grow[k] + (hi[k] - lo[k] + 2 * grow[k]) * unit(rng);
        out.push_back(test::to_float(p));
    }
    return out;
}

struct ExitStats {
    std::size_t calls = 0, verdict_changes = 0, uvw_changes = 0;
    std::size_t full_not_converged = 0, not_converged = 0, early = 0, decided_where_full_gave_up = 0;
    std::size_t float_checked = 0, float_disagrees = 0;  // float against double, away from faces
};

// One point in one cell: the default mode and kNewtonOnly against kFullIterations, in T.
template <class T>
void compare_modes(const std::array<Vec3d, 8>& c, Vec3f pf, ExitStats& s) {
    const auto ct = corners_as<T>(c);
    const Vec3<T> p{T(pf.x), T(pf.y), T(pf.z)};
    const HexLocation<T> full = locate_in_hex(ct, p, HexMode::kFullIterations);
    const HexLocation<T> early = locate_in_hex(ct, p);
    const HexLocation<T> walk = locate_in_hex(ct, p, HexMode::kNewtonOnly);
    ++s.calls;
    // Every point Newton accepts lies in the grown box, and the accepting path runs the same
    // arithmetic in every mode: the three verdicts agree on every call, not only where the full
    // iterations converged, and an accepted point has the same (u, v, w) and iteration count.
    if (early.inside != full.inside || walk.inside != full.inside) ++s.verdict_changes;
    if (full.inside && !(early.uvw == full.uvw && walk.uvw == full.uvw && early.iterations == full.iterations))
        ++s.uvw_changes;
    s.full_not_converged += !full.converged;
    s.not_converged += !early.converged;
    s.early += early.outcome == HexOutcome::kOutsideEarly;
    if (!full.converged && early.outcome == HexOutcome::kOutsideEarly) ++s.decided_where_full_gave_up;
}

// The float verdict (default mode) against the double predicate without early exits, where
// that one converged at parameters more than 4τ (float's τ) from every face, in cells the float
// predicate resolves (test::resolvable).
void compare_float_to_double(const std::array<Vec3d, 8>& c, Vec3f pf, ExitStats& s) {
    const HexLocation<double> ref = locate_in_hex(c, Vec3d{pf.x, pf.y, pf.z}, HexMode::kFullIterations);
    if (ref.outcome != HexOutcome::kInside && ref.outcome != HexOutcome::kOutsideConverged) return;
    const Vec3d u = ref.uvw;
    const double margin = std::min({u.x, u.y, u.z, 1 - u.x, 1 - u.y, 1 - u.z});
    if (std::abs(margin) <= 4 * kTauF) return;
    ++s.float_checked;
    if (locate_in_hex(corners_as<float>(c), pf).inside != (margin > 0)) ++s.float_disagrees;
}

ExitStats check_mesh(const std::string& name, const CellMesh& mesh, std::size_t stride, std::size_t points_per_cell) {
    const std::vector<CellBounds<float>> bounds = compute_stored_bounds(mesh.view(), 1);
    std::mt19937_64 rng(31);
    ExitStats f, d;
    for (std::size_t cell = 0; cell < mesh.hexes.size(); cell += stride) {
        const std::array<Vec3d, 8> c = stored_corners(mesh.view(), cell);
        const bool resolvable = test::resolvable(c, bounds[cell]);
        for (const Vec3f& p : points_around(c, points_per_cell, rng)) {
            compare_modes<float>(c, p, f);
            compare_modes<double>(c, p, d);
            if (resolvable) compare_float_to_double(c, p, f);
        }
    }
    std::printf("early exits %s: %zu calls; float: %zu early, not converged %zu -> %zu, against double %zu of %zu; "
                "double: %zu early, not converged %zu -> %zu\n",
                name.c_str(), f.calls, f.early, f.full_not_converged, f.not_converged, f.float_disagrees,
                f.float_checked, d.early, d.full_not_converged, d.not_converged);
    INFO(name);
    CHECK(f.verdict_changes == 0);
    CHECK(d.verdict_changes == 0);
    CHECK(f.uvw_changes == 0);
    CHECK(d.uvw_changes == 0);
    CHECK(f.float_disagrees == 0);
    CHECK(f.early > 0);
    CHECK(f.not_converged <= f.full_not_converged);
    CHECK(d.not_converged <= d.full_not_converged);
    return f;
}

CellMesh pump_cells(PumpPart part) {
    return make_cell_mesh(make_pump_part(part, {.scale = 0.002, .threads = 1, .fields = false}), AxisFrame{});
}

}  // namespace

TEST_CASE("predicate early exits: curved corpus cells keep every verdict and agree with double off the faces") {
    for (const auto& [name, mesh] : {std::pair{"c_shaped", corpus::c_shaped_cells()},
                                     std::pair{"twisted", corpus::twisted_cells(60, 7)},
                                     std::pair{"axis_inside", corpus::axis_inside_cells()},
                                     std::pair{"seam_hair", corpus::seam_hair_cells()}}) {
        const ExitStats s = check_mesh(name, mesh, 1, 3000);
        CHECK(s.decided_where_full_gave_up > 0);
        CHECK(s.not_converged * 10 <= s.full_not_converged);
    }
}

TEST_CASE("predicate early exits: extreme corpus cells keep every verdict") {
    for (const auto& [name, mesh] : {std::pair{"needle_pancake", corpus::needle_pancake_cells()},
                                     std::pair{"tiny_far", corpus::tiny_far_cells()},
                                     std::pair{"huge", corpus::huge_cells()},
                                     std::pair{"degenerate_inverted", corpus::degenerate_inverted_cells()}})
        check_mesh(name, mesh, 1, 3000);
}

TEST_CASE("predicate early exits: pump cells keep every verdict, and not converged becomes rare") {
    for (PumpPart part : {PumpPart::diffuser, PumpPart::inlet, PumpPart::rotor}) {
        const CellMesh mesh = pump_cells(part);
        const ExitStats s = check_mesh(std::string(pump_part_name(part)), mesh, 7, 200);
        CHECK(s.full_not_converged > s.calls / 50);
        CHECK(s.not_converged * 2000 <= s.calls);
    }
}

TEST_CASE("predicate early exits: an outside verdict's uvw names the face the point lies beyond") {
    const CellMesh pump = pump_cells(PumpPart::inlet);
    std::vector<std::array<Vec3d, 8>> cells = {
        corpus::box_cell({1, 2, 3}, {2, 3.5, 4}),
        corpus::sector_cell(1, 1.3, 0.2, 0.5, 0, 0.4),
        stored_corners(corpus::twisted_cells(3, 7).view(), 1),
        stored_corners(pump.view(), 0),
        stored_corners(pump.view(), pump.hexes.size() / 2),
    };
    // Far beyond a face only where the cell's trilinear extension does not fold back: the
    // straight box and sector; the others within a fifth of a cell.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(0.1, 0.9);
    std::size_t checked = 0, early = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const auto cf = corners_as<float>(cells[i]);
        const double deepest = i < 2 ? 2.0 : 0.2;
        for (int face = 0; face < 6; ++face) {
            const int axis = 2 - face / 2;  // kHexFaces: w = 0, w = 1, v = 0, v = 1, u = 0, u = 1
            const bool upper = face % 2 != 0;
            for (int n = 0; n < 60; ++n) {
                Vec3d uvw{unit(rng), unit(rng), unit(rng)};
                const double depth = 20 * kTauF * std::pow(deepest / (20 * kTauF), n / 59.0);
                uvw[axis] = upper ? 1 + depth : -depth;
                const Vec3f p = test::to_float(test::trilinear(cells[i], uvw));
                const HexLocation<float> loc = locate_in_hex(cf, p, HexMode::kNewtonOnly);
                INFO("cell " << i << " face " << face << " depth " << depth);
                REQUIRE((loc.outcome == HexOutcome::kOutsideConverged || loc.outcome == HexOutcome::kOutsideEarly));
                CHECK(gpu::hex_exit_face(loc.uvw) == static_cast<std::uint32_t>(face));
                early += loc.outcome == HexOutcome::kOutsideEarly;
                ++checked;
                // The default mode may stop at the box instead; when Newton decides, it agrees.
                const HexLocation<float> boxed = locate_in_hex(cf, p);
                CHECK(!boxed.inside);
                if (boxed.outcome != HexOutcome::kOutsideBox) CHECK(gpu::hex_exit_face(boxed.uvw) == static_cast<std::uint32_t>(face));
            }
        }
    }
    CHECK(checked == cells.size() * 6 * 60);
    CHECK(early > checked / 10);
}

TEST_CASE("predicate early exits: the locate counters split the outcomes of the cells tested") {
    const CellMesh mesh = corpus::twisted_cells(20, 5);
    std::mt19937_64 rng(8);
    LocateCounters c;
    for (std::size_t cell = 0; cell < mesh.hexes.size(); ++cell)
        for (const Vec3f& p : points_around(stored_corners(mesh.view(), cell), 500, rng))
            locate_test_cell(mesh.view(), static_cast<std::uint32_t>(cell), p, c);
    CHECK(c.cells_tested == mesh.hexes.size() * 500);
    CHECK(c.cells_inside + c.cells_outside_box + c.cells_outside_newton + c.not_converged == c.cells_tested);
    CHECK(c.cells_inside > 0);
    CHECK(c.cells_outside_box > 0);
    CHECK(c.cells_outside_newton > 0);
}

}  // namespace cylacc
