// The one translation unit of cylacc_exact that includes CGAL's exact kernel.
#include "preprocess/exact/exact_bounds_check.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "format/common/error.h"
#include "format/geometry/hex.h"
#include "preprocess/bounds/cell_validity.h"

namespace cylacc {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using P2 = K::Point_2;
using P3 = K::Point_3;
using V3 = K::Vector_3;

constexpr double kEta = 1e-12;
constexpr double kTwoPi = 2 * std::numbers::pi;

bool origin_in_closed_triangle(const P2& a, const P2& b, const P2& c) {
    const P2 o(0, 0);
    if (CGAL::collinear(a, b, c)) {
        return K::Segment_2(a, b).has_on(o) || K::Segment_2(b, c).has_on(o) || K::Segment_2(c, a).has_on(o) ||
               (a == o);
    }
    return K::Triangle_2(a, b, c).bounded_side(o) != CGAL::ON_UNBOUNDED_SIDE;
}

template <std::size_t N>
bool origin_in_hull(const std::array<P2, N>& p) {
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t j = i + 1; j < N; ++j)
            for (std::size_t k = j + 1; k < N; ++k)
                if (origin_in_closed_triangle(p[i], p[j], p[k])) return true;
    return false;
}

P2 direction(double theta) { return P2(std::cos(theta), std::sin(theta)); }

// Direction of c within the counter-clockwise arc [lo, hi] (radians, hi − lo < 2π), tested
// with exact orientations against the rational directions of lo and hi.
bool in_arc(double lo, double hi, const P2& c) {
    if (hi - lo >= kTwoPi) return true;
    if (hi < lo) return false;
    const P2 o(0, 0);
    const P2 dlo = direction(lo), dhi = direction(hi);
    if (hi - lo <= std::numbers::pi)
        return CGAL::orientation(o, dlo, c) != CGAL::RIGHT_TURN && CGAL::orientation(o, c, dhi) != CGAL::RIGHT_TURN;
    // Outside iff strictly inside the complementary arc (hi, lo + 2π), which is below π.
    return !(CGAL::orientation(o, dhi, c) == CGAL::LEFT_TURN && CGAL::orientation(o, c, dlo) == CGAL::LEFT_TURN);
}

enum class ArcVerdict { kInside, kOutside, kUndecided };

ArcVerdict corner_in_boxes(const CellBounds<float>& b, const P2& c) {
    bool maybe = false;
    for (int i = 0; i < b.cyl_count; ++i) {
        const double lo = b.cyl[i].theta_min, hi = b.cyl[i].theta_max;
        if (hi - lo >= kTwoPi - 2e-7 && lo <= 0) return ArcVerdict::kInside;  // the full circle
        if (hi - lo > 2 * kEta && in_arc(lo + kEta, hi - kEta, c)) return ArcVerdict::kInside;
        if (in_arc(lo - kEta, hi + kEta, c)) maybe = true;
    }
    return maybe ? ArcVerdict::kUndecided : ArcVerdict::kOutside;
}

// A cell's corners three ways: exact 3D points for the Jacobian, exact projections onto the
// plane normal to the axis for r and θ, and the stored floats for the box and h, whose
// comparisons are exact as they stand.
struct Corners {
    std::array<P3, 8> c3;
    std::array<P2, 8> c2;
    std::array<Vec3d, 8> cd;  // as stored, exactly (stored_corners: hi, or hi + lo for a cell in double)
};

Corners corners_of(const CellMeshView& mesh, std::size_t cell) {
    const Hex& hex = mesh.hexes[cell];
    Corners c;
    for (int i = 0; i < 8; ++i)
        if (hex[i] >= mesh.positions.size())
            throw InputError("cell mesh", "cell " + std::to_string(cell) + " refers to vertex " +
                                              std::to_string(hex[i]) + " of " +
                                              std::to_string(mesh.positions.size()));
    c.cd = stored_corners(mesh, cell);
    for (int i = 0; i < 8; ++i) {
        c.c3[i] = P3(c.cd[i].x, c.cd[i].y, c.cd[i].z);
        c.c2[i] = P2(c.cd[i].x, c.cd[i].y);
    }
    return c;
}

// The Cartesian box and every cylindrical box's h range hold the corners; counts each failure.
bool box_and_h_hold(const std::array<Vec3d, 8>& cd, const CellBounds<float>& b, ExactCheckReport& report) {
    bool box_ok = true, h_ok = true;
    for (const Vec3d& p : cd) {
        box_ok = box_ok && p.x >= b.box.lo.x && p.x <= b.box.hi.x && p.y >= b.box.lo.y && p.y <= b.box.hi.y &&
                 p.z >= b.box.lo.z && p.z <= b.box.hi.z;
        for (int i = 0; i < b.cyl_count; ++i) h_ok = h_ok && p.z >= b.cyl[i].h_min && p.z <= b.cyl[i].h_max;
    }
    if (!box_ok) ++report.box_violations;
    if (!h_ok) ++report.h_violations;
    return box_ok && h_ok;
}

// The cell's validity decided in exact arithmetic: the Bernstein certificate of
// preprocess/bounds/cell_validity.h with every sign certain. CGAL's intervals decide what they
// can (a sign they give is the exact sign), its exact rationals the rest; the bake's own
// floating-point filter is not used here.
CellValidity exact_validity(const std::array<Vec3d, 8>& c) {
    std::array<std::array<double, 3>, 8> d;
    for (int i = 0; i < 8; ++i) d[i] = {c[i].x, c[i].y, c[i].z};
    if (const CellValidity v = certify_validity_by_intervals(d); v != CellValidity::kUndecided) return v;
    using Q = CGAL::Exact_rational;
    std::array<std::array<Q, 3>, 8> corners;
    for (int i = 0; i < 8; ++i) corners[i] = {Q(c[i].x), Q(c[i].y), Q(c[i].z)};
    return certify_validity<Q>(corners, [](const Q& x) { return int(CGAL::sign(x)); });
}

struct AxisDistance {
    bool on_axis = false;
    FT r_min2 = -1;
};

// Axis decision and r_min² over the boundary segments of the projected hulls: of each face, or of
// all 8 corners where the cell is inverted or degenerate, as the bounds are (docs/DESIGN.md §1.5).
AxisDistance axis_distance(const std::array<P2, 8>& c2, bool whole_hull) {
    AxisDistance d;
    const P2 o(0, 0);
    const auto visit = [&](const P2& a, const P2& bb) {
        const FT d2 = a == bb ? CGAL::squared_distance(o, a) : CGAL::squared_distance(o, K::Segment_2(a, bb));
        if (d.r_min2 < 0 || d2 < d.r_min2) d.r_min2 = d2;
    };
    if (whole_hull) {
        d.on_axis = origin_in_hull(c2);
        for (int i = 0; i < 8; ++i)
            for (int j = i + 1; j < 8; ++j) visit(c2[i], c2[j]);
    } else {
        for (const auto& f : kHexFaces) {
            const std::array<P2, 4> q{c2[f[0]], c2[f[1]], c2[f[2]], c2[f[3]]};
            d.on_axis = d.on_axis || origin_in_hull(q);
            for (int i = 0; i < 4; ++i)
                for (int j = i + 1; j < 4; ++j) visit(q[i], q[j]);
        }
    }
    return d;
}

// Every stored r_max is at least the largest corner radius, compared squared and exactly.
bool r_max_holds(const std::array<P2, 8>& c2, const CellBounds<float>& b) {
    const P2 o(0, 0);
    FT r_max2 = 0;
    for (const P2& p : c2) r_max2 = CGAL::max(r_max2, CGAL::squared_distance(o, p));
    bool ok = true;
    for (int i = 0; i < b.cyl_count; ++i) {
        const FT stored_max = b.cyl[i].r_max;
        ok = ok && stored_max >= 0 && stored_max * stored_max >= r_max2;
    }
    return ok;
}

bool r_min_holds(const FT& r_min2, const CellBounds<float>& b) {
    bool ok = true;
    for (int i = 0; i < b.cyl_count; ++i) {
        const FT stored_min = b.cyl[i].r_min;
        if (b.cyl[i].r_min > 0 && stored_min * stored_min > r_min2) ok = false;
    }
    return ok;
}

struct SlackSum {
    double sum = 0;
    std::size_t count = 0;
};

// How much tighter r_min could be, relative to the exact value; the worst and the mean are
// reported, a measure of the bounds' quality rather than their correctness.
void record_r_min_slack(const FT& r_min2, const CellBounds<float>& b, std::size_t cell, ExactCheckReport& report,
                        SlackSum& slack) {
    const double exact_r_min = std::sqrt(CGAL::to_double(r_min2));
    if (!(exact_r_min > 0)) return;
    const double s = (exact_r_min - b.cyl[0].r_min) / exact_r_min;
    slack.sum += s;
    ++slack.count;
    if (s > report.worst_r_min_slack) {
        report.worst_r_min_slack = s;
        report.worst_r_min_cell = cell;
    }
}

// No corner direction is certified outside every stored θ range; undecided corners are counted.
bool theta_holds(const std::array<P2, 8>& c2, const CellBounds<float>& b, ExactCheckReport& report) {
    bool ok = true;
    for (const P2& p : c2) {
        const ArcVerdict v = corner_in_boxes(b, p);
        if (v == ArcVerdict::kOutside) ok = false;
        if (v == ArcVerdict::kUndecided) ++report.theta_undecided;
    }
    return ok;
}

// Checks one cell against its stored bounds, counting each failure in `report`; true if any.
bool cell_violates(const CellMeshView& mesh, std::size_t cell, const CellBounds<float>& b, ExactCheckReport& report,
                   SlackSum& slack) {
    const Corners c = corners_of(mesh, cell);
    ++report.cells_checked;
    bool bad = !box_and_h_hold(c.cd, b, report);

    const CellValidity validity = exact_validity(c.cd);
    const bool inverted = validity != CellValidity::kValid;
    report.invalid_cells += validity == CellValidity::kInvalid;
    report.undecided_cells += validity == CellValidity::kUndecided;
    if (inverted) {
        ++report.inverted_cells;
        if (!(b.flags & kCellInverted)) ++report.inverted_unflagged;
    }
    const AxisDistance d = axis_distance(c.c2, inverted || (b.flags & (kCellInverted | kCellDegenerate)) != 0);
    const bool r_max_ok = r_max_holds(c.c2, b);
    if (!r_max_ok) ++report.r_max_violations;
    if (d.on_axis) {
        // The axis meets the cell: only r_min = 0 over the full circle bounds it.
        ++report.axis_cells;
        const bool full = b.cyl[0].r_min == 0 && b.cyl[0].theta_min == 0 && b.cyl[0].theta_max >= kTwoPi;
        if (!full) ++report.axis_violations;
        return bad || !full || !r_max_ok;
    }
    const bool r_min_ok = r_min_holds(d.r_min2, b);
    if (!r_min_ok) ++report.r_min_violations;
    record_r_min_slack(d.r_min2, b, cell, report, slack);
    const bool theta_ok = theta_holds(c.c2, b, report);
    if (!theta_ok) ++report.theta_violations;
    return bad || !theta_ok || !r_min_ok || !r_max_ok;
}

}  // namespace

ExactCheckReport check_bounds_exact(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds,
                                    const ExactCheckConfig& config) {
    if (bounds.size() != mesh.hexes.size())
        throw InputError("cell mesh", "has " + std::to_string(mesh.hexes.size()) + " cells but " +
                                          std::to_string(bounds.size()) + " bounds");
    const auto start = std::chrono::steady_clock::now();
    ExactCheckReport report;
    const std::size_t cells = mesh.hexes.size();
    const std::size_t sample = config.max_cells == 0 ? cells : std::min(cells, config.max_cells);
    SlackSum slack;
    for (std::size_t s = 0; s < sample; ++s) {
        const std::size_t cell = sample == cells ? s : s * cells / sample;
        if (cell_violates(mesh, cell, bounds[cell], report, slack)) {
            ++report.violations;
            if (report.violating_cells.size() < config.max_listed) report.violating_cells.push_back(cell);
        }
    }
    report.mean_r_min_slack = slack.count ? slack.sum / static_cast<double>(slack.count) : 0;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.seconds_per_cell = report.cells_checked ? report.seconds / static_cast<double>(report.cells_checked) : 0;
    return report;
}

}  // namespace cylacc
