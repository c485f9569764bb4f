#pragma once
// The XY-plane geometry the cylindrical bounds rest on: whether the axis (the origin of the
// plane) lies in the convex hull of a few projected corners, and distances to segments.
#include <cmath>
#include <span>

#include "format/geometry/vec3.h"
#include "preprocess/bounds/exact_sign.h"

namespace cylacc {

struct Point2 {
    double x = 0, y = 0;
};

// Exact: the origin lies in the closed triangle abc (which may be degenerate).
inline bool origin_in_triangle(Point2 a, Point2 b, Point2 c) {
    const int s1 = sign_det2(a.x, a.y, b.x, b.y);  // a × b
    const int s2 = sign_det2(b.x, b.y, c.x, c.y);
    const int s3 = sign_det2(c.x, c.y, a.x, a.y);
    const bool nonneg = s1 >= 0 && s2 >= 0 && s3 >= 0;
    const bool nonpos = s1 <= 0 && s2 <= 0 && s3 <= 0;
    if (!nonneg && !nonpos) return false;
    if (s1 != 0 || s2 != 0 || s3 != 0) return true;
    // All three on one line through the origin: inside iff two of them are not strictly on
    // the same side of it.
    return sign_dot2(a.x, b.x, a.y, b.y) <= 0 || sign_dot2(b.x, c.x, b.y, c.y) <= 0 ||
           sign_dot2(c.x, a.x, c.y, a.y) <= 0;
}

// Exact: the origin lies in the convex hull of the points (Carathéodory: then in the triangle
// of some three of them).
inline bool origin_in_hull(std::span<const Point2> p) {
    const std::size_t n = p.size();
    if (n == 1) return p[0].x == 0 && p[0].y == 0;
    if (n == 2) return origin_in_triangle(p[0], p[1], p[1]);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
            for (std::size_t k = j + 1; k < n; ++k)
                if (origin_in_triangle(p[i], p[j], p[k])) return true;
    return false;
}

// Distance from the origin to the segment ab, in double.
inline double origin_segment_distance(Point2 a, Point2 b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? -(a.x * dx + a.y * dy) / len2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return std::hypot(a.x + t * dx, a.y + t * dy);
}

}  // namespace cylacc
