#pragma once
// The wall-resolved mesh that float32 cannot hold, and points whose cell is known, for the
// two-float tests (tests/oracles, tests/render_gpu, tests/cli; wall_sector.py writes it for Python): an annular sector about z, the
// wall at r = 0.1 m, radial layers from `first` metres thick growing by 1.3 per layer, 16 cells
// over 22.5° in θ and 4 in h ∈ [0, 0.02]. float32's spacing at 0.1 m is 7.5·10⁻⁹ m.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/hex_predicate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/bounds/storage_rounding.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc::test {

inline constexpr int kWallLayers = 24, kWallSectorCells = 16, kWallHeightCells = 4;

inline std::vector<double> wall_radii(double first) {
    std::vector<double> radii{0.1};
    for (int k = 0; k < kWallLayers; ++k) radii.push_back(radii.back() + first * std::pow(1.3, k));
    return radii;
}

// Vertex (i, j, k) (radial, tangential, axial) is (k·17 + j)·(layers + 1) + i; VTK hex order.
inline HexMesh wall_sector_mesh(double first) {
    const std::vector<double> radii = wall_radii(first);
    const int nr = static_cast<int>(radii.size());
    constexpr int nt = kWallSectorCells, nh = kWallHeightCells;
    HexMesh m;
    m.name = "wall sector";
    for (int k = 0; k <= nh; ++k)
        for (int j = 0; j <= nt; ++j)
            for (int i = 0; i < nr; ++i) {
                const double theta = (std::numbers::pi / 8) * j / nt;
                m.vertices.push_back({radii[i] * std::cos(theta), radii[i] * std::sin(theta), 0.02 * k / nh});
            }
    const auto id = [&](int i, int j, int k) { return static_cast<std::uint32_t>((k * (nt + 1) + j) * nr + i); };
    for (int k = 0; k < nh; ++k)
        for (int j = 0; j < nt; ++j)
            for (int i = 0; i + 1 < nr; ++i)
                m.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                                   id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
    return m;
}

// `mesh` stored as `cylacc-bake --positions auto` stores it: float32 when float32 loses no cell,
// else two-float positions with only the cells it loses and their neighbours located in double
// (limit_two_float); returns the cells in double through `in_double` when given.
inline CellMesh auto_stored_mesh(const HexMesh& mesh, std::size_t* in_double = nullptr) {
    const CellMesh float32 = make_cell_mesh(mesh, AxisFrame{}, false);
    const StorageRounding rounding = check_storage_rounding(mesh, AxisFrame{}, compute_stored_bounds(float32.view()));
    if (in_double != nullptr) *in_double = 0;
    if (!rounding.needs_two_float()) return float32;
    CellMesh two_float = make_cell_mesh(mesh, AxisFrame{}, true);
    const std::size_t count = limit_two_float(two_float, rounding.lost_cells);
    if (in_double != nullptr) *in_double = count;
    return two_float;
}

// `count` points of known cells: random parametric coordinates in [0.01, 0.99]³ mapped through
// random cells by the trilinear map of the stored corners (hi + lo, exact) in double.
struct KnownAnswers {
    std::vector<SplitPoint> points;
    std::vector<Vec3d> exact;
    std::vector<std::uint32_t> cells;
};

inline KnownAnswers known_answers(const CellMeshView& mesh, std::size_t count, std::uint32_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::size_t> any_cell(0, mesh.hexes.size() - 1);
    std::uniform_real_distribution<double> inner(0.01, 0.99);
    KnownAnswers k;
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t cell = any_cell(rng);
        const Vec3d uvw{inner(rng), inner(rng), inner(rng)};
        const std::array<double, 8> w = hex_detail::trilinear_weights(uvw);
        const std::array<Vec3d, 8> corners = stored_corners(mesh, cell);
        Vec3d p{};
        for (std::size_t c = 0; c < 8; ++c) p += w[c] * corners[c];
        k.points.push_back(split_point(p));
        k.exact.push_back(p);
        k.cells.push_back(static_cast<std::uint32_t>(cell));
    }
    return k;
}

}  // namespace cylacc::test
