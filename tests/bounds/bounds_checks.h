#pragma once
// The properties every corpus case must satisfy, shared by the bounds test files:
//  1. the stored float32 bounds contain the CGAL-exact bounds (zero violations);
//  2. every point the float32 predicate accepts, converted to (r, θ, h) the way the shader
//     converts it, lies inside one of its cell's stored cylindrical boxes and its AABB.
// Points are drawn where the error model is tight: just inside and just outside each face
// (within a few τ), near corners, uniformly in the cell's parameter cube, and uniformly in the
// grown AABB.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "format/geometry/error_model.h"
#include "format/geometry/hex_predicate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/exact/exact_bounds_check.h"

namespace cylacc::test {

struct PropertyStats {
    std::size_t points = 0, accepted = 0, violations = 0, aabb_violations = 0;
    std::size_t interior_points = 0, interior_rejected = 0, not_converged = 0;
    std::size_t unresolved_cells = 0, unresolved_rejected = 0;  // see resolvable()
    std::array<std::size_t, 18> iterations{};  // histogram of Newton steps of accepted points
};

inline Vec3d trilinear(const std::array<Vec3d, 8>& c, Vec3d uvw) {
    const auto n = hex_detail::trilinear_weights(uvw);
    Vec3d x{};
    for (int i = 0; i < 8; ++i) x += n[i] * c[i];
    return x;
}

inline Vec3f to_float(Vec3d p) { return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}; }

inline std::array<Vec3f, 8> float_corners(const CellMeshView& mesh, std::size_t c) {
    std::array<Vec3f, 8> out;
    for (int i = 0; i < 8; ++i) out[i] = mesh.positions[mesh.hexes[c][i]];
    return out;
}

// Cells the float predicate can resolve: valid, not thinner than 1e-3 (|volume| / S³), and
// large against the float spacing of their coordinates (2^-23·max|x| ≤ 1e-4·S). In thinner or
// coarser cells, the convergence threshold ε·S or the rounding of the point itself exceeds the
// cell's width, so interior points may be rejected; the bounds property still holds there.
inline bool resolvable(const std::array<Vec3d, 8>& c, const CellBounds<float>& b) {
    if (b.flags & (kCellInverted | kCellDegenerate)) return false;
    const CellQuality q = assess_cell(c);
    double lo[3], hi[3], m = 0;
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = c[0][k];
    for (const Vec3d& p : c)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
            m = std::max(m, std::abs(p[k]));
        }
    const double s = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    return std::abs(q.volume) >= 1e-3 * s * s * s && m * 0x1p-23 <= 1e-4 * s;
}

// Property 2 on `points_per_cell` points per cell. Interior points (uvw ∈ [0.01, 0.99]³) of
// resolvable cells must also be accepted.
inline PropertyStats check_accepted_points(const CellMeshView& mesh, const std::vector<CellBounds<float>>& bounds,
                                           std::size_t points_per_cell, std::uint64_t seed) {
    using Traits = HexPredicateTraits<float>;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0, 1);
    PropertyStats s;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const std::array<Vec3d, 8> cd = stored_corners(mesh, c);
        const std::array<Vec3f, 8> cf = float_corners(mesh, c);
        const CellBounds<float>& b = bounds[c];
        const bool valid = resolvable(cd, b);
        if (!valid) ++s.unresolved_cells;
        const double tau = Traits::kTau;
        for (std::size_t n = 0; n < points_per_cell; ++n) {
            Vec3d uvw{unit(rng), unit(rng), unit(rng)};
            const std::size_t kind = n % 5;
            bool interior = false;
            if (kind == 0) {  // on both sides of a face, within 3τ
                const int axis = static_cast<int>(n / 5 % 3);
                uvw[axis] = (n / 15 % 2 ? 1.0 : 0.0) + (unit(rng) - 0.5) * 6 * tau;
            } else if (kind == 1) {  // near a corner, within 3τ in every parameter
                for (int k = 0; k < 3; ++k) uvw[k] = (unit(rng) < 0.5 ? 0.0 : 1.0) + (unit(rng) - 0.5) * 6 * tau;
            } else if (kind == 2) {
                interior = true;
                for (int k = 0; k < 3; ++k) uvw[k] = 0.01 + 0.98 * uvw[k];
            } else if (kind == 3) {  // a wider band around the cube
                for (int k = 0; k < 3; ++k) uvw[k] = -0.05 + 1.1 * uvw[k];
            }
            Vec3d p = trilinear(cd, uvw);
            if (kind == 4) {  // uniform in the stored AABB
                for (int k = 0; k < 3; ++k) p[k] = b.box.lo[k] + (b.box.hi[k] - b.box.lo[k]) * unit(rng);
            }
            const Vec3f pf = to_float(p);
            const HexLocation<float> loc = locate_in_hex(cf, pf);
            ++s.points;
            if (interior && !valid && !loc.inside) ++s.unresolved_rejected;
            if (interior && valid) {
                ++s.interior_points;
                if (!loc.inside) ++s.interior_rejected;
                if (!loc.converged) ++s.not_converged;
            }
            if (!loc.inside) continue;
            ++s.accepted;
            ++s.iterations[static_cast<std::size_t>(std::min(loc.iterations, 17))];
            if (!cyl_bounds_contain(b, pf)) {
                if (s.violations < 5) {
                    const Cyl<float> cy = to_cylindrical(pf);
                    std::printf("violation: cell %zu point (%.9g %.9g %.9g) r %.9g θ %.9g h %.9g; box r [%.9g %.9g] θ [%.9g %.9g] h [%.9g %.9g] (%d boxes)\n",
                                c, double(pf.x), double(pf.y), double(pf.z), double(cy.r), double(cy.theta),
                                double(cy.h), double(b.cyl[0].r_min), double(b.cyl[0].r_max),
                                double(b.cyl[0].theta_min), double(b.cyl[0].theta_max), double(b.cyl[0].h_min),
                                double(b.cyl[0].h_max), b.cyl_count);
                }
                ++s.violations;
            }
            if (!contains(b.box, pf)) ++s.aabb_violations;
        }
    }
    return s;
}

inline std::string histogram_text(const PropertyStats& s) {
    std::string out;
    for (std::size_t i = 0; i < s.iterations.size(); ++i)
        if (s.iterations[i]) {
            char item[48];
            std::snprintf(item, sizeof item, " %zu:%zu", i, s.iterations[i]);
            out += item;
        }
    return out;
}

// Both properties on a whole mesh; prints one summary line the report collects.
inline ExactCheckReport check_mesh_properties(const std::string& name, const CellMesh& mesh,
                                              std::size_t points_per_cell, std::uint64_t seed = 1) {
    const std::vector<CellBounds<float>> bounds = compute_stored_bounds(mesh.view(), 1);
    const ExactCheckReport exact = check_bounds_exact(mesh.view(), bounds);
    CHECK(exact.cells_checked == mesh.hexes.size());
    CHECK(exact.violations == 0);
    CHECK(exact.box_violations == 0);
    CHECK(exact.r_min_violations == 0);
    CHECK(exact.r_max_violations == 0);
    CHECK(exact.h_violations == 0);
    CHECK(exact.theta_violations == 0);
    CHECK(exact.axis_violations == 0);
    CHECK(exact.theta_undecided == 0);
    CHECK(exact.inverted_unflagged == 0);
    const PropertyStats s = check_accepted_points(mesh.view(), bounds, points_per_cell, seed);
    CHECK(s.violations == 0);
    CHECK(s.aabb_violations == 0);
    CHECK(s.interior_rejected == 0);
    CHECK(s.not_converged == 0);
    std::printf("stats %s: cells %zu points %zu accepted %zu violations %zu aabb %zu interior %zu rejected %zu "
                "exact_violations %zu worst_rmin_slack %.3g mean_rmin_slack %.3g exact_s_per_cell %.3g "
                "axis %zu inverted %zu unresolved_cells %zu unresolved_interior_rejected %zu hist%s\n",
                name.c_str(), mesh.hexes.size(), s.points, s.accepted, s.violations, s.aabb_violations,
                s.interior_points, s.interior_rejected, exact.violations, exact.worst_r_min_slack,
                exact.mean_r_min_slack, exact.seconds_per_cell, exact.axis_cells, exact.inverted_cells,
                s.unresolved_cells, s.unresolved_rejected,
                histogram_text(s).c_str());
    return exact;
}

}  // namespace cylacc::test
