#include "preprocess/periodic/periodic_wheel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "format/common/error.h"

namespace cylacc {
namespace {

// Union-find over wheel vertex ids, the smaller id the representative.
class VertexUnion {
  public:
    explicit VertexUnion(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
    std::size_t find(std::size_t v) {
        while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
        return v;
    }
    void join(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }

  private:
    std::vector<std::size_t> parent_;
};

}  // namespace

PeriodicWheel replicate_sector(const CellMeshView& sector, std::uint32_t copies, double tolerance) {
    const std::size_t vertices = sector.positions.size(), cells = sector.hexes.size();
    if (copies < 2 || std::uint64_t{copies} * cells >= std::numeric_limits<std::uint32_t>::max() ||
        std::uint64_t{copies} * vertices >= std::numeric_limits<std::uint32_t>::max())
        throw InputError("periodic wheel", std::to_string(copies) + " copies of " + std::to_string(cells) +
                                               " cells do not fit 32-bit indices");
    std::vector<Vec3d> position(vertices);
    double r_max = 0, largest = 0;
    for (std::size_t v = 0; v < vertices; ++v) {
        const Vec3f p = sector.positions[v];
        position[v] = {p.x, p.y, p.z};
        r_max = std::max(r_max, std::hypot(position[v].x, position[v].y));
        largest = std::max({largest, r_max, std::abs(position[v].z)});
    }
    if (!(tolerance > 0)) tolerance = 1e-6 * r_max;
    PeriodicWheel wheel;
    wheel.turns = make_exact_turns(copies);
    const std::vector<ExactTurn>& turns = wheel.turns;

    // partner[u]: the vertex w with turn(u, α) within the tolerance of w, if any; then copy k + 1's
    // u is copy k's w. Candidates by x, the nearest kept.
    std::vector<std::size_t> by_x(vertices);
    std::iota(by_x.begin(), by_x.end(), std::size_t{0});
    std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return position[a].x < position[b].x; });
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> partner(vertices, kNone);
    for (std::size_t u = 0; u < vertices; ++u) {
        const Vec3d t = periodic_turn(position[u], turns[1]);
        auto it = std::lower_bound(by_x.begin(), by_x.end(), t.x - tolerance,
                                   [&](std::size_t v, double x) { return position[v].x < x; });
        double best = tolerance;
        for (; it != by_x.end() && position[*it].x <= t.x + tolerance; ++it) {
            const double d = length(position[*it] - t);
            if (d <= best) {
                best = d;
                partner[u] = *it;
            }
        }
    }
    VertexUnion welds(copies * vertices);
    for (std::uint32_t k = 0; k < copies; ++k)
        for (std::size_t u = 0; u < vertices; ++u)
            if (partner[u] != kNone) welds.join(((k + 1) % copies) * vertices + u, k * vertices + partner[u]);

    wheel.copies = copies;
    wheel.sector_cells = cells;
    wheel.mesh.frame = sector.frame;
    std::vector<std::uint32_t> index(copies * vertices, std::numeric_limits<std::uint32_t>::max());
    std::vector<std::size_t> uses(copies * vertices, 0);
    for (std::size_t id = 0; id < index.size(); ++id) {
        const std::size_t root = welds.find(id);
        ++uses[root];
        if (root != id) continue;
        index[id] = static_cast<std::uint32_t>(wheel.mesh.positions.size());
        const Vec3d p = periodic_turn(position[id % vertices], turns[id / vertices]);
        wheel.mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    }
    for (std::size_t u : uses) wheel.welded_vertices += u > 1 ? 1 : 0;
    for (std::size_t id = 0; id < index.size(); ++id) {
        const std::size_t root = welds.find(id);
        if (root == id) continue;
        const Vec3d own = periodic_turn(position[id % vertices], turns[id / vertices]);
        const Vec3f w = wheel.mesh.positions[index[root]];
        wheel.max_weld_shift = std::max(wheel.max_weld_shift, length(Vec3d{w.x, w.y, w.z} - own));
    }
    // Rounding to float moves each coordinate by at most half an ulp of the largest one.
    wheel.vertex_shift = std::max(std::sqrt(3.0) * 0x1p-24 * largest, wheel.max_weld_shift);
    wheel.copies_mesh.frame = sector.frame;
    wheel.copies_mesh.positions.reserve(copies * vertices);
    for (std::uint32_t k = 0; k < copies; ++k)
        for (std::size_t v = 0; v < vertices; ++v) {
            const Vec3d p = periodic_turn(position[v], turns[k]);
            wheel.copies_mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        }
    wheel.copies_mesh.hexes.reserve(copies * cells);
    for (std::uint32_t k = 0; k < copies; ++k)
        for (const Hex& h : sector.hexes) {
            Hex out;
            for (std::size_t i = 0; i < 8; ++i) out[i] = static_cast<std::uint32_t>(k * vertices + h[i]);
            wheel.copies_mesh.hexes.push_back(out);
        }
    wheel.mesh.hexes.reserve(copies * cells);
    for (std::uint32_t k = 0; k < copies; ++k)
        for (const Hex& h : sector.hexes) {
            Hex out;
            for (std::size_t i = 0; i < 8; ++i) out[i] = index[welds.find(k * vertices + h[i])];
            wheel.mesh.hexes.push_back(out);
        }
    return wheel;
}

}  // namespace cylacc
