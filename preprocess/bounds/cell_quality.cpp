#include <algorithm>
#include <cmath>

#include "preprocess/bounds/cell_bounds_builder.h"

namespace cylacc {

namespace {

double jacobian_det(const std::array<Vec3d, 8>& c, double u, double v, double w) {
    const double iu = 1 - u, iv = 1 - v, iw = 1 - w;
    const Vec3d ju = (iv * iw) * (c[1] - c[0]) + (v * iw) * (c[2] - c[3]) + (iv * w) * (c[5] - c[4]) +
                     (v * w) * (c[6] - c[7]);
    const Vec3d jv = (iu * iw) * (c[3] - c[0]) + (u * iw) * (c[2] - c[1]) + (iu * w) * (c[7] - c[4]) +
                     (u * w) * (c[6] - c[5]);
    const Vec3d jw = (iu * iv) * (c[4] - c[0]) + (u * iv) * (c[5] - c[1]) + (u * v) * (c[6] - c[2]) +
                     (iu * v) * (c[7] - c[3]);
    return dot(ju, cross(jv, jw));
}

}  // namespace

CellQuality assess_cell(const std::array<Vec3d, 8>& corners) {
    CellQuality q;
    bool positive = false, negative = false;
    q.min_jacobian = jacobian_det(corners, 0.5, 0.5, 0.5);
    for (int i = 0; i <= 8; ++i) {
        const double det = i < 8 ? jacobian_det(corners, kHexCornerUvw[i][0], kHexCornerUvw[i][1],
                                                kHexCornerUvw[i][2])
                                 : q.min_jacobian;
        positive = positive || det > 0;
        negative = negative || det < 0;
        q.min_jacobian = std::min(q.min_jacobian, det);
    }
    q.nine_point_valid = !(positive && negative);
    std::array<std::array<double, 3>, 8> c;
    for (int i = 0; i < 8; ++i) c[i] = {corners[i].x, corners[i].y, corners[i].z};
    q.validity = certify_cell_validity(c);
    q.inverted = q.validity != CellValidity::kValid;
    // The determinant has degree ≤ 2 in each parameter, so 2-point Gauss per axis is exact.
    const double g = 0.5 / std::sqrt(3.0);
    for (double u : {0.5 - g, 0.5 + g})
        for (double v : {0.5 - g, 0.5 + g})
            for (double w : {0.5 - g, 0.5 + g}) q.volume += jacobian_det(corners, u, v, w) / 8;
    const double s = longest_side(corner_box(corners));
    q.degenerate = !(s > 0) || std::abs(q.volume) <= kDegenerateVolume * s * s * s;
    return q;
}

}  // namespace cylacc
