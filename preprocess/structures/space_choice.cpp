#include "preprocess/structures/space_choice.h"

#include <cmath>

#include "preprocess/bounds/cell_bounds_builder.h"

namespace cylacc {

SpaceChoice choose_structure_space(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds) {
    double mesh_volume = 0, cartesian = 0, cylindrical = 0;
    for (std::size_t c = 0; c < bounds.size(); ++c) {
        mesh_volume += std::fabs(assess_cell(stored_corners(mesh, c)).volume);
        const AabbF& a = bounds[c].box;
        cartesian += double(a.hi.x - a.lo.x) * double(a.hi.y - a.lo.y) * double(a.hi.z - a.lo.z);
        for (std::uint8_t k = 0; k < bounds[c].cyl_count; ++k) {
            const CylBoxF& w = bounds[c].cyl[k];
            const double r0 = w.r_min, r1 = w.r_max;
            cylindrical += (r1 * r1 - r0 * r0) / 2 * double(w.theta_max - w.theta_min) * double(w.h_max - w.h_min);
        }
    }
    SpaceChoice choice;
    if (!(mesh_volume > 0)) return choice;
    choice.cartesian_boxes_per_point = cartesian / mesh_volume;
    choice.cylindrical_boxes_per_point = cylindrical / mesh_volume;
    choice.space = choice.cartesian_boxes_per_point < choice.cylindrical_boxes_per_point ? StructureSpace::kCartesian
                                                                                         : StructureSpace::kCylindrical;
    return choice;
}

}  // namespace cylacc
