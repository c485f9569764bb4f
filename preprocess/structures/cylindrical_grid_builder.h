#pragma once
// The two-level cylindrical grid over (r, θ, h) (the paper's section 4, eq. (2), cell volume
// dθ·(2r+dr)/2·dr·dh). A cell crossing the θ seam has two cylindrical boxes and is referenced
// from the grid cells of both; a cell on the axis has the full θ range and is referenced from
// every θ cell of its r and h range.
#include <cstdint>
#include <span>

#include "format/cell_bounds.h"
#include "preprocess/structures/two_level_grid.h"

namespace cylacc {

struct CylindricalGridConfig {
    double lambda1 = 1.0 / 16.0;  // top-grid density (the paper, after Kalojanov)
    double lambda2 = 4.0;         // second-level density per top cell (the paper's Table 2)
    std::uint64_t max_top_cells = 1u << 24;                // bounds memory on hostile extents
    std::uint64_t max_leaf_cells_per_top_cell = 1u << 18;  // likewise, per top cell
    unsigned threads = 0;                                  // 0: all hardware threads
};

TwoLevelGrid build_cylindrical_grid(std::span<const CellBounds<float>> bounds,
                                    const CylindricalGridConfig& config = {});

}  // namespace cylacc
