#include "preprocess/bounds/seam_placement.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace cylacc {

AxisFrame turn_about_axis(const AxisFrame& frame, double angle) {
    // Quarter turns exactly, so that e1 and e2 only trade places and signs: a mesh aligned with
    // the frame's x and y stays aligned, and its Cartesian boxes stay tight.
    constexpr double kQuarter = std::numbers::pi / 2;
    const double quarters = angle / kQuarter;
    double c = std::cos(angle), s = std::sin(angle);
    if (quarters == std::round(quarters)) {
        const int k = static_cast<int>(std::fmod(std::fmod(quarters, 4) + 4, 4));
        c = k == 0 ? 1 : k == 2 ? -1 : 0;
        s = k == 1 ? 1 : k == 3 ? -1 : 0;
    }
    AxisFrame turned = frame;
    turned.e1 = c * frame.e1 + s * frame.e2;
    turned.e2 = c * frame.e2 - s * frame.e1;
    return turned;
}

SeamPlacement place_seam(std::span<const CellBounds<float>> bounds, const AxisFrame& frame) {
    constexpr double kTwoPi = 2 * std::numbers::pi;
    SeamPlacement out{frame, 0, 0};
    std::vector<std::pair<double, double>> arcs;  // [θ_min, θ_max] of every stored box
    arcs.reserve(bounds.size() + bounds.size() / 16);
    for (const CellBounds<float>& b : bounds) {
        if ((b.flags & kCellOnAxis) != 0) return out;  // covers the whole circle
        for (std::uint8_t k = 0; k < b.cyl_count; ++k) arcs.emplace_back(b.cyl[k].theta_min, b.cyl[k].theta_max);
    }
    if (arcs.empty()) return out;
    std::sort(arcs.begin(), arcs.end());
    // Sweep the sorted arcs; the gap before the first arc continues the one after the last.
    double covered_to = arcs.front().second;
    double widest = 0, widest_start = 0;
    for (std::size_t i = 1; i < arcs.size(); ++i) {
        if (arcs[i].first > covered_to && arcs[i].first - covered_to > widest) {
            widest = arcs[i].first - covered_to;
            widest_start = covered_to;
        }
        covered_to = std::max(covered_to, arcs[i].second);
    }
    const double wrap = arcs.front().first + kTwoPi - covered_to;
    if (wrap > widest) {
        widest = wrap;
        widest_start = covered_to;
    }
    if (!(widest >= kMinSeamGap)) return out;
    out.gap = widest;
    // The middle of the arc, or the quarter turn nearest to it where that still lies in the arc
    // with room to spare: a quarter turn keeps a Cartesian-aligned mesh aligned.
    constexpr double kQuarter = std::numbers::pi / 2;
    const double middle = widest_start + widest / 2;
    const double quarter = std::round(middle / kQuarter) * kQuarter;
    const double room = std::min(quarter - widest_start, widest_start + widest - quarter);
    out.turn = std::fmod(room >= kMinSeamGap / 2 ? quarter : middle, kTwoPi);
    out.frame = turn_about_axis(frame, out.turn);
    return out;
}

}  // namespace cylacc
