#include "preprocess/synthetic/pipe_mesh.h"

#include <cassert>
#include <cmath>
#include <cstdint>

#include "format/common/parallel.h"
#include "preprocess/synthetic/grid_spacing.h"
#include "preprocess/synthetic/pump_dimensions.h"

namespace cylacc {
namespace {

struct Point2 {
    double x = 0, y = 0;
};

double fraction(int n, int count) { return static_cast<double>(n) / static_cast<double>(count); }

}  // namespace

PartGeometry build_pipe(const PipeShape& shape, const PipeResolution& res, unsigned threads,
                        const ProgressSlice& progress) {
    const int m = res.core;
    assert(m % 2 == 0 && m >= 2);
    const int around = 4 * m;
    const auto core_node = [m](int a, int b) { return static_cast<std::uint32_t>(b * (m + 1) + a); };
    // Perimeter slot p of the core, counter-clockwise from its corner at (+1, -1).
    const auto perimeter = [m](int p, int& a, int& b) {
        if (p < m) { a = m; b = p; }
        else if (p < 2 * m) { a = 2 * m - p; b = m; }
        else if (p < 3 * m) { a = 0; b = 3 * m - p; }
        else { a = p - 3 * m; b = 0; }
    };
    const auto ring_node = [&](int layer, int p) {
        p %= around;
        if (layer == 0) {
            int a = 0, b = 0;
            perimeter(p, a, b);
            return core_node(a, b);
        }
        return static_cast<std::uint32_t>((m + 1) * (m + 1) + (layer - 1) * around + p);
    };

    // One cross-section on the unit disc, with its wall factor.
    const std::size_t section = res.section_vertices();
    std::vector<Point2> unit(section);
    std::vector<double> wall(section);
    const auto core_point = [&](int a, int b) {
        const double s = 2 * fraction(a, m) - 1, t = 2 * fraction(b, m) - 1;
        const double norm = std::hypot(s, t);
        const double to_disc = norm > 0 ? std::max(std::abs(s), std::abs(t)) / norm : 0.0;
        const double f = shape.core_half_width * ((1 - shape.core_roundness) + shape.core_roundness * to_disc);
        return Point2{f * s, f * t};
    };
    for (int b = 0; b <= m; ++b)
        for (int a = 0; a <= m; ++a) unit[core_node(a, b)] = core_point(a, b);
    for (int layer = 1; layer <= res.radial; ++layer) {
        const double x = grid_spacing::toward_end(fraction(layer, res.radial), shape.wall_beta);
        for (int p = 0; p < around; ++p) {
            int a = 0, b = 0;
            perimeter(p, a, b);
            const Point2 inner = core_point(a, b);
            const double phi = -pump::kPi / 4 + 2 * pump::kPi * fraction(p, around);
            unit[ring_node(layer, p)] = {(1 - x) * inner.x + x * std::cos(phi), (1 - x) * inner.y + x * std::sin(phi)};
        }
    }
    for (std::size_t v = 0; v < section; ++v)
        wall[v] = 1 - std::exp(-(1 - std::hypot(unit[v].x, unit[v].y)) / shape.boundary_layer);

    PartGeometry out;
    out.mesh.vertices.resize(res.vertex_count());
    out.wall.resize(res.vertex_count());
    const double seam_offset = pump::kPi / around;  // half a wall cell
    parallel_slices(static_cast<std::size_t>(res.axial + 1), threads, [&](std::size_t begin, std::size_t end, unsigned worker) {
        for (std::size_t k = begin; k < end; ++k) {
            const double t = grid_spacing::both_ends(fraction(static_cast<int>(k), res.axial), shape.axial_beta);
            const double radius = shape.radius_bottom + (shape.radius_top - shape.radius_bottom) * t;
            const double angle = seam_offset + shape.twist * t;
            const double c = std::cos(angle), s = std::sin(angle);
            const double centre_x = shape.bend * t * t;
            const double z = shape.z_bottom + shape.length * t;
            for (std::size_t v = 0; v < section; ++v) {
                const Point2 q = unit[v];
                const std::size_t out_v = k * section + v;
                out.mesh.vertices[out_v] = {centre_x + radius * (c * q.x - s * q.y), radius * (s * q.x + c * q.y), z};
                out.wall[out_v] = static_cast<float>(wall[v]);
            }
            if (worker == 0) progress.report(0.7 * fraction(static_cast<int>(k - begin) + 1, static_cast<int>(end - begin)));
        }
    });

    // Core cells in (u, v, w) = (x, y, z); ring cells in (outward, counter-clockwise, up),
    // since e_r × e_θ = e_z both are positively oriented in VTK order.
    std::vector<std::array<std::uint32_t, 4>> quads;
    quads.reserve(res.section_cells());
    for (int b = 0; b < m; ++b)
        for (int a = 0; a < m; ++a)
            quads.push_back({core_node(a, b), core_node(a + 1, b), core_node(a + 1, b + 1), core_node(a, b + 1)});
    for (int layer = 1; layer <= res.radial; ++layer)
        for (int p = 0; p < around; ++p)
            quads.push_back({ring_node(layer - 1, p), ring_node(layer, p), ring_node(layer, p + 1), ring_node(layer - 1, p + 1)});
    assert(quads.size() == res.section_cells());
    out.mesh.hexes.resize(res.cell_count());
    parallel_slices(static_cast<std::size_t>(res.axial), threads, [&](std::size_t begin, std::size_t end, unsigned worker) {
        for (std::size_t k = begin; k < end; ++k) {
            const auto below = static_cast<std::uint32_t>(k * section), above = static_cast<std::uint32_t>((k + 1) * section);
            Hex* cell = out.mesh.hexes.data() + k * quads.size();
            for (const auto& q : quads)
                *cell++ = {below + q[0], below + q[1], below + q[2], below + q[3],
                           above + q[0], above + q[1], above + q[2], above + q[3]};
            if (worker == 0)
                progress.report(0.7 + 0.3 * fraction(static_cast<int>(k - begin) + 1, static_cast<int>(end - begin)));
        }
    });
    return out;
}

}  // namespace cylacc
