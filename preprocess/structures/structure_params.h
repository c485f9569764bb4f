#pragma once
// The parameters of every acceleration structure, with their defaults written once: the baker,
// the scene file, the command-line help, the benchmarks and the tests all read them from here.
#include <cstdint>

namespace cylacc {

struct StructureParams {
    // Two-level grids (Kalojanov et al. 2011; the paper's eq. (1) and (2), section 7.1).
    double lambda1 = 1.0 / 16.0;  // top-grid density: top cells per mesh cell
    double lambda2 = 4.0;         // second-level density per top cell (the paper's Table 2)
    std::uint64_t max_top_cells = 1u << 24;                // bounds memory on hostile extents
    std::uint64_t max_leaf_cells_per_top_cell = 1u << 18;  // likewise, per top cell
    // BVHs (binned SAH).
    std::uint32_t bvh_leaf_size = 1;  // boxes per leaf; the paper uses one
    std::uint32_t bvh_bins = 32;      // SAH bins per axis
    // Both.
    unsigned threads = 0;  // 0: all hardware threads
};

}  // namespace cylacc
