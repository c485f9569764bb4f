#pragma once
// Which space a scene's structures should work in (`--structures auto`). The work of locating a
// sample grows with the number of stored boxes that hold it: a grid leaf references every box
// that overlaps it, a BVH descends into every node whose box holds the point, and each held box
// costs a predicate call that fails for all but one cell. So the figure of merit is the expected
// number of boxes holding a point drawn uniformly from the mesh: the sum of the boxes' volumes
// over the mesh's volume (1 for boxes that fit their cells exactly). It is measured, not guessed:
// a Cartesian-aligned mesh has tight AABBs and loose wedges, a mesh turned about its axis the
// reverse. A cylindrical box's volume is its physical one, (r_max² − r_min²)/2 · Δθ · Δh.
#include <span>

#include "format/archive/structure_kind.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"

namespace cylacc {

struct SpaceChoice {
    double cartesian_boxes_per_point = 0;    // Σ AABB volumes / mesh volume
    double cylindrical_boxes_per_point = 0;  // Σ cylindrical box volumes / mesh volume
    StructureSpace space = StructureSpace::kCylindrical;  // the smaller; cylindrical on a tie
};

// From the stored bounds of `mesh`'s cells. A mesh of zero volume (every cell degenerate) chooses
// cylindrical, the paper's space, with both figures 0.
SpaceChoice choose_structure_space(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds);

}  // namespace cylacc
