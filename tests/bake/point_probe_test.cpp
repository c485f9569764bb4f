// runtime/probe against brute force: the cells locate_points finds through every structure, with
// and without coherent location, on any number of threads, the predicate's (u, v, w) it returns,
// and the values probe_values interpolates there.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "bake_test_support.h"
#include "format/archive/scene_archive.h"
#include "format/geometry/hex_predicate.h"
#include "runtime/probe/point_probe.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

// World points: half uniform in the mesh's box, half along lines across it (coherent).
std::vector<Vec3d> probe_points(const SceneArchive& scene, std::size_t count) {
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const Vec3f& p : scene.mesh().positions) {
        lo = {std::min(lo.x, double(p.x)), std::min(lo.y, double(p.y)), std::min(lo.z, double(p.z))};
        hi = {std::max(hi.x, double(p.x)), std::max(hi.y, double(p.y)), std::max(hi.z, double(p.z))};
    }
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> t(0.0, 1.0);
    const auto in_box = [&] { return Vec3d{lo.x + t(rng) * (hi.x - lo.x), lo.y + t(rng) * (hi.y - lo.y), lo.z + t(rng) * (hi.z - lo.z)}; };
    std::vector<Vec3d> points;
    while (points.size() < count / 2) points.push_back(scene.mesh().frame.to_world(in_box()));
    while (points.size() < count) {
        const Vec3d a = in_box(), b = in_box();
        for (int k = 0; k < 100 && points.size() < count; ++k)
            points.push_back(scene.mesh().frame.to_world(a + (k / 99.0) * (b - a)));
    }
    return points;
}

std::array<Vec3f, 8> corners_of(const CellMeshView& mesh, std::uint32_t cell) {
    std::array<Vec3f, 8> corners;
    for (std::size_t k = 0; k < 8; ++k) corners[k] = mesh.positions[mesh.hexes[cell][k]];
    return corners;
}

}  // namespace

TEST_CASE("locate_points finds a cell exactly where brute force does, with the predicate's (u, v, w)") {
    const SceneArchive scene = SceneArchive::open(baked("full"));
    const std::vector<Vec3d> world = probe_points(scene, 4000);
    const AxisFramePoints points(scene, world);
    const CellMeshView mesh = scene.mesh();
    std::vector<std::uint32_t> expected(points.size());
    LocateCounters work;
    std::size_t found = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        expected[i] = locate_brute_force(mesh, points[i].hi, work);
        found += expected[i] != kNoCell;
    }
    REQUIRE(found > points.size() / 10);
    REQUIRE(found < points.size());
    for (StructureKind kind : scene.structures())
        for (bool coherent : {false, true})
            for (unsigned threads : {1u, 2u}) {
                INFO(structure_name(kind) << (coherent ? " coherent" : "") << ", threads " << threads);
                const PointLocations got = locate_points(scene, points, {kind, coherent, threads});
                CHECK(got.structure == kind);
                for (std::size_t i = 0; i < points.size(); ++i) {
                    REQUIRE((got.cells[i] == kNoCell) == (expected[i] == kNoCell));
                    if (got.cells[i] == kNoCell) {
                        CHECK(std::isnan(got.uvw[i].x));
                        continue;
                    }
                    // Grids without a walk answer the lowest-numbered cell, as brute force does.
                    if (is_grid(kind) && !coherent) CHECK(got.cells[i] == expected[i]);
                    const HexLocation<float> loc = locate_in_hex(corners_of(mesh, got.cells[i]), points[i].hi);
                    REQUIRE(loc.inside);
                    CHECK(std::memcmp(&loc.uvw, &got.uvw[i], sizeof(Vec3f)) == 0);
                }
            }
}

TEST_CASE("probe_values interpolates each field frame at the located (u, v, w), NaN outside") {
    const SceneArchive scene = SceneArchive::open(baked("full"));
    const std::vector<Vec3d> world = probe_points(scene, 1000);
    const AxisFramePoints points(scene, world);
    const PointLocations at = locate_points(scene, points, {});
    const std::vector<ProbeField> fields = default_probe_fields(scene);
    REQUIRE(!fields.empty());
    const std::vector<double> values = probe_values(scene, points, at, fields, Interpolation::kTrilinear, 2);
    const CellMeshView mesh = scene.mesh();
    for (std::size_t k = 0; k < fields.size(); ++k) {
        const std::span<const float> column = scene.field_values(fields[k].name, fields[k].frame);
        for (std::size_t i = 0; i < points.size(); ++i) {
            const double v = values[i * fields.size() + k];
            if (at.cells[i] == kNoCell) {
                CHECK(std::isnan(v));
                continue;
            }
            std::array<double, 8> corner_values;
            for (std::size_t c = 0; c < 8; ++c) corner_values[c] = column[mesh.hexes[at.cells[i]][c]];
            const Vec3d uvw{std::clamp(double(at.uvw[i].x), 0.0, 1.0), std::clamp(double(at.uvw[i].y), 0.0, 1.0),
                            std::clamp(double(at.uvw[i].z), 0.0, 1.0)};
            CHECK(v == interpolate_trilinear(corner_values, uvw));
        }
    }
    CHECK_THROWS_WITH(probe_values(scene, points, at, std::vector<ProbeField>{{"no-such-field", 0}},
                                   Interpolation::kTrilinear),
                      Catch::Contains("no-such-field"));
    const std::vector<Vec3d> bad = {{0, 0, 0}, {0, std::nan(""), 0}};
    CHECK_THROWS_WITH(check_finite_points(bad, "points.csv"), Catch::Contains("points.csv: point 1"));
}
