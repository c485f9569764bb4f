#include "format/geometry/error_model.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include "format/geometry/hex.h"
#include "format/geometry/hex_predicate.h"

namespace cylacc {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// Parametric direction of each edge of kHexEdges: 0 = u, 1 = v, 2 = w.
constexpr std::array<int, 12> kEdgeDirection = {0, 1, 0, 1, 0, 1, 0, 1, 2, 2, 2, 2};

}  // namespace

float round_down(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}

float round_up(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

CellErrorScale cell_error_scale(const std::array<Vec3d, 8>& corners, bool two_float) {
    std::array<double, 3> longest{0, 0, 0};
    for (int e = 0; e < 12; ++e) {
        const double len = length(corners[kHexEdges[e][1]] - corners[kHexEdges[e][0]]);
        longest[kEdgeDirection[e]] = std::max(longest[kEdgeDirection[e]], len);
    }
    CellErrorScale scale{longest[0] + longest[1] + longest[2], longest_side(corner_box(corners))};
    if (two_float) {
        double largest = 0;
        for (const Vec3d& c : corners) largest = std::max({largest, std::abs(c.x), std::abs(c.y), std::abs(c.z)});
        scale.point_spacing = 0x1p-23 * (largest + scale.extent);
    }
    return scale;
}

namespace {

template <class Traits>
double accepted_distance_of(const CellErrorScale& scale) {
    const double tau = Traits::kTau;
    const double eps = Traits::kConverge;
    const double u = Traits::kUnitRoundoff;
    const double parametric = tau * (1 + 2 * tau) * (1 + 2 * tau) * scale.edge_sum;
    const double physical = std::sqrt(3.0) * (eps + 32 * u) * scale.extent;
    return 1.01 * (parametric + physical);
}

}  // namespace

double accepted_distance(const CellErrorScale& scale) {
    return scale.point_spacing > 0 ? accepted_distance_of<TwoFloatPredicateTraits>(scale)
                                   : accepted_distance_of<HexPredicateTraits<float>>(scale);
}

CellBounds<float> store_cell_bounds(const CellBounds<double>& exact, const CellErrorScale& scale) {
    CellBounds<float> out;
    out.flags = exact.flags & static_cast<std::uint8_t>(kCellOnAxis | kCellInverted | kCellDegenerate);
    // Step 7: a point given in double reaches the structures as its nearest float.
    const double d = accepted_distance(scale) + 0.51 * std::sqrt(3.0) * scale.point_spacing;
    const CylBoxD& first = exact.cyl[0];
    const double r_max_exact = exact.cyl_count == 2 ? std::max(first.r_max, exact.cyl[1].r_max) : first.r_max;
    const double slack = kDoubleSlack * (r_max_exact + scale.extent);

    for (int k = 0; k < 3; ++k) {
        out.box.lo[k] = round_down(exact.box.lo[k] - d - kDoubleSlack * std::abs(exact.box.lo[k]));
        out.box.hi[k] = round_up(exact.box.hi[k] + d + kDoubleSlack * std::abs(exact.box.hi[k]));
    }

    // r and h (the same in both boxes of a seam cell).
    const double rho = first.r_min - slack;  // lower bound of the exact r_min
    const double r_lo = rho - d;
    const double r_hi = r_max_exact + slack + d;
    const double rel = kCylRadiusRelError, abs_err = kCylRadiusAbsError;
    CylBoxF base;
    base.r_min = r_lo > 0 ? std::max(0.0f, round_down(r_lo * (1 - rel) - abs_err)) : 0.0f;
    base.r_max = round_up(r_hi * (1 + rel) + abs_err);
    base.h_min = round_down(first.h_min - d - kDoubleSlack * std::abs(first.h_min));
    base.h_max = round_up(first.h_max + d + kDoubleSlack * std::abs(first.h_max));

    // θ: the exact interval, continuous across the seam.
    const double theta_a = first.theta_min;
    const double theta_b = exact.cyl_count == 2 ? exact.cyl[1].theta_max + kTwoPi : first.theta_max;
    const bool axis = (exact.flags & kCellOnAxis) != 0 || !(rho > 0) || d >= 0.9 * rho ||
                      r_lo <= 0x1p-100;
    const double atan_err = kCylAtan2MaxError;
    double pad = 0;
    if (!axis) pad = std::asin(d / rho) * (1 + 1e-12) + atan_err + kDoubleSlack * kTwoPi;
    double lo = theta_a - pad, hi = theta_b + pad;
    if (axis || hi - lo >= kTwoPi - 2 * atan_err) {
        base.r_min = 0;
        base.theta_min = 0;
        base.theta_max = kCylTwoPiF;
        out.cyl[0] = base;
        out.cyl_count = 1;
        return out;
    }
    if (lo < 0) {
        lo += kTwoPi;
        hi += kTwoPi;
    }
    if (hi < kTwoPi - 2 * atan_err) {
        base.theta_min = std::max(0.0f, round_down(lo));
        base.theta_max = std::min(kCylTwoPiF, round_up(hi));
        out.cyl[0] = base;
        out.cyl_count = 1;
        return out;
    }
    out.cyl[0] = base;
    out.cyl[0].theta_min = std::max(0.0f, round_down(lo));
    out.cyl[0].theta_max = kCylTwoPiF;
    out.cyl[1] = base;
    out.cyl[1].theta_min = 0;
    out.cyl[1].theta_max = std::min(kCylTwoPiF, round_up(std::max(0.0, hi - kTwoPi)));
    out.cyl_count = 2;
    out.flags |= kCellCrossesSeam;
    return out;
}

}  // namespace cylacc
