#pragma once
// The error model of cylacc, in one place: how the stored float32 bounds of a cell are made
// from its exact bounds so that every point the float predicate accepts, converted to
// (r, θ, h) the way the shader converts it, lies inside them.
//
// Notation: u = 2^-24; c_i the cell's corners (float32 positions, taken exactly as doubles);
// S the largest extent of their AABB; L_u, L_v, L_w the longest of the four edges in each
// parametric direction; τ, ε the float predicate's kTau and kConverge (format/geometry/hex_predicate.h).
//
// 1. What the float predicate accepts. It accepts p when, for some (u,v,w) ∈ [−τ, 1+τ]³,
//    ‖fl(Σ N_i q_i) − fl(p − c_0)‖∞ ≤ ε·S with q_i = fl(c_i − c_0). Each rounding is bounded:
//    |q_i − (c_i − c_0)| ≤ u·S and |fl(p − c_0) − (p − c_0)| ≤ u·(1 + m)·S per coordinate
//    (m the reject margin, p passed the box test), Σ|N_i| ≤ (1+2τ)³, and the nodal sum with
//    its weights costs ≤ 12 ULP of S. Hence p is within √3·(ε + 32u)·S (Euclidean, with room
//    to spare for a GPU's contraction of mul+add) of X(u,v,w), the exact trilinear map.
// 2. X(u,v,w) for (u,v,w) ∈ [−τ, 1+τ]³ is within τ·(1+2τ)²·(L_u + L_v + L_w) of X at the
//    clamped parameters, a point of the cell: ∂X/∂u is a blend of the four u-edges with
//    weights of absolute sum ≤ (1+2τ)², and the clamp moves each parameter by at most τ.
//    So every accepted p lies within  d = τ(1+2τ)²(L_u+L_v+L_w) + √3(ε + 32u)S  of the
//    cell (accepted_distance, which adds 1%).
// 3. From a distance to the bounds. With ρ the exact r_min and [θa, θb] the exact angular
//    range of the cell: |p| ∈ [ρ − d, r_max + d]; h and each Cartesian coordinate move by
//    ≤ d; and if d < ρ, the direction of p is within asin(d/ρ) of the cell's range.
// 4. The shader's conversion. cyl_radius is within kCylRadiusRelError·r + kCylRadiusAbsError
//    of |p|, cyl_atan2 within kCylAtan2MaxError of the angle (circularly); h = z exactly.
// 5. The exact bounds themselves are computed in double (preprocess/bounds): their error, a
//    few 1e-16 relative, is covered by kDoubleSlack.
// 6. Storage: everything grown by the above, then rounded outward to float (round_down,
//    round_up). θ: an interval that reaches within 2·kCylAtan2MaxError of 2π splits into
//    [θ_lo, kCylTwoPiF] and [0, θ_hi − 2π] (kCellCrossesSeam); one whose padding covers the
//    circle, or a cell with d ≥ 0.9ρ (too close to the axis for an angular bound to pay), gets
//    r_min = 0 and the full circle [0, kCylTwoPiF]. The flags kCellOnAxis, kCellInverted and
//    kCellDegenerate describe the exact cell and are copied; kCellCrossesSeam describes the
//    stored boxes.
// 7. Two-float positions (format/geometry/cell_mesh.h). The corners are hi + lo, exact in double,
//    and the predicate runs in double (TwoFloatPredicateTraits: τ = 2^-20, ε = 2^-24, u = 2^-53)
//    on them and on the point's hi + lo: steps 1 and 2 hold with those constants. The structures
//    see the point's hi alone, at most σ/2 per coordinate from the point, σ = point_spacing
//    (a point given in float32 has lo = 0 and is exact; one given in double is not): the stored
//    boxes are grown by √3·σ/2 more (store_cell_bounds).
#include <array>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/cylindrical.h"
#include "format/geometry/vec3.h"

namespace cylacc {

struct CellErrorScale {
    double edge_sum = 0;  // L_u + L_v + L_w
    double extent = 0;    // S, the largest extent of the corners' AABB
    // Two-float positions (format/geometry/cell_mesh.h): 2^-23 · (max |corner coordinate| + S), at
    // least the float32 spacing of every coordinate within S of the cell. 0 for positions stored
    // as float32 alone, whose predicate runs in float. Step 7 says what it changes.
    double point_spacing = 0;
};

// Largest |coordinate| a stored position may have (in the axis frame). The float predicate
// forms products of three coordinate differences (its Jacobian determinant, up to ≈ 8·S³),
// which must stay below FLT_MAX ≈ 2^128; with |x| ≤ 2^40, S ≤ 2^41 and 8·S³ ≤ 2^126, and
// r² ≤ 2^81. make_cell_mesh and compute_stored_bounds reject anything beyond.
inline constexpr double kMaxCoordinate = 0x1p40;

// Relative error of the double computations of the exact bounds (step 5).
inline constexpr double kDoubleSlack = 1e-13;

// two_float: the cell's positions are stored as hi + lo (step 7).
CellErrorScale cell_error_scale(const std::array<Vec3d, 8>& corners, bool two_float = false);

// d of step 2: every point the float predicate accepts lies within this distance of the cell.
double accepted_distance(const CellErrorScale& scale);

// The float32 bounds the archive stores for a cell with these exact bounds.
CellBounds<float> store_cell_bounds(const CellBounds<double>& exact_bounds, const CellErrorScale& scale);

// Nearest float at or below / at or above x.
float round_down(double x);
float round_up(double x);

inline bool contains(const CylBox<float>& box, const Cyl<float>& c) {
    return c.r >= box.r_min && c.r <= box.r_max && c.theta >= box.theta_min && c.theta <= box.theta_max &&
           c.h >= box.h_min && c.h <= box.h_max;
}
inline bool contains(const Aabb<float>& box, Vec3f p) {
    return p.x >= box.lo.x && p.x <= box.hi.x && p.y >= box.lo.y && p.y <= box.hi.y && p.z >= box.lo.z &&
           p.z <= box.hi.z;
}
// Inside one of the stored cylindrical boxes, with p converted the shader's way.
inline bool cyl_bounds_contain(const CellBounds<float>& bounds, Vec3f p) {
    const Cyl<float> c = to_cylindrical(p);
    for (int i = 0; i < bounds.cyl_count; ++i)
        if (contains(bounds.cyl[i], c)) return true;
    return false;
}

}  // namespace cylacc
