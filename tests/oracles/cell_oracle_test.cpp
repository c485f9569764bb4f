// Pins preprocess/oracles/cell_oracle.*: the Embree-backed oracle gives exactly the cells the
// double predicate accepts when run on every cell (brute force), on random and adversarial
// points — on faces, edges and corners, a hair off them, and at the far edge of the predicate's
// tolerance where only a correctly padded box still holds the point.
#include <catch2/catch.hpp>

#include <chrono>
#include <iostream>

#include "format/geometry/hex.h"
#include "format/geometry/hex_predicate.h"
#include "oracle_test_meshes.h"
#include "preprocess/oracles/agreement.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/brute_force_locator.h"
#include "preprocess/oracles/cell_oracle.h"

using namespace cylacc;
using namespace cylacc::oracle_test;

namespace {

std::array<Vec3d, 8> corners_of(const CellMesh& mesh, std::size_t c) {
    std::array<Vec3d, 8> out;
    for (std::size_t k = 0; k < 8; ++k) {
        const Vec3f p = mesh.positions[mesh.hexes[c][k]];
        out[k] = {p.x, p.y, p.z};
    }
    return out;
}

Vec3d trilinear(const std::array<Vec3d, 8>& c, Vec3d uvw) {
    Vec3d x{};
    for (std::size_t i = 0; i < 8; ++i) {
        const auto& k = kHexCornerUvw[i];
        const double w = (k[0] ? uvw.x : 1 - uvw.x) * (k[1] ? uvw.y : 1 - uvw.y) * (k[2] ? uvw.z : 1 - uvw.z);
        x += w * c[i];
    }
    return x;
}

// Points in double at parameters just inside the predicate's tolerance, τ·0.98 beyond [0,1]
// in one, two or three parameters: outside the corners' box for a cell whose corner lies there.
std::vector<Vec3d> tolerance_edge_points(const CellMesh& mesh, std::size_t count) {
    const double t = 0.98 * HexPredicateTraits<double>::kTau;
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t c = static_cast<std::size_t>(hash_unit(17 * i + 1) * double(mesh.hexes.size())) % mesh.hexes.size();
        Vec3d uvw;
        for (int a = 0; a < 3; ++a) {
            const double r = hash_unit(17 * i + 2 + std::uint64_t(a));
            uvw[a] = r < 0.4 ? -t : (r < 0.8 ? 1 + t : hash_unit(17 * i + 9 + std::uint64_t(a)));
        }
        out.push_back(trilinear(corners_of(mesh, c), uvw));
    }
    return out;
}

void check_equals_brute_force(const CellMesh& mesh, std::size_t float_points, std::size_t double_points) {
    const CellOracle oracle(mesh.view());
    const BruteForceLocator brute(mesh.view());
    const BoundarySurface surface = extract_boundary_surface(mesh.view());
    AgreementConfig config;
    config.points = float_points;
    const std::vector<SamplePoint> points = draw_agreement_points(mesh.view(), surface, config);
    std::size_t differ = 0, found = 0, shared = 0;
    for (const SamplePoint& sp : points) {
        const Vec3d p{sp.p.x, sp.p.y, sp.p.z};
        const auto expected = brute.containing(p);
        const auto got = oracle.containing(p);
        if (got != expected) {
            ++differ;
            if (differ < 5) UNSCOPED_INFO("differs at " << p.x << ' ' << p.y << ' ' << p.z << " kind " << sample_kind_name(sp.kind));
        }
        found += expected.empty() ? 0 : 1;
        shared += expected.size() > 1 ? 1 : 0;
        const auto first = oracle.first(p);
        CHECK(first == (expected.empty() ? std::nullopt : std::optional<std::uint32_t>(expected.front())));
    }
    std::size_t accepted = 0;
    for (const Vec3d& p : tolerance_edge_points(mesh, double_points)) {
        const auto expected = brute.containing(p);
        if (oracle.containing(p) != expected) ++differ;
        accepted += expected.empty() ? 0 : 1;
    }
    // The predicate accepts these by construction, up to its convergence slack on thin cells.
    CHECK(accepted >= double_points * 8 / 10);
    CHECK(differ == 0);
    // Not vacuous: many points were in cells, some on shared faces.
    CHECK(found > float_points / 5);
    CHECK(shared > 0);
}

// The positions of `count` agreement points (inside, near the boundary and outside) of a mesh.
std::vector<Vec3f> agreement_positions(const CellMesh& mesh, const BoundarySurface& surface, std::size_t count) {
    AgreementConfig config;
    config.points = count;
    std::vector<Vec3f> p;
    for (const SamplePoint& sp : draw_agreement_points(mesh.view(), surface, config)) p.push_back(sp.p);
    return p;
}

}  // namespace

TEST_CASE("cell oracle equals brute force on a jittered cube grid across the axis") {
    check_equals_brute_force(cube_grid(), 3000, 500);
}

TEST_CASE("cell oracle equals brute force on a pipe around the axis") {
    check_equals_brute_force(pipe_around_axis(), 3000, 500);
}

TEST_CASE("cell oracle equals brute force on an annulus across the seam") {
    check_equals_brute_force(annulus_across_seam(), 3000, 500);
}

TEST_CASE("cell oracle equals brute force on small pump parts") {
    for (const PumpCase& pc : kPumpCases) {
        INFO(pump_part_name(pc.part));
        check_equals_brute_force(pump_mesh(pc.part, pc.scale), 2000, 300);
    }
}

TEST_CASE("cell oracle first containing cell is the lowest index, and points off the mesh have none") {
    const CellMesh mesh = structured_block(2, 1, 1, {0, 0, 0}, {2, 1, 1});
    const CellOracle oracle(mesh.view());
    // On the shared face x = 1 both cells contain the point; the first is cell 0.
    CHECK(oracle.containing({1, 0.5, 0.5}) == std::vector<std::uint32_t>{0, 1});
    CHECK(oracle.first({1, 0.5, 0.5}) == 0u);
    CHECK(oracle.first({1.5, 0.5, 0.5}) == 1u);
    CHECK(oracle.first({2.001, 0.5, 0.5}) == std::nullopt);
    CHECK(oracle.first({-1e-6, 0.5, 0.5}) == std::nullopt);
    CHECK(oracle.first({0, 0, 0}) == 0u);  // a corner
    CellOracleCounters counters;
    oracle.first({0.5, 0.5, 0.5}, &counters);
    CHECK(counters.queries == 1);
    CHECK(counters.found == 1);
    CHECK(counters.cells_tested >= 1);
}

TEST_CASE("cell oracle batch queries are the single queries on any thread count") {
    const CellMesh& mesh = pump_mesh(PumpPart::inlet, 0.002);
    const CellOracle oracle(mesh.view());
    const BoundarySurface surface = extract_boundary_surface(mesh.view());
    const std::vector<Vec3f> p = agreement_positions(mesh, surface, 4000);
    std::vector<std::uint32_t> one(p.size()), two(p.size());
    const CellOracleCounters c1 = oracle.query_batch(p, one, 1);
    const CellOracleCounters c2 = oracle.query_batch(p, two, 2);
    CHECK(one == two);
    CHECK(c1 == c2);
    for (std::size_t i = 0; i < p.size(); i += 7) {
        const auto f = oracle.first({p[i].x, p[i].y, p[i].z});
        CHECK(one[i] == (f ? *f : kOracleNoCell));
    }
    std::vector<std::uint32_t> offsets, cells;
    oracle.query_batch_all(p, offsets, cells, 2);
    REQUIRE(offsets.size() == p.size() + 1);
    for (std::size_t i = 0; i < p.size(); ++i)
        CHECK((offsets[i + 1] > offsets[i] ? cells[offsets[i]] : kOracleNoCell) == one[i]);
}

TEST_CASE("cell oracle throughput against brute force on the same points") {
    using Clock = std::chrono::steady_clock;
    for (const PumpCase& pc : kPumpCases) {
        const CellMesh& mesh = pump_mesh(pc.part, pc.scale);
        const CellOracle oracle(mesh.view());
        const BruteForceLocator brute(mesh.view());
        const BoundarySurface surface = extract_boundary_surface(mesh.view());
        const std::vector<Vec3f> p = agreement_positions(mesh, surface, 2000);
        std::vector<std::uint32_t> out(p.size());
        auto t0 = Clock::now();
        oracle.query_batch(p, out, 1);
        const double s1 = std::chrono::duration<double>(Clock::now() - t0).count();
        t0 = Clock::now();
        oracle.query_batch(p, out, 2);
        const double s2 = std::chrono::duration<double>(Clock::now() - t0).count();
        t0 = Clock::now();
        std::size_t agree = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const auto b = brute(p[i]);
            agree += (b ? *b : kOracleNoCell) == out[i] ? 1 : 0;
        }
        const double sb = std::chrono::duration<double>(Clock::now() - t0).count();
        std::cout << "cell oracle " << pump_part_name(pc.part) << " (" << mesh.hexes.size() << " cells, " << p.size()
                  << " points): " << double(p.size()) / s1 << " q/s one thread, " << double(p.size()) / s2
                  << " q/s two threads; brute force " << double(p.size()) / sb << " q/s\n";
        CHECK(agree == p.size());
        CHECK(s1 < sb);  // the point of the oracle
    }
}
