// Watertightness of the float predicate on shared-vertex meshes: a point inside a cell is
// claimed by that cell alone, a point on a shared face, edge or vertex by one or more of the
// cells sharing it and by no other, a point outside the mesh by none. Claims go through the
// stored AABB first, the way a structure would, so a stored bound that cut off an accepted
// point would show up as a lost claim.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>

#include "tests/bounds/bounds_checks.h"
#include "tests/bounds/corpus.h"

namespace cylacc {
namespace {

class Claimer {
public:
    explicit Claimer(const CellMesh& mesh) : mesh_(mesh), bounds_(compute_stored_bounds(mesh.view(), 1)) {
        for (std::size_t c = 0; c < mesh.hexes.size(); ++c) corners_.push_back(test::float_corners(mesh.view(), c));
    }
    std::vector<std::size_t> claim(Vec3f p) {
        std::vector<std::size_t> out;
        for (std::size_t c = 0; c < corners_.size(); ++c) {
            if (!contains(bounds_[c].box, p)) continue;
            const HexLocation<float> loc = locate_in_hex(corners_[c], p);
            if (!loc.converged) ++not_converged;
            if (loc.inside) {
                out.push_back(c);
                if (!cyl_bounds_contain(bounds_[c], p)) ++cyl_misses;
            }
        }
        return out;
    }
    std::size_t not_converged = 0, cyl_misses = 0;

private:
    const CellMesh& mesh_;
    std::vector<CellBounds<float>> bounds_;
    std::vector<std::array<Vec3f, 8>> corners_;
};

// The cells of a structured mesh sharing the grid vertex (i, j, k) (j periodic if wrap).
std::set<std::size_t> cells_at_vertex(const corpus::StructuredMesh& m, long i, long j, long k, bool wrap) {
    std::set<std::size_t> out;
    for (long dk = -1; dk <= 0; ++dk)
        for (long dj = -1; dj <= 0; ++dj)
            for (long di = -1; di <= 0; ++di) {
                long ci = i + di, cj = j + dj, ck = k + dk;
                if (wrap) cj = (cj + long(m.nj)) % long(m.nj);
                if (ci < 0 || cj < 0 || ck < 0 || ci >= long(m.ni) || cj >= long(m.nj) || ck >= long(m.nk)) continue;
                out.insert(std::size_t((ck * long(m.nj) + cj) * long(m.ni) + ci));
            }
    return out;
}

struct WatertightFigures {
    std::size_t interior = 0, interior_bad = 0;
    std::size_t shared = 0, shared_lost = 0, shared_foreign = 0, shared_double = 0;
    std::size_t outside = 0, outside_claimed = 0;
};

WatertightFigures run_watertight(const corpus::StructuredMesh& m, bool wrap, std::size_t per_cell,
                                 const std::vector<Vec3f>& outside_points, const char* name) {
    Claimer claimer(m.mesh);
    WatertightFigures f;
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0, 1);
    for (std::size_t c = 0; c < m.mesh.hexes.size(); ++c) {
        const auto cd = stored_corners(m.mesh.view(), c);
        const long ci = long(c % m.ni), cj = long(c / m.ni % m.nj), ck = long(c / (m.ni * m.nj));
        for (std::size_t n = 0; n < per_cell; ++n) {
            // Interior.
            Vec3d uvw{0.01 + 0.98 * unit(rng), 0.01 + 0.98 * unit(rng), 0.01 + 0.98 * unit(rng)};
            const std::vector<std::size_t> in = claimer.claim(test::to_float(test::trilinear(cd, uvw)));
            ++f.interior;
            if (in.size() != 1 || in[0] != c) ++f.interior_bad;
            // On a face (kind 0), an edge (1) or a vertex (2) of this cell, at the high side in
            // the chosen parameters so that the sharing cells follow from the grid indices.
            const int kind = int(n % 3);
            std::array<bool, 3> snapped{false, false, false};
            const int first = int(n / 3 % 3);
            for (int s = 0; s <= kind; ++s) snapped[std::size_t((first + s) % 3)] = true;
            for (int k = 0; k < 3; ++k)
                if (snapped[std::size_t(k)]) uvw[k] = 1;
            const std::vector<std::size_t> on = claimer.claim(test::to_float(test::trilinear(cd, uvw)));
            // The cells allowed to claim it: those around the grid vertex nearest to it, a superset
            // of the cells sharing the snapped face, edge or vertex.
            const long vi = ci + (uvw.x > 0.5 ? 1 : 0), vj = cj + (uvw.y > 0.5 ? 1 : 0), vk = ck + (uvw.z > 0.5 ? 1 : 0);
            const std::set<std::size_t> sharing = cells_at_vertex(m, vi, vj, vk, wrap);
            ++f.shared;
            if (on.empty()) ++f.shared_lost;
            for (std::size_t cell : on)
                if (!sharing.count(cell)) ++f.shared_foreign;
            if (on.size() > 1) ++f.shared_double;
        }
    }
    for (const Vec3f& p : outside_points) {
        ++f.outside;
        if (!claimer.claim(p).empty()) ++f.outside_claimed;
    }
    std::printf("watertight %s: cells %zu; interior %zu (wrong claims %zu); shared face/edge/vertex %zu "
                "(lost %zu, claimed by a non-sharing cell %zu, by several sharing cells %zu = %.1f%%); "
                "outside %zu (claimed %zu); not converged %zu; claimed outside the cyl bounds %zu\n",
                name, m.mesh.hexes.size(), f.interior, f.interior_bad, f.shared, f.shared_lost, f.shared_foreign,
                f.shared_double, 100.0 * double(f.shared_double) / double(f.shared), f.outside, f.outside_claimed,
                claimer.not_converged, claimer.cyl_misses);
    CHECK(claimer.cyl_misses == 0);
    return f;
}

void require_watertight(const WatertightFigures& f) {
    CHECK(f.interior_bad == 0);
    CHECK(f.shared_lost == 0);
    CHECK(f.shared_foreign == 0);
    CHECK(f.outside_claimed == 0);
}

}  // namespace

TEST_CASE("watertight: jittered pipe around the axis and across the seam") {
    const corpus::StructuredMesh m = corpus::pipe_mesh(3, 24, 3, 0.25, 5);
    // Outside: inside the inner polygon, beyond the outer radius, below and above.
    std::vector<Vec3f> outside;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(0, 1);
    const double inner = std::cos(std::numbers::pi / 24);
    for (int n = 0; n < 4000; ++n) {
        const double t = 2 * std::numbers::pi * unit(rng), h = unit(rng);
        const double r = n % 3 == 0 ? (inner - 1e-3) * unit(rng) : (n % 3 == 1 ? 2.001 + unit(rng) : 1.5);
        const double z = n % 3 == 2 ? (n % 2 ? -1e-3 - unit(rng) : 1.001 + unit(rng)) : h;
        outside.push_back(test::to_float({r * std::cos(t), r * std::sin(t), z}));
    }
    require_watertight(run_watertight(m, true, 60, outside, "pipe"));
}

TEST_CASE("watertight: jittered block through the axis") {
    const corpus::StructuredMesh m = corpus::axis_block_mesh(6, 3, 0.2, 8);
    std::vector<Vec3f> outside;
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (int n = 0; n < 4000; ++n) {
        Vec3d p{unit(rng), unit(rng), 0.5 + 0.5 * unit(rng)};
        p[n % 3] = (n % 3 == 2) ? (n % 2 ? 1.001 + 0.5 * (unit(rng) + 1) : -1e-3 - 0.5 * (unit(rng) + 1))
                                : (n % 2 ? 1 : -1) * (1.001 + 0.5 * (unit(rng) + 1));
        outside.push_back(test::to_float(p));
    }
    const auto exact_flags = [&](std::size_t c) { return compute_cell_bounds(stored_corners(m.mesh.view(), c)).flags; };
    std::size_t on_axis = 0;
    for (std::size_t c = 0; c < m.mesh.hexes.size(); ++c) on_axis += (exact_flags(c) & kCellOnAxis) != 0;
    CHECK(on_axis == 4 * 3);  // the four columns around the axis vertex line, three layers
    require_watertight(run_watertight(m, false, 60, outside, "axis_block"));
}

TEST_CASE("watertight: corpus property on the pipe and the block") {
    test::check_mesh_properties("pipe", corpus::pipe_mesh(3, 24, 3, 0.25, 5).mesh, 1500);
    test::check_mesh_properties("axis_block", corpus::axis_block_mesh(6, 3, 0.2, 8).mesh, 1500);
}

}  // namespace cylacc
