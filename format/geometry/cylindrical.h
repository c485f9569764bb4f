#pragma once
// Cartesian (axis frame) → cylindrical (r, θ, h), the way the shader converts a sample point:
// for T = float every operation is the float operation of format/geometry/cyl_math.glsl.
#include <type_traits>

#include "format/geometry/cyl_atan2.h"
#include "format/geometry/vec3.h"

namespace cylacc {

template <class T>
struct Cyl {
    T r = 0, theta = 0, h = 0;
    friend constexpr bool operator==(const Cyl&, const Cyl&) = default;
};

template <class T>
Cyl<T> to_cylindrical(Vec3<T> p) {
    if constexpr (std::is_same_v<T, float>) {
        return {glsl::cyl_radius(p.x, p.y), glsl::cyl_atan2(p.y, p.x), p.z};
    } else {
        return {std::hypot(p.x, p.y), cyl_atan2(p.y, p.x), p.z};
    }
}

}  // namespace cylacc
