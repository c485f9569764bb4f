#pragma once
// The cylindrical BVH over the cells' (r, θ, h) boxes (the paper's section 5): binned SAH over
// the box centroids with the cylindrical surface area (2r+dr)(dr+dh)dθ + 2·dr·dh. A cell
// crossing the θ seam is two leaves with one cell index (the paper's Figure 8B), so no box,
// and hence no node, has a wrapping θ range.
#include <cstdint>
#include <span>

#include "format/cell_bounds.h"
#include "preprocess/structures/bvh.h"

namespace cylacc {

struct CylindricalBvhConfig {
    std::uint32_t max_leaf_size = 1;  // boxes per leaf; the paper uses one
    std::uint32_t bins = 32;          // SAH candidate planes per axis and node, 2..256
    unsigned threads = 0;             // 0: all hardware threads
    std::uint32_t parallel_subtree_min = 1u << 14;  // smaller subtrees stay on their thread
};

Bvh build_cylindrical_bvh(std::span<const CellBounds<float>> bounds,
                          const CylindricalBvhConfig& config = {});

}  // namespace cylacc
