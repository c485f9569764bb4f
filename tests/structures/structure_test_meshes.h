#pragma once
// Small meshes that hit the hard cases of the cylindrical structures, and the query sets the
// structures are checked on against brute force.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/hex.h"
#include "format/geometry/vec3.h"

namespace cylacc::test {

// Adds the hexahedra of a 2D quad mesh extruded through `layers` (vertex count per layer
// `per_layer`, vertex index of layer k = k·per_layer + 2D index).
inline void extrude(const std::vector<std::array<std::uint32_t, 4>>& quads, std::uint32_t per_layer,
                    std::uint32_t layers, std::vector<Hex>& hexes) {
    for (std::uint32_t k = 0; k < layers; ++k)
        for (const auto& q : quads) {
            Hex h{};
            for (int i = 0; i < 4; ++i) {
                h[static_cast<std::size_t>(i)] = k * per_layer + q[static_cast<std::size_t>(i)];
                h[static_cast<std::size_t>(i) + 4] = (k + 1) * per_layer + q[static_cast<std::size_t>(i)];
            }
            hexes.push_back(h);
        }
}

// A pipe through the axis: an O-grid with a square core of n×n cells (mapped toward a disc,
// the axis on its middle node line when n is even) and `rings` layers of 4n cells around it,
// the first ring's inner nodes being the core's boundary nodes. The ring's first node lies on
// θ = 0, so faces lie on the seam. `twist` rotates layer k by twist·k (non-planar faces).
inline CellMesh pipe_mesh(int n, int rings, int layers, double twist) {
    std::vector<Vec3d> plane;
    auto core_node = [&](int i, int j) {
        const double x = -1.0 + 2.0 * i / n, y = -1.0 + 2.0 * j / n;
        // Elliptical square-to-disc map blended halfway: a rounded core like an O-grid's.
        const double dx = x * std::sqrt(1.0 - y * y / 2.0), dy = y * std::sqrt(1.0 - x * x / 2.0);
        return Vec3d{0.6 * (0.5 * x + 0.5 * dx), 0.6 * (0.5 * y + 0.5 * dy), 0.0};
    };
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) plane.push_back(core_node(i, j));
    auto core_index = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    std::vector<std::array<std::uint32_t, 4>> quads;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            quads.push_back({core_index(i, j), core_index(i + 1, j), core_index(i + 1, j + 1), core_index(i, j + 1)});
    // The core boundary, counter-clockwise from the node on the +x axis.
    std::vector<std::uint32_t> boundary;
    const int half = n / 2;
    for (int j = half; j < n; ++j) boundary.push_back(core_index(n, j));
    for (int i = n; i > 0; --i) boundary.push_back(core_index(i, n));
    for (int j = n; j > 0; --j) boundary.push_back(core_index(0, j));
    for (int i = 0; i < n; ++i) boundary.push_back(core_index(i, 0));
    for (int j = 0; j < half; ++j) boundary.push_back(core_index(n, j));
    const auto around = static_cast<std::uint32_t>(boundary.size());
    std::vector<std::vector<std::uint32_t>> ring_nodes{boundary};
    for (int l = 1; l <= rings; ++l) {
        std::vector<std::uint32_t> layer;
        for (std::uint32_t s = 0; s < around; ++s) {
            const double theta = 2.0 * 3.14159265358979323846 * s / around;
            const double r = 0.6 + 0.5 * l / rings;
            layer.push_back(static_cast<std::uint32_t>(plane.size()));
            plane.push_back({r * std::cos(theta), r * std::sin(theta), 0.0});
        }
        ring_nodes.push_back(layer);
    }
    for (int l = 0; l < rings; ++l)
        for (std::uint32_t s = 0; s < around; ++s) {
            const std::uint32_t t = (s + 1) % around;
            const auto& in = ring_nodes[static_cast<std::size_t>(l)];
            const auto& out = ring_nodes[static_cast<std::size_t>(l) + 1];
            quads.push_back({in[s], out[s], out[t], in[t]});
        }
    CellMesh mesh;
    const auto per_layer = static_cast<std::uint32_t>(plane.size());
    for (int k = 0; k <= layers; ++k) {
        const double a = twist * k, c = std::cos(a), s = std::sin(a);
        for (const Vec3d& p : plane)
            mesh.positions.push_back({static_cast<float>(c * p.x - s * p.y), static_cast<float>(s * p.x + c * p.y),
                                      static_cast<float>(0.4 * k)});
    }
    extrude(quads, per_layer, static_cast<std::uint32_t>(layers), mesh.hexes);
    return mesh;
}

// An annular sector straddling the seam: θ ∈ [−0.6, 0.6] in `around` cells (odd, so the
// seam runs through the middle of a column of cells, which must be split), r ∈ [0.5, 1.5],
// with the layers sheared in θ so the split cells differ in each layer.
inline CellMesh seam_annulus_mesh(int radial, int around, int layers) {
    CellMesh mesh;
    const int nr = radial + 1, nt = around + 1;
    for (int k = 0; k <= layers; ++k)
        for (int j = 0; j < nt; ++j)
            for (int i = 0; i < nr; ++i) {
                const double r = 0.5 + 1.0 * i / radial;
                const double theta = -0.6 + 1.2 * j / around + 0.05 * k * (1.0 + 0.3 * i);
                mesh.positions.push_back({static_cast<float>(r * std::cos(theta)),
                                          static_cast<float>(r * std::sin(theta)),
                                          static_cast<float>(0.3 * k + 0.02 * i * k)});
            }
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * nr + i); };
    std::vector<std::array<std::uint32_t, 4>> quads;
    for (int j = 0; j < around; ++j)
        for (int i = 0; i < radial; ++i) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    extrude(quads, static_cast<std::uint32_t>(nr * nt), static_cast<std::uint32_t>(layers), mesh.hexes);
    return mesh;
}

// A block around the axis with jittered interior nodes and a twist growing with height, so
// that faces are non-planar and cells near the axis have it pass through faces and edges.
inline CellMesh twisted_block_mesh(int n, int layers, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.18, 0.18);
    CellMesh mesh;
    const int nn = n + 1;
    for (int k = 0; k <= layers; ++k)
        for (int j = 0; j < nn; ++j)
            for (int i = 0; i < nn; ++i) {
                double x = -0.9 + 2.0 * i / n, y = -1.05 + 2.0 * j / n, z = 1.0 * k / layers;
                const bool interior = i > 0 && i < n && j > 0 && j < n && k > 0 && k < layers;
                if (interior) {
                    x += jitter(rng) * 2.0 / n;
                    y += jitter(rng) * 2.0 / n;
                    z += jitter(rng) / layers;
                }
                const double a = 0.5 * z, c = std::cos(a), s = std::sin(a);
                mesh.positions.push_back({static_cast<float>(c * x - s * y), static_cast<float>(s * x + c * y),
                                          static_cast<float>(z)});
            }
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * nn + i); };
    std::vector<std::array<std::uint32_t, 4>> quads;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    extrude(quads, static_cast<std::uint32_t>(nn * nn), static_cast<std::uint32_t>(layers), mesh.hexes);
    return mesh;
}

inline Vec3d trilinear(const CellMesh& m, std::size_t cell, double u, double v, double w) {
    const Hex& h = m.hexes[cell];
    const double wt[8] = {(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), u * v * (1 - w), (1 - u) * v * (1 - w),
                          (1 - u) * (1 - v) * w,       u * (1 - v) * w,       u * v * w,       (1 - u) * v * w};
    Vec3d p{};
    for (int i = 0; i < 8; ++i) {
        const Vec3f c = m.positions[h[static_cast<std::size_t>(i)]];
        p += wt[i] * Vec3d{c.x, c.y, c.z};
    }
    return p;
}

inline Vec3f to_float(Vec3d p) {
    return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

// Inside, outside, on faces, edges and corners, near the axis, across the seam, and
// non-finite: the query sets every structure must answer as brute force does.
inline std::vector<Vec3f> query_points(const CellMesh& m, std::size_t count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> cell(0, m.hexes.size() - 1);
    Vec3f lo = m.positions[0], hi = m.positions[0];
    for (const Vec3f& p : m.positions)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    std::vector<Vec3f> q;
    const std::size_t part = count / 6;
    for (std::size_t i = 0; i < part; ++i) {  // anywhere in the grown box: inside and outside
        Vec3f p;
        for (int a = 0; a < 3; ++a) p[a] = static_cast<float>(lo[a] + (unit(rng) * 1.2 - 0.1) * (hi[a] - lo[a]));
        q.push_back(p);
    }
    for (std::size_t i = 0; i < part; ++i)  // strictly inside a cell
        q.push_back(to_float(trilinear(m, cell(rng), unit(rng), unit(rng), unit(rng))));
    for (std::size_t i = 0; i < part; ++i) {  // on a face, an edge or a corner
        double uvw[3] = {unit(rng), unit(rng), unit(rng)};
        const int fixed = 1 + static_cast<int>(i % 3);  // 1: face, 2: edge, 3: corner
        for (int a = 0; a < fixed; ++a) uvw[(a + i) % 3] = static_cast<double>((i / 3 + static_cast<std::size_t>(a)) % 2);
        q.push_back(to_float(trilinear(m, cell(rng), uvw[0], uvw[1], uvw[2])));
    }
    const float zmid = 0.5f * (lo.z + hi.z);
    const float tiny[] = {0.0f, -0.0f, 1e-30f, -1e-30f, 1e-7f, -1e-7f, 1e-4f, -1e-4f};
    for (std::size_t i = 0; i < part; ++i) {  // near and on the axis
        const float z = static_cast<float>(lo.z + unit(rng) * (hi.z - lo.z));
        const float r = (i % 2 == 0) ? tiny[i / 2 % 8] : static_cast<float>(1e-3 * unit(rng));
        const float a = static_cast<float>(6.283185307179586 * unit(rng));
        q.push_back(i % 4 < 2 ? Vec3f{r, tiny[(i / 4) % 8], z} : Vec3f{r * std::cos(a), r * std::sin(a), z});
    }
    for (std::size_t i = 0; i < part; ++i) {  // across the seam, y ≈ ±0, x > 0
        const float x = static_cast<float>(hi.x * unit(rng));
        const float z = (i % 3 == 0) ? zmid : static_cast<float>(lo.z + unit(rng) * (hi.z - lo.z));
        q.push_back({x, tiny[i % 8] * (i % 16 < 8 ? 1.0f : 1e3f), z});
    }
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    for (const Vec3f& p : {Vec3f{nan, 0, zmid}, Vec3f{0, nan, zmid}, Vec3f{0.1f, 0.1f, nan}, Vec3f{inf, 0, zmid},
                           Vec3f{-inf, -inf, -inf}, Vec3f{1e30f, 1e30f, 1e30f}, lo, hi})
        q.push_back(p);
    for (const Vec3f& p : m.positions) q.push_back(p);  // every node: the most shared points
    return q;
}

}  // namespace cylacc::test
