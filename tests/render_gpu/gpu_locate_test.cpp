// Pins the traversal of shaders/raycast.comp against format/geometry/locate.h at given points: the
// same cell, the same (u, v, w) bit for bit and the same work counters, for every structure.
#include <iostream>
#include <random>

#include "gpu_scenes.h"

using namespace cylacc;

namespace {

// Points inside, on and around the part: random points in its box, the nodes (the most
// shared points), cell centres, and points on the seam plane θ = 0 and near the axis.
std::vector<Vec3f> probe_points(const test::PartScene& s, std::size_t random_count) {
    std::mt19937 rng(77u);
    std::vector<Vec3f> q;
    std::uniform_real_distribution<double> ux(s.bounds.lo.x, s.bounds.hi.x), uy(s.bounds.lo.y, s.bounds.hi.y),
        uz(s.bounds.lo.z, s.bounds.hi.z), unit(0.0, 1.0);
    for (std::size_t i = 0; i < random_count; ++i)
        q.push_back({static_cast<float>(ux(rng)), static_cast<float>(uy(rng)), static_cast<float>(uz(rng))});
    for (std::size_t i = 0; i < s.mesh.positions.size(); i += 3) q.push_back(s.mesh.positions[i]);
    for (std::size_t c = 0; c < s.mesh.hexes.size(); c += 5) {
        Vec3d m{};
        for (const Vec3f& p : s.corners(static_cast<std::uint32_t>(c))) m += 0.125 * Vec3d{p.x, p.y, p.z};
        q.push_back({static_cast<float>(m.x), static_cast<float>(m.y), static_cast<float>(m.z)});
    }
    for (std::size_t i = 0; i < random_count / 4; ++i) {
        q.push_back({static_cast<float>(s.bounds.hi.x * unit(rng)), 0.0f, static_cast<float>(uz(rng))});
        q.push_back({static_cast<float>(1e-3 * (unit(rng) - 0.5)), static_cast<float>(1e-3 * (unit(rng) - 0.5)),
                     static_cast<float>(uz(rng))});
    }
    return q;
}

void check_points(const test::PartScene& s) {
    VulkanContext context(test::validated());
    GpuRenderer renderer(context);
    const std::vector<Vec3f> points = probe_points(s, 3000);
    for (StructureKind structure : kAllStructures) {
        const GpuScene scene = s.upload(context, structure);
        const std::vector<GpuLocateResult> gpu = renderer.locate(scene, points);
        std::size_t found = 0, cell_mismatch = 0, uvw_mismatch = 0, count_mismatch = 0, value_mismatch = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            LocateCounters c;
            const std::uint32_t cell = s.locate(structure, points[i], c);
            const GpuLocateResult& g = gpu[i];
            if (g.cell != cell) ++cell_mismatch;
            if (g.cells_tested != c.cells_tested || g.internal_nodes != c.internal_nodes_visited ||
                g.leaf_nodes != c.leaf_nodes_visited || g.not_converged != c.not_converged ||
                g.invalid_references != c.invalid_references)
                ++count_mismatch;
            if (cell == kNoCell || g.cell != cell) continue;
            ++found;
            const HexLocation<float> loc = locate_in_hex(s.corners(cell), points[i]);
            if (!(loc.uvw == g.uvw)) ++uvw_mismatch;
            const float v = interpolate_trilinear(s.values(cell), loc.uvw);
            if (std::fabs(v - g.value) > 1e-6f * std::fabs(v) + 1e-6f) ++value_mismatch;
        }
        std::cout << s.name << " " << structure_name(structure) << ": " << points.size() << " points, " << found
                  << " found; mismatches: cell " << cell_mismatch << ", counters " << count_mismatch << ", uvw "
                  << uvw_mismatch << ", value " << value_mismatch << "\n";
        INFO(structure_name(structure));
        CHECK(found > points.size() / 4);
        CHECK(cell_mismatch == 0);
        CHECK(count_mismatch == 0);
        CHECK(uvw_mismatch == 0);
        CHECK(value_mismatch == 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

}  // namespace

TEST_CASE("gpu locate: rotor points give the CPU float cell, uvw and counters exactly") {
    check_points(test::rotor_scene());
}

TEST_CASE("gpu locate: inlet points (through the axis) give the CPU float cell, uvw and counters exactly") {
    check_points(test::inlet_scene());
}
