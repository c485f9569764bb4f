#pragma once
// The axis frame of an archive: origin o and orthonormal basis (e1, e2, e3), e3 the axis of
// rotation. Positions are stored in this frame, p' = Rᵀ(p − o) computed in double, so that a
// mesh far from the world origin keeps its float32 precision. Cylindrical coordinates are
// taken in this frame: r = sqrt(x² + y²), θ = atan2(y, x) in [0, 2π), h = z.
#include <cmath>
#include <string>

#include "format/geometry/vec3.h"

namespace cylacc {

struct AxisFrame {
    Vec3d origin{0, 0, 0};
    Vec3d e1{1, 0, 0};
    Vec3d e2{0, 1, 0};
    Vec3d e3{0, 0, 1};

    Vec3d to_local(Vec3d p) const {
        const Vec3d d = p - origin;
        return {dot(d, e1), dot(d, e2), dot(d, e3)};
    }
    Vec3d to_world(Vec3d q) const { return origin + q.x * e1 + q.y * e2 + q.z * e3; }
    friend bool operator==(const AxisFrame&, const AxisFrame&) = default;
};

// The frame with axis through `origin` along `direction` (any non-zero length). e1 is the
// world axis least aligned with the direction, made orthogonal, so the default z axis gives
// the identity frame. Returns false if the direction is zero or not finite.
bool make_axis_frame(Vec3d origin, Vec3d direction, AxisFrame& frame);

// Parses "ox,oy,oz,dx,dy,dz" (the --axis option). Throws InputError naming `option` on error.
AxisFrame parse_axis_option(const std::string& text, const std::string& option = "--axis");

}  // namespace cylacc
