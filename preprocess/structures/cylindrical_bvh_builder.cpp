#include "preprocess/structures/cylindrical_bvh_builder.h"

#include "preprocess/structures/binned_sah_builder.h"

namespace cylacc {

Bvh build_cylindrical_bvh(std::span<const CellBounds<float>> bounds,
                          const CylindricalBvhConfig& config) {
    return build_binned_sah_bvh(bounds, StructureSpace::kCylindrical,
                                {config.max_leaf_size, config.bins, config.threads,
                                 config.parallel_subtree_min});
}

}  // namespace cylacc
