// docs/DESIGN.md §2.1: on valid twisted cells near the axis, the paper's 12-edge r_min exceeds the
// true minimum radius in some cells (a structure using it would cull samples that are
// inside); the face-hull rule never does, nor does the θ edge walk. The true minimum is
// estimated from above by dense sampling of the six bilinear faces (sampled points belong to
// the cell, so a bound above the sampled minimum is certainly wrong).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "tests/bounds/bounds_checks.h"
#include "tests/bounds/corpus.h"

namespace cylacc {

TEST_CASE("contrast: 12-edge r_min overestimates on twisted cells and the face-hull rule never does") {
    const CellMesh mesh = corpus::twisted_cells(1500, 7);
    constexpr int kSamples = 48;
    std::size_t valid = 0, edge_over = 0, hull_over = 0, theta_out = 0;
    double worst_edge_excess = 0;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const std::array<Vec3d, 8> cd = stored_corners(mesh.view(), c);
        const CellBounds<double> b = compute_cell_bounds(cd);
        if (b.flags & (kCellOnAxis | kCellInverted | kCellDegenerate)) continue;
        ++valid;
        double r12 = INFINITY;
        for (const auto& e : kHexEdges) {
            const Vec3d a = cd[e[0]], d = cd[e[1]] - cd[e[0]];
            // Independent of the builder: closest point of the projected segment, by its parameter.
            const double len2 = d.x * d.x + d.y * d.y;
            const double t = len2 > 0 ? std::clamp(-(a.x * d.x + a.y * d.y) / len2, 0.0, 1.0) : 0.0;
            r12 = std::min(r12, std::hypot(a.x + t * d.x, a.y + t * d.y));
        }
        double sampled = INFINITY;
        for (const auto& f : kHexFaces) {
            for (int i = 0; i <= kSamples; ++i)
                for (int j = 0; j <= kSamples; ++j) {
                    const double s = double(i) / kSamples, t = double(j) / kSamples;
                    const Vec3d p = (1 - s) * (1 - t) * cd[f[0]] + s * (1 - t) * cd[f[1]] + s * t * cd[f[2]] +
                                    (1 - s) * t * cd[f[3]];
                    sampled = std::min(sampled, std::hypot(p.x, p.y));
                    // θ of every sampled point inside the walked range (unwrapped across the seam).
                    double th = std::atan2(p.y, p.x);
                    if (th < 0) th += 2 * M_PI;
                    bool in = false;
                    for (int k = 0; k < b.cyl_count; ++k)
                        in = in || (th >= b.cyl[k].theta_min - 1e-12 && th <= b.cyl[k].theta_max + 1e-12);
                    if (!in) ++theta_out;
                }
        }
        if (r12 > sampled * (1 + 1e-12)) {
            ++edge_over;
            worst_edge_excess = std::max(worst_edge_excess, r12 / sampled - 1);
        }
        if (b.cyl[0].r_min > sampled * (1 + 1e-12)) ++hull_over;
    }
    std::printf("contrast: %zu valid twisted cells; 12-edge r_min above the sampled minimum in %zu (%.2f%%), "
                "worst by %.1f%%; face-hull rule in %zu; θ walk misses %zu sampled points\n",
                valid, edge_over, 100.0 * double(edge_over) / double(valid), 100 * worst_edge_excess, hull_over,
                theta_out);
    CHECK(valid > 1000);
    CHECK(edge_over > 0);
    CHECK(hull_over == 0);
    CHECK(theta_out == 0);
}

}  // namespace cylacc
