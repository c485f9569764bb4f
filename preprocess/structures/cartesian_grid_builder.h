#pragma once
// The two-level Cartesian grid over the cells' AABBs (Kalojanov et al. 2011; the paper's
// section 4 and eq. (1)): the baseline the cylindrical grid is measured against.
#include <cstdint>
#include <span>

#include "format/cell_bounds.h"
#include "preprocess/structures/two_level_grid.h"

namespace cylacc {

struct CartesianGridConfig {
    double lambda1 = 1.0 / 16.0;  // top-grid density, cells per mesh cell (Kalojanov; the paper)
    double lambda2 = 4.0;         // second-level density per top cell (the paper's Table 2)
    std::uint64_t max_top_cells = 1u << 24;                // bounds memory on hostile extents
    std::uint64_t max_leaf_cells_per_top_cell = 1u << 18;  // likewise, per top cell
    unsigned threads = 0;                                  // 0: all hardware threads
};

TwoLevelGrid build_cartesian_grid(std::span<const CellBounds<float>> bounds,
                                  const CartesianGridConfig& config = {});

}  // namespace cylacc
