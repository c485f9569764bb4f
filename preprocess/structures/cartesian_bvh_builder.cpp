#include "preprocess/structures/cartesian_bvh_builder.h"

#include "preprocess/structures/binned_sah_builder.h"

namespace cylacc {

Bvh build_cartesian_bvh(std::span<const CellBounds<float>> bounds, const CartesianBvhConfig& config) {
    return build_binned_sah_bvh(bounds, StructureSpace::kCartesian,
                                {config.max_leaf_size, config.bins, config.threads,
                                 config.parallel_subtree_min});
}

}  // namespace cylacc
