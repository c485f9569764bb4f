#include "preprocess/structures/cartesian_grid_builder.h"

#include "preprocess/structures/two_level_grid_builder.h"

namespace cylacc {

TwoLevelGrid build_cartesian_grid(std::span<const CellBounds<float>> bounds,
                                  const CartesianGridConfig& config) {
    return build_two_level_grid(bounds, StructureSpace::kCartesian,
                                {config.lambda1, config.lambda2, config.max_top_cells,
                                 config.max_leaf_cells_per_top_cell, config.threads});
}

}  // namespace cylacc
