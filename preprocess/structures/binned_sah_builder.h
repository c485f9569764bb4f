#pragma once
// The engine both BVH builders share: top-down binned SAH over the centroids of the cells'
// boxes (Wald 2007, "On fast construction of SAH-based bounding volume hierarchies"), the
// paper's section 5. The Cartesian and cylindrical BVHs differ only in their boxes and in the
// surface area the heuristic weighs them by (preprocess/structures/structure_boxes.h).
//
// Nodes come out in depth-first order with the left child next to its parent. The two cores
// share the work by handing whole subtrees to a second thread while one is free; each thread
// appends to its own node array and the arrays are spliced afterwards, so nothing is
// allocated per node.
#include <cstdint>
#include <span>

#include "format/cell_bounds.h"
#include "format/grid_layout.h"
#include "preprocess/structures/bvh.h"

namespace cylacc {

struct BinnedSahParams {
    std::uint32_t max_leaf_size = 1;
    std::uint32_t bins = 32;
    unsigned threads = 0;
    std::uint32_t parallel_subtree_min = 1u << 14;
};

// Throws InputError("bvh", ...) if the boxes would not fit 32-bit indices.
Bvh build_binned_sah_bvh(std::span<const CellBounds<float>> bounds, StructureSpace space,
                         const BinnedSahParams& params);

}  // namespace cylacc
