#pragma once
// Geometry and topology measurements for the synthetic pump tests, written from the VTK
// hexahedron definition alone so that they check the generator instead of repeating it.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <vector>

#include "preprocess/mesh/hex_mesh.h"

namespace cylacc::test {

// VTK_HEXAHEDRON: corners 0-3 the bottom quad counter-clockwise seen from above (+w), 4-7 above
// them. Faces listed with outward normals (counter-clockwise seen from outside).
inline constexpr int kCornerUvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
inline constexpr int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};
inline constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                      {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

inline int corner_at(int u, int v, int w) {
    for (int c = 0; c < 8; ++c)
        if (kCornerUvw[c][0] == u && kCornerUvw[c][1] == v && kCornerUvw[c][2] == w) return c;
    return -1;
}

inline std::array<Vec3d, 8> corners(const HexMesh& m, std::size_t cell) {
    std::array<Vec3d, 8> p;
    for (int c = 0; c < 8; ++c) p[static_cast<std::size_t>(c)] = m.vertices[m.hexes[cell][static_cast<std::size_t>(c)]];
    return p;
}

inline double det3(Vec3d a, Vec3d b, Vec3d c) { return dot(a, cross(b, c)); }

// The derivative of the trilinear map along axis `axis` at parametric point (u, v, w).
inline Vec3d derivative(const std::array<Vec3d, 8>& p, int axis, double u, double v, double w) {
    const double t[3] = {u, v, w};
    Vec3d d{};
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
            int lo[3], hi[3];
            const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
            lo[axis] = 0; hi[axis] = 1;
            lo[o1] = hi[o1] = a;
            lo[o2] = hi[o2] = b;
            const double weight = (a ? t[o1] : 1 - t[o1]) * (b ? t[o2] : 1 - t[o2]);
            d += weight * (p[static_cast<std::size_t>(corner_at(hi[0], hi[1], hi[2]))] -
                           p[static_cast<std::size_t>(corner_at(lo[0], lo[1], lo[2]))]);
        }
    return d;
}

inline double jacobian(const std::array<Vec3d, 8>& p, double u, double v, double w) {
    return det3(derivative(p, 0, u, v, w), derivative(p, 1, u, v, w), derivative(p, 2, u, v, w));
}

// Smallest Jacobian determinant over the 8 corners and the centre.
inline double min_jacobian(const std::array<Vec3d, 8>& p) {
    double lowest = jacobian(p, 0.5, 0.5, 0.5);
    for (const auto& c : kCornerUvw) lowest = std::min(lowest, jacobian(p, c[0], c[1], c[2]));
    return lowest;
}

// Volume by 2×2×2 Gauss quadrature of the Jacobian (exact for a trilinear map's determinant
// up to its cubic terms, which is plenty for ratios).
inline double volume(const std::array<Vec3d, 8>& p) {
    const double g0 = 0.5 - 0.5 / std::sqrt(3.0), g1 = 0.5 + 0.5 / std::sqrt(3.0);
    double sum = 0;
    for (double u : {g0, g1})
        for (double v : {g0, g1})
            for (double w : {g0, g1}) sum += jacobian(p, u, v, w);
    return sum / 8;
}

inline double aspect_ratio(const std::array<Vec3d, 8>& p) {
    double lo = INFINITY, hi = 0;
    for (const auto& e : kEdges) {
        const double l = length(p[static_cast<std::size_t>(e[1])] - p[static_cast<std::size_t>(e[0])]);
        lo = std::min(lo, l);
        hi = std::max(hi, l);
    }
    return hi / lo;
}

struct FaceRecord {
    std::array<std::uint32_t, 4> key;  // sorted vertex ids
    std::uint32_t cell;
    std::uint8_t face;
    friend bool operator<(const FaceRecord& a, const FaceRecord& b) { return a.key < b.key; }
};

inline std::vector<FaceRecord> sorted_faces(const HexMesh& m) {
    std::vector<FaceRecord> faces;
    faces.reserve(m.hexes.size() * 6);
    for (std::size_t c = 0; c < m.hexes.size(); ++c)
        for (int f = 0; f < 6; ++f) {
            FaceRecord r{};
            for (int i = 0; i < 4; ++i) r.key[static_cast<std::size_t>(i)] = m.hexes[c][static_cast<std::size_t>(kFaces[f][i])];
            std::sort(r.key.begin(), r.key.end());
            r.cell = static_cast<std::uint32_t>(c);
            r.face = static_cast<std::uint8_t>(f);
            faces.push_back(r);
        }
    std::sort(faces.begin(), faces.end());
    return faces;
}

// Faces that belong to one cell only, as (cell, face) pairs.
inline std::vector<std::pair<std::uint32_t, int>> boundary_faces(const std::vector<FaceRecord>& sorted) {
    std::vector<std::pair<std::uint32_t, int>> out;
    for (std::size_t i = 0; i < sorted.size();) {
        std::size_t j = i;
        while (j < sorted.size() && sorted[j].key == sorted[i].key) ++j;
        if (j - i == 1) out.emplace_back(sorted[i].cell, sorted[i].face);
        i = j;
    }
    return out;
}

inline std::array<Vec3d, 4> face_corners(const HexMesh& m, std::uint32_t cell, int face) {
    std::array<Vec3d, 4> q;
    for (int i = 0; i < 4; ++i) q[static_cast<std::size_t>(i)] = m.vertices[m.hexes[cell][static_cast<std::size_t>(kFaces[face][i])]];
    return q;
}

inline Vec3d face_centre(const std::array<Vec3d, 4>& q) { return 0.25 * (q[0] + q[1] + q[2] + q[3]); }

// Unit normal from the diagonals (outward for the listed face order of a positive cell).
inline Vec3d face_normal(const std::array<Vec3d, 4>& q) {
    const Vec3d n = cross(q[2] - q[0], q[3] - q[1]);
    return (1.0 / length(n)) * n;
}

// Distance of the fourth corner from the plane of the first three, over the face's diagonal.
inline double non_planarity(const std::array<Vec3d, 4>& q) {
    const Vec3d n = cross(q[1] - q[0], q[2] - q[0]);
    const double nl = length(n);
    if (nl == 0) return 0;
    const double diagonal = std::max(length(q[2] - q[0]), length(q[3] - q[1]));
    return std::abs(dot(q[3] - q[0], n)) / nl / diagonal;
}

inline double radius(Vec3d p) { return std::hypot(p.x, p.y); }

// θ in [0, 2π).
inline double angle(Vec3d p) {
    const double a = std::atan2(p.y, p.x);
    return a < 0 ? a + 2 * std::numbers::pi : a;
}

}  // namespace cylacc::test
