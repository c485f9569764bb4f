#pragma once
// An owned two-level grid (format/geometry/grid_layout.h): what the grid builders return and the
// archive writer stores section by section.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "format/geometry/grid_layout.h"

namespace cylacc {

struct TwoLevelGrid {
    GridHeader header;
    std::vector<GridTopCell> top;
    std::vector<GridLeaf> leaves;
    std::vector<std::uint32_t> refs;
    std::size_t source_cells = 0;  // mesh cells the grid was built over
    double build_seconds = 0.0;

    GridView view() const { return {header, top, leaves, refs}; }
    std::size_t bytes() const {
        return sizeof(GridHeader) + top.size() * sizeof(GridTopCell) +
               leaves.size() * sizeof(GridLeaf) + refs.size() * sizeof(std::uint32_t);
    }
};

}  // namespace cylacc
