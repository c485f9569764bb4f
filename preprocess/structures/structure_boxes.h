#pragma once
// The boxes a structure builds on, in its own coordinates: a cell's AABB for the Cartesian
// structures, its one or two cylindrical boxes as (r, θ, h) for the cylindrical ones. Both
// kinds are then plain axis-aligned boxes, so the grid and BVH builders are written once.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/vec3.h"

namespace cylacc {

struct Box3f {
    Vec3f lo{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
             std::numeric_limits<float>::max()};
    Vec3f hi{std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
             std::numeric_limits<float>::lowest()};

    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    void grow(const Box3f& b) {
        lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y), std::min(lo.z, b.lo.z)};
        hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y), std::max(hi.z, b.hi.z)};
    }
    void grow(Vec3f p) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    bool contains(const Box3f& b) const {
        return lo.x <= b.lo.x && lo.y <= b.lo.y && lo.z <= b.lo.z && hi.x >= b.hi.x &&
               hi.y >= b.hi.y && hi.z >= b.hi.z;
    }
    Vec3f centroid() const { return 0.5f * (lo + hi); }
};

// Writes the cell's boxes in `space` coordinates to out[0..n) and returns n (1 or 2).
inline int structure_boxes(const CellBounds<float>& b, StructureSpace space, Box3f out[2]) {
    if (space == StructureSpace::kCartesian) {
        out[0] = {b.box.lo, b.box.hi};
        return 1;
    }
    const int n = b.cyl_count == 2 ? 2 : 1;
    for (int k = 0; k < n; ++k) {
        const CylBoxF& c = b.cyl[static_cast<std::size_t>(k)];
        out[k] = {{c.r_min, c.theta_min, c.h_min}, {c.r_max, c.theta_max, c.h_max}};
    }
    return n;
}

// Surface area of an axis-aligned box: 2(dx·dy + dx·dz + dy·dz).
inline double cartesian_area(const Box3f& b) {
    if (b.empty()) return 0.0;
    const double dx = double(b.hi.x) - b.lo.x, dy = double(b.hi.y) - b.lo.y,
                 dz = double(b.hi.z) - b.lo.z;
    return 2.0 * (dx * dy + dx * dz + dy * dz);
}

// Surface area of the cylindrical box (r, θ, h) ∈ [r, r+dr]×[θ, θ+dθ]×[h, h+dh], the paper's
// section 5: (2r+dr)(dr+dh)dθ + 2·dr·dh — two annular sectors, the inner and outer curved
// walls, and the two flat radial walls.
inline double cylindrical_area(const Box3f& b) {
    if (b.empty()) return 0.0;
    const double r = b.lo.x, dr = double(b.hi.x) - b.lo.x, dth = double(b.hi.y) - b.lo.y,
                 dh = double(b.hi.z) - b.lo.z;
    return (2.0 * r + dr) * (dr + dh) * dth + 2.0 * dr * dh;
}

inline double box_area(const Box3f& b, StructureSpace space) {
    return space == StructureSpace::kCartesian ? cartesian_area(b) : cylindrical_area(b);
}

}  // namespace cylacc
