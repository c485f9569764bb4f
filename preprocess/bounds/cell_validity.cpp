#include "preprocess/bounds/cell_validity.h"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>

namespace cylacc {

const char* validity_name(CellValidity v) {
    switch (v) {
        case CellValidity::kValid: return "valid";
        case CellValidity::kInvalid: return "invalid";
        case CellValidity::kUndecided: return "undecided";
    }
    return "?";
}

namespace {

// The filter: the 27 Bernstein coefficients of the whole cube in plain double, accepted only when
// all are farther from zero than their rounding error can reach. With S the longest side of the
// corners' box, every edge component is at most S and every column of J (a convex combination of
// four edges) at most S per component, each computed within 5ε·S (ε = 2⁻⁵³: the edge's
// subtraction and the three additions; the weights, products of 0, ½ and 1, are exact). The
// triple product, six products of three such factors, is then within about 6·3·5ε·S³ plus its own
// rounding (≈ 6·3ε·S³), under 2⁷ε·S³ = 2⁻⁴⁶·S³; each axis of the Bernstein conversion
// (b₁ = 2f₁ − (f₀ + f₂)/2) at most triples an error, so a coefficient is within 27·2⁻⁴⁶·S³ < 2⁻⁴¹·S³.
// The filter asks for 2⁻³⁶·S³, 32 times that; a cell it does not accept goes to the intervals.
constexpr double kFilterMargin = 1.0 / (1ull << 36);

int double_sign_beyond(double value, double margin) { return value > margin ? 1 : value < -margin ? -1 : kSignUnknown; }

}  // namespace

CellValidity certify_cell_validity(const std::array<std::array<double, 3>, 8>& corners) {
    double side = 0;
    for (int k = 0; k < 3; ++k) {
        double lo = corners[0][k], hi = corners[0][k];
        for (const auto& c : corners) {
            lo = std::min(lo, c[k]);
            hi = std::max(hi, c[k]);
        }
        side = std::max(side, hi - lo);
    }
    const double margin = kFilterMargin * side * side * side;
    if (margin > 0 && std::isfinite(margin)) {
        // Depth 0 only: a filter that is unsure says so, it never subdivides.
        const CellValidity filtered =
            certify_validity<double>(corners, [&](double v) { return double_sign_beyond(v, margin); }, 0);
        if (filtered != CellValidity::kUndecided) return filtered;  // certain either way
    }
    return certify_validity_by_intervals(corners);
}

CellValidity certify_validity_by_intervals(const std::array<std::array<double, 3>, 8>& corners) {
    // Under upward rounding, which Interval_nt<false> relies on the guard for.
    using Interval = CGAL::Interval_nt<false>;
    CGAL::Protect_FPU_rounding<true> upward;
    std::array<std::array<Interval, 3>, 8> bounds;
    for (int i = 0; i < 8; ++i)
        for (int k = 0; k < 3; ++k) bounds[i][k] = Interval(corners[i][k]);
    return certify_validity<Interval>(bounds, [](const Interval& v) {
        if (v.inf() > 0) return 1;
        if (v.sup() < 0) return -1;
        if (v.inf() == 0 && v.sup() == 0) return 0;
        return kSignUnknown;
    });
}

}  // namespace cylacc
