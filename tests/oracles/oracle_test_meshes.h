#pragma once
// Small meshes for the oracle tests, built by hand so that their counts and topology are known
// from first principles: a structured block, a pipe around the axis, an annulus sector across the
// seam, and the small synthetic pump parts (built once per test run).
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/locate.h"
#include "preprocess/oracles/agreement.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/structures/structure_builder.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace cylacc::oracle_test {

inline double hash_unit(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return double((x ^ (x >> 31)) >> 11) * 0x1p-53;
}

// The ni×nj×nk cells of a structured vertex numbering id(i, j, k), in VTK order.
template <class VertexId>
void add_structured_hexes(CellMesh& mesh, int ni, int nj, int nk, const VertexId& id) {
    for (int h = 0; h < nk; ++h)
        for (int j = 0; j < nj; ++j)
            for (int i = 0; i < ni; ++i)
                mesh.hexes.push_back({id(i, j, h), id(i + 1, j, h), id(i + 1, j + 1, h), id(i, j + 1, h),
                                      id(i, j, h + 1), id(i + 1, j, h + 1), id(i + 1, j + 1, h + 1), id(i, j + 1, h + 1)});
}

// A k×l×m block of cells over [lo, lo + size], every vertex moved by up to `jitter` of the
// spacing in each coordinate (0: a regular grid). Cells are in VTK order, positive Jacobian.
inline CellMesh structured_block(int k, int l, int m, Vec3d lo, Vec3d size, double jitter = 0, std::uint64_t seed = 1) {
    CellMesh mesh;
    const auto id = [&](int i, int j, int h) { return static_cast<std::uint32_t>((h * (l + 1) + j) * (k + 1) + i); };
    const Vec3d step{size.x / k, size.y / l, size.z / m};
    std::uint64_t n = 0;
    for (int h = 0; h <= m; ++h)
        for (int j = 0; j <= l; ++j)
            for (int i = 0; i <= k; ++i) {
                Vec3d p{lo.x + i * step.x, lo.y + j * step.y, lo.z + h * step.z};
                for (int a = 0; a < 3; ++a) p[a] += jitter * step[a] * (2 * hash_unit(seed * 1000003 + 3 * n + std::uint64_t(a)) - 1);
                ++n;
                mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
            }
    add_structured_hexes(mesh, k, l, m, id);
    return mesh;
}

// Cells in (r, θ, z) over [r0, r1] × [θ0, θ0 + span] × [z0, z1], nr × nt × nz cells. A span of
// 2π closes the ring (the last cells reuse the first angular node line). `twist` turns each
// level by twist·z radians so that the side faces are not planar.
inline CellMesh cylindrical_block(double r0, double r1, double theta0, double span, double z0, double z1, int nr, int nt,
                                  int nz, double twist = 0) {
    CellMesh mesh;
    const bool closed = std::abs(span - 2 * std::numbers::pi) < 1e-12;
    const int rings = closed ? nt : nt + 1;
    const auto id = [&](int i, int j, int h) {
        return static_cast<std::uint32_t>((h * rings + (j % rings)) * (nr + 1) + i);
    };
    for (int h = 0; h <= nz; ++h)
        for (int j = 0; j < rings; ++j)
            for (int i = 0; i <= nr; ++i) {
                const double z = z0 + (z1 - z0) * h / nz;
                const double r = r0 + (r1 - r0) * i / nr;
                const double t = theta0 + span * j / nt + twist * z;
                mesh.positions.push_back({static_cast<float>(r * std::cos(t)), static_cast<float>(r * std::sin(t)),
                                          static_cast<float>(z)});
            }
    add_structured_hexes(mesh, nr, nt, nz, id);
    return mesh;
}

// A full ring around the axis with node lines on θ = 0 exactly.
inline CellMesh pipe_around_axis() { return cylindrical_block(0.3, 1.0, 0.0, 2 * std::numbers::pi, -0.5, 0.5, 3, 24, 4, 0.4); }
// A sector θ ∈ [−0.5, 0.5] rad: a column of cells straddles θ = 0/2π, node lines miss it.
inline CellMesh annulus_across_seam() { return cylindrical_block(0.5, 1.2, -0.5, 1.0, 0.0, 0.3, 3, 7, 2, 0.3); }
// Straddles the axis and the seam: cells contain the axis, vertices lie on it and on θ = 0.
inline CellMesh cube_grid() { return structured_block(4, 4, 3, {-1, -1, 0}, {2, 2, 1.5}, 0.2, 7); }

struct PumpCase {
    PumpPart part;
    double scale;
};
inline constexpr PumpCase kPumpCases[] = {{PumpPart::diffuser, 0.001}, {PumpPart::inlet, 0.002}, {PumpPart::rotor, 0.001}};

inline const CellMesh& pump_mesh(PumpPart part, double scale) {
    static std::map<std::pair<int, double>, CellMesh> cache;
    const auto key = std::make_pair(static_cast<int>(part), scale);
    auto it = cache.find(key);
    if (it == cache.end()) {
        PumpConfig config;
        config.scale = scale;
        config.fields = false;
        config.frame_count = 1;
        it = cache.emplace(key, make_cell_mesh(make_pump_part(part, config), AxisFrame{})).first;
    }
    return it->second;
}

// The four structures, built with their defaults over one mesh's stored bounds, as
// agreement-run locators named as the reports name them (the kinds' titles).
struct FourStructures {
    explicit FourStructures(const std::vector<CellBounds<float>>& bounds) {
        for (StructureKind kind : kAllStructures) built.push_back(build_structure(kind, bounds));
    }

    std::vector<NamedLocator> locators(CellMeshView mesh) const {
        std::vector<NamedLocator> out;
        for (const BuiltStructure& s : built)
            out.push_back({structure_info(s.kind()).title,
                           s.visit_view([&](const auto& view) { return structure_locator(view, mesh); })});
        return out;
    }

    std::vector<BuiltStructure> built;  // in kAllStructures order
};

}  // namespace cylacc::oracle_test
