#include "preprocess/synthetic/blade_row_mesh.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include "format/common/parallel.h"
#include "preprocess/synthetic/grid_spacing.h"
#include "preprocess/synthetic/pump_dimensions.h"

namespace cylacc {
namespace {

constexpr std::uint32_t kHidden = std::numeric_limits<std::uint32_t>::max();
constexpr double kMaxBetaPerCell = 1.0;

double fraction(int n, int count) { return static_cast<double>(n) / static_cast<double>(count); }

std::vector<double> radial_nodes(const BladeRowShape& s, const BladeRowResolution& res) {
    std::vector<double> r;
    r.reserve(static_cast<std::size_t>(res.radial() + 1));
    for (int i = 0; i < res.radial_inner; ++i)
        r.push_back(s.r_min + (s.r_lead - s.r_min) *
                                  grid_spacing::toward_end(fraction(i, res.radial_inner), s.radial_beta));
    for (int i = 0; i < res.radial_blade; ++i)
        r.push_back(s.r_lead + (s.r_trail - s.r_lead) *
                                   grid_spacing::both_ends(fraction(i, res.radial_blade), s.radial_beta));
    for (int i = 0; i <= res.radial_outer; ++i)
        r.push_back(s.r_trail + (s.r_max - s.r_trail) *
                                    grid_spacing::toward_start(fraction(i, res.radial_outer), s.radial_beta));
    return r;
}

}  // namespace

PartGeometry build_blade_row(const BladeRowShape& shape, const BladeRowResolution& res, BladeRowExtent extent,
                             unsigned threads, const ProgressSlice& progress) {
    const int ni = res.radial() + 1;
    const int nk = res.height + 1;
    const int pitch_cells = res.pitch();
    // Node columns n = 0 .. nj - 1 are the annulus's columns j = j_first + n. The annulus is
    // periodic (column nj is column 0); one pitch starts and ends mid-passage, past the first
    // pitch's blade, so it holds the second blade whole and j never wraps.
    const bool annulus = extent == BladeRowExtent::annulus;
    const int j_first = annulus ? 0 : res.across_blade + res.across_passage / 2;
    const int nj = annulus ? res.around() : pitch_cells + 1;
    const int cell_columns = annulus ? nj : pitch_cells;
    const std::size_t vertex_count = annulus ? res.vertex_count() : res.passage_vertex_count();
    const std::size_t cell_count = annulus ? res.cell_count() : res.passage_cell_count();
    const int i_lead = res.radial_inner;
    const int i_trail = res.radial_inner + res.radial_blade;
    const double pitch = 2 * pump::kPi / res.blades;
    const auto idx = [](int a, int b, int n) { return static_cast<std::size_t>(a) * static_cast<std::size_t>(n) +
                                                      static_cast<std::size_t>(b); };

    // Few cells cannot take the full clustering: the passage-middle cells would grow so wide
    // that the straight chord between their corners cuts the swept blade's next radial step and
    // inverts the cell. Capping β by the cell count keeps coarse scales valid and leaves the
    // finer ones (tens of cells per passage) at full strength.
    const double blade_beta = std::min(shape.blade_beta, kMaxBetaPerCell * res.across_passage);
    const double wall_beta = std::min(shape.wall_beta, kMaxBetaPerCell * res.height);

    const std::vector<double> r = radial_nodes(shape, res);
    std::vector<double> g(static_cast<std::size_t>(nk));
    for (int k = 0; k < nk; ++k) g[static_cast<std::size_t>(k)] = grid_spacing::both_ends(fraction(k, res.height), wall_beta);

    // Per radius: hub, shroud, and per angular slot of a pitch the offset from the camber line
    // and the wall factor across the passage.
    std::vector<double> hub(static_cast<std::size_t>(ni)), shroud(static_cast<std::size_t>(ni));
    std::vector<double> offset(idx(ni, 0, pitch_cells + 1)), wall_j(idx(ni, 0, pitch_cells + 1));
    for (int i = 0; i < ni; ++i) {
        const double ri = r[static_cast<std::size_t>(i)];
        hub[static_cast<std::size_t>(i)] = shape.hub_z(ri);
        shroud[static_cast<std::size_t>(i)] = shape.shroud_z(ri);
        const double rc = std::clamp(ri, shape.r_lead, shape.r_trail);
        const double half = shape.thickness(rc) / (2 * rc);  // angular half thickness
        assert(2 * half < pitch);
        double blend = 0;  // 0 clustered at the blades, 1 uniform
        if (i < i_lead) blend = grid_spacing::smoothstep((shape.r_lead - ri) / (shape.r_lead - shape.r_min));
        if (i > i_trail) blend = grid_spacing::smoothstep((ri - shape.r_trail) / (shape.r_max - shape.r_trail));
        const bool along_blade = i >= i_lead && i <= i_trail;
        for (int jl = 0; jl <= pitch_cells; ++jl) {
            double clustered = 0;
            double wall = 1;
            if (jl <= res.across_blade) {
                clustered = -half + 2 * half * fraction(jl, res.across_blade);
                if (along_blade) wall = 0;
            } else {
                const double x = fraction(jl - res.across_blade, res.across_passage);
                clustered = half + (pitch - 2 * half) * grid_spacing::both_ends(x, blade_beta);
                const double distance = std::min(x, 1 - x) * (pitch - 2 * half) * rc;
                if (along_blade) wall = 1 - std::exp(-distance / shape.boundary_layer);
            }
            const double uniform = -half + pitch * fraction(jl, pitch_cells);
            offset[idx(i, jl, pitch_cells + 1)] = (1 - blend) * clustered + blend * uniform;
            wall_j[idx(i, jl, pitch_cells + 1)] = wall;
        }
    }

    // Nodes strictly inside a blade belong to no fluid cell; number the others layer by layer.
    std::vector<std::uint32_t> layer_index(idx(ni, 0, nj));
    std::uint32_t per_layer = 0;
    for (int i = 0; i < ni; ++i)
        for (int n = 0; n < nj; ++n) {
            const int jl = (j_first + n) % pitch_cells;
            const bool hidden = i > i_lead && i < i_trail && jl > 0 && jl < res.across_blade;
            layer_index[idx(i, n, nj)] = hidden ? kHidden : per_layer++;
        }
    assert(static_cast<std::size_t>(per_layer) * static_cast<std::size_t>(nk) == vertex_count);

    PartGeometry out;
    out.mesh.vertices.resize(vertex_count);
    out.wall.resize(vertex_count);
    parallel_slices(static_cast<std::size_t>(nk), threads, [&](std::size_t begin, std::size_t end, unsigned worker) {
        for (std::size_t kk = begin; kk < end; ++kk) {
            const int k = static_cast<int>(kk);
            const double gk = g[kk];
            for (int i = 0; i < ni; ++i) {
                const std::size_t iu = static_cast<std::size_t>(i);
                const double ri = r[iu];
                const double height = shroud[iu] - hub[iu];
                const double z = hub[iu] + height * gk;
                const double wall_k = 1 - std::exp(-std::min(gk, 1 - gk) * height / shape.boundary_layer);
                const double base = shape.camber(ri, gk) + shape.lean * (gk - 0.5);
                for (int n = 0; n < nj; ++n) {
                    const std::uint32_t local = layer_index[idx(i, n, nj)];
                    if (local == kHidden) continue;
                    const int j = j_first + n;
                    const int jl = j % pitch_cells;
                    const double theta = base + pitch * (j / pitch_cells) + offset[idx(i, jl, pitch_cells + 1)];
                    const std::size_t v = kk * per_layer + local;
                    out.mesh.vertices[v] = {ri * std::cos(theta), ri * std::sin(theta), z};
                    out.wall[v] = static_cast<float>(wall_j[idx(i, jl, pitch_cells + 1)] * wall_k);
                }
            }
            if (worker == 0) progress.report(0.7 * fraction(k - static_cast<int>(begin) + 1, static_cast<int>(end - begin)));
        }
    });

    // Cells in (u, v, w) = (radius, angle, height): e_r × e_θ = e_z, so VTK order is positive.
    std::vector<std::pair<int, int>> active;  // (i, n) of the fluid cells of one layer
    for (int i = 0; i < res.radial(); ++i)
        for (int n = 0; n < cell_columns; ++n)
            if (!(i >= i_lead && i < i_trail && (j_first + n) % pitch_cells < res.across_blade)) active.emplace_back(i, n);
    assert(active.size() * static_cast<std::size_t>(res.height) == cell_count);
    out.mesh.hexes.resize(cell_count);
    parallel_slices(static_cast<std::size_t>(res.height), threads, [&](std::size_t begin, std::size_t end, unsigned worker) {
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t below = static_cast<std::uint32_t>(k * per_layer);
            const std::uint32_t above = static_cast<std::uint32_t>((k + 1) * per_layer);
            Hex* cell = out.mesh.hexes.data() + k * active.size();
            for (const auto& [i, n] : active) {
                const int n1 = (n + 1) % nj;  // wraps only in the annulus
                const std::uint32_t a = layer_index[idx(i, n, nj)], b = layer_index[idx(i + 1, n, nj)];
                const std::uint32_t c = layer_index[idx(i + 1, n1, nj)], d = layer_index[idx(i, n1, nj)];
                assert(a != kHidden && b != kHidden && c != kHidden && d != kHidden);
                *cell++ = {below + a, below + b, below + c, below + d, above + a, above + b, above + c, above + d};
            }
            if (worker == 0)
                progress.report(0.7 + 0.3 * fraction(static_cast<int>(k - begin) + 1, static_cast<int>(end - begin)));
        }
    });
    return out;
}

}  // namespace cylacc
