#pragma once
// Bounding volumes of one hexahedral cell, Cartesian and cylindrical, in the archive's axis
// frame. The double forms are what preprocess/bounds computes; the float forms are what the
// archive stores and the shaders test against (rounded outward and padded: see
// format/geometry/error_model.h). A cell crossing the θ seam has two cylindrical boxes with the same
// cell index; every other cell has one.
#include <array>
#include <cstdint>

#include "format/geometry/vec3.h"

namespace cylacc {

template <class T>
struct Aabb {
    Vec3<T> lo, hi;
    friend constexpr bool operator==(const Aabb&, const Aabb&) = default;
};

// A cylindrical wedge: r in [r_min, r_max], θ in [theta_min, theta_max] ⊆ [0, 2π], h in [h_min, h_max].
template <class T>
struct CylBox {
    T r_min = 0, r_max = 0, theta_min = 0, theta_max = 0, h_min = 0, h_max = 0;
    friend constexpr bool operator==(const CylBox&, const CylBox&) = default;
};

// The box of a cell's corners, and its longest side (the scale of the cell's size tolerances).
template <class T, std::size_t N>
constexpr Aabb<T> corner_box(const std::array<Vec3<T>, N>& corners) {
    Aabb<T> b{corners[0], corners[0]};
    for (const Vec3<T>& c : corners)
        for (int k = 0; k < 3; ++k) {
            b.lo[k] = c[k] < b.lo[k] ? c[k] : b.lo[k];
            b.hi[k] = b.hi[k] < c[k] ? c[k] : b.hi[k];
        }
    return b;
}

template <class T>
constexpr T longest_side(const Aabb<T>& b) {
    const T x = b.hi.x - b.lo.x, y = b.hi.y - b.lo.y, z = b.hi.z - b.lo.z;
    return x < y ? (y < z ? z : y) : (x < z ? z : x);
}

using AabbD = Aabb<double>;
using AabbF = Aabb<float>;
using CylBoxD = CylBox<double>;
using CylBoxF = CylBox<float>;

// Why a cell's bounds are what they are; the dry run and the statistics count these.
enum CellFlags : std::uint8_t {
    kCellOnAxis = 1u << 0,       // the axis meets the cell's projection: r_min = 0, θ the full circle
    kCellCrossesSeam = 1u << 1,  // θ range passes 2π: two cylindrical boxes
    kCellInverted = 1u << 2,     // not certified valid: the Jacobian changes sign in the cell, or may
    kCellDegenerate = 1u << 3,   // near-zero volume
};

template <class T>
struct CellBounds {
    Aabb<T> box;
    std::array<CylBox<T>, 2> cyl;  // cyl[1] is used only when cyl_count == 2
    std::uint8_t cyl_count = 1;
    std::uint8_t flags = 0;        // CellFlags
    friend constexpr bool operator==(const CellBounds&, const CellBounds&) = default;
};

}  // namespace cylacc
