#include "preprocess/structures/cylindrical_grid_builder.h"

#include "preprocess/structures/two_level_grid_builder.h"

namespace cylacc {

TwoLevelGrid build_cylindrical_grid(std::span<const CellBounds<float>> bounds,
                                    const CylindricalGridConfig& config) {
    return build_two_level_grid(bounds, StructureSpace::kCylindrical,
                                {config.lambda1, config.lambda2, config.max_top_cells,
                                 config.max_leaf_cells_per_top_cell, config.threads});
}

}  // namespace cylacc
