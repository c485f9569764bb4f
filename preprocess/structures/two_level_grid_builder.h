#pragma once
// The engine both grid builders share (Kalojanov et al. 2011, "Two-level grids for ray tracing
// on GPUs"): the top grid's resolution from the whole mesh, each non-empty top cell's own
// resolution from the cells it references, references placed by counting-sort passes (count,
// prefix sum, fill) so that nothing is allocated per grid cell. The Cartesian and cylindrical
// grids differ only in their coordinates and in the cell volume of the resolution formula.
#include <array>
#include <cstdint>
#include <span>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/vec3.h"
#include "preprocess/structures/structure_params.h"
#include "preprocess/structures/two_level_grid.h"

namespace cylacc {

// The resolution of a grid over the box [lo, lo + extent] holding n primitives, density λ:
// the paper's eq. (1) for Cartesian space, R_a = ⌈d_a·∛(λN/V)⌉ with V = dx·dy·dz, and eq. (2)
// for cylindrical space, where the θ resolution uses the arc length dθ·(2r+dr)/2 and
// V = dθ·(2r+dr)/2·dr·dh, r = lo.r. Each R_a is at least 1; if the product would exceed
// max_cells, the density is lowered until it does not. Zero extents count as tiny, not zero.
std::array<std::uint32_t, 3> grid_resolution(StructureSpace space, Vec3d lo, Vec3d extent,
                                             double lambda, double n, std::uint64_t max_cells);

// The grid over the cells' boxes in `space` (structure_boxes.h): a Cartesian grid over their
// AABBs, or a cylindrical one over (r, θ, h), where a cell crossing the θ seam has two boxes and
// is referenced from the grid cells of both, and a cell on the axis has the full θ range and is
// referenced from every θ cell of its r and h range. Reads lambda1, lambda2, the two caps and
// threads. Throws InputError("grid", ...) if the references would not fit 32-bit indices.
TwoLevelGrid build_two_level_grid(std::span<const CellBounds<float>> bounds, StructureSpace space,
                                  const StructureParams& params = {});

}  // namespace cylacc
