#pragma once
// The Cartesian BVH over the cells' AABBs (the paper's section 5): binned SAH over the box
// centroids with surface area 2(dx·dy + dx·dz + dy·dz).
#include <cstdint>
#include <span>

#include "format/cell_bounds.h"
#include "preprocess/structures/bvh.h"

namespace cylacc {

struct CartesianBvhConfig {
    std::uint32_t max_leaf_size = 1;  // cells per leaf; the paper uses one
    std::uint32_t bins = 32;          // SAH candidate planes per axis and node, 2..256
    unsigned threads = 0;             // 0: all hardware threads
    std::uint32_t parallel_subtree_min = 1u << 14;  // smaller subtrees stay on their thread
};

Bvh build_cartesian_bvh(std::span<const CellBounds<float>> bounds, const CartesianBvhConfig& config = {});

}  // namespace cylacc
