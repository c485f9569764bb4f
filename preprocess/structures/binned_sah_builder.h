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
#include <span>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/grid_layout.h"
#include "preprocess/structures/bvh.h"
#include "preprocess/structures/structure_params.h"

namespace cylacc {

// The BVH over the cells' boxes in `space` (structure_boxes.h), the heuristic weighing them by
// that space's surface area: 2(dx·dy + dx·dz + dy·dz) for AABBs, (2r+dr)(dr+dh)dθ + 2·dr·dh for
// (r, θ, h) boxes. A cell crossing the θ seam is two leaves with one cell index (the paper's
// Figure 8B), so no box, and hence no node, has a wrapping θ range. Reads bvh_leaf_size,
// bvh_bins, bvh_parallel_subtree_min and threads. Throws InputError("bvh", ...) if the boxes
// would not fit 32-bit indices.
Bvh build_binned_sah_bvh(std::span<const CellBounds<float>> bounds, StructureSpace space,
                         const StructureParams& params = {});

}  // namespace cylacc
