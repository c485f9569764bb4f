#pragma once
// Bounds of hexahedral cells in the axis frame, exact where they can be and conservative
// always (docs/DESIGN.md §2.1), and their float32 storage form (format/geometry/error_model.h).
#include <array>
#include <vector>

#include "format/geometry/axis_frame.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/vec3.h"
#include "preprocess/bounds/cell_validity.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

// Exact bounds of the trilinear cell with these corners (VTK order):
//  - AABB, h range and r_max from the corners (the cell lies in their convex hull).
//  - Axis cells: the origin of the XY plane in some face hull F_k (for inverted or degenerate
//    cells: in the hull of all 8 projected corners), decided by exact predicates → r_min = 0,
//    θ = [0, 2π], kCellOnAxis.
//  - Otherwise r_min = min_k dist(0, F_k), the minimum over the 12 edges and the 12 face
//    diagonals (each hull's boundary is among the segments between its corners; a diagonal of
//    a convex face lies inside it and never lowers the minimum); θ by the edge walk from
//    corner 0 accumulating principal angle differences; past 2π → two boxes [θ_lo, 2π] and
//    [0, θ_hi − 2π], kCellCrossesSeam.
// The predicates are exact for corners that are float32 values (the stored positions); the
// distances and angles are double, within kDoubleSlack.
CellBounds<double> compute_cell_bounds(const std::array<Vec3d, 8>& corners);

// Stored float32 bounds of every cell, computed from the stored positions taken exactly as
// doubles (stored_corners: hi, or hi + lo for two-float positions), on `threads` threads (0: all
// hardware threads). Throws InputError("cell mesh", ...) for an index out of range or a position
// that is not finite or beyond kMaxCoordinate.
std::vector<CellBounds<float>> compute_stored_bounds(const CellMeshView& mesh, unsigned threads = 0);

// The mesh as archives store it: p' = Rᵀ(p − o) in double, then rounded to float32, and with
// two_float each position's residual too (split_point). Throws InputError(mesh name, ...) naming
// the vertex for a non-finite coordinate, one whose frame coordinate exceeds kMaxCoordinate, or
// an index out of range.
CellMesh make_cell_mesh(const HexMesh& mesh, const AxisFrame& frame, bool two_float = false);

struct CellQuality {
    // Certified by the Jacobian's Bernstein coefficients (preprocess/bounds/cell_validity.h):
    // only a kValid cell is bounded by its faces' hulls.
    CellValidity validity = CellValidity::kValid;
    bool inverted = false;          // validity is not kValid: the map folds, or may (kCellInverted)
    bool nine_point_valid = false;  // the older test: no sign change over the 8 corners and centre
    bool degenerate = false;        // |volume| ≤ kDegenerateVolume · S³, or all corners coincide
    double min_jacobian = 0;        // smallest determinant over the 8 corners and the centre
    double volume = 0;              // signed, exact for the trilinear map (2×2×2 Gauss)
};
inline constexpr double kDegenerateVolume = 1e-15;

CellQuality assess_cell(const std::array<Vec3d, 8>& corners);

}  // namespace cylacc
