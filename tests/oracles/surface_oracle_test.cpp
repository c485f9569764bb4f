// Pins preprocess/oracles/surface_oracle.*: ray parity against the boundary agrees with the cell
// oracle on every point it judges, on hand-built meshes and the small pump parts; the band is
// what the bilinear deviation says it is; degenerate rays are detected and outvoted.
#include <catch2/catch.hpp>

#include <iostream>

#include "oracle_test_meshes.h"
#include "preprocess/oracles/agreement.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/cell_oracle.h"
#include "preprocess/oracles/surface_oracle.h"

using namespace cylacc;
using namespace cylacc::oracle_test;

namespace {

struct Tally {
    std::size_t judged = 0, inside = 0, disagree = 0;
    SurfaceOracleCounters counters;
};

Tally compare_oracles(const CellMesh& mesh, std::size_t n, const std::string& label) {
    const CellOracle cells(mesh.view());
    const BoundarySurface surface = extract_boundary_surface(mesh.view());
    const SurfaceOracle rays(mesh.view(), surface);
    AgreementConfig config;
    config.points = n;
    const std::vector<SamplePoint> points = draw_agreement_points(mesh.view(), surface, config);
    std::vector<Vec3f> p;
    for (const SamplePoint& sp : points) p.push_back(sp.p);
    std::vector<SurfaceQuery> verdicts(p.size());
    Tally t;
    t.counters = rays.classify_batch(p, verdicts, 2);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const SurfaceVerdict v = verdicts[i].verdict;
        if (v != SurfaceVerdict::inside && v != SurfaceVerdict::outside) continue;
        ++t.judged;
        const bool in_cell = cells.first({p[i].x, p[i].y, p[i].z}).has_value();
        t.inside += v == SurfaceVerdict::inside ? 1 : 0;
        if (in_cell != (v == SurfaceVerdict::inside)) {
            ++t.disagree;
            UNSCOPED_INFO("disagree at " << p[i].x << ' ' << p[i].y << ' ' << p[i].z << " ("
                                         << sample_kind_name(points[i].kind) << ") distance "
                                         << rays.distance_to_surface(p[i]));
        }
    }
    const SurfaceBand& b = rays.band();
    std::cout << "surface oracle " << label << ": " << p.size() << " points, judged " << t.judged << " (inside "
              << t.inside << "), in band " << t.counters.in_band << ", undetermined " << t.counters.undetermined
              << ", degenerate rays " << t.counters.degenerate_rays << " of " << t.counters.rays << " ("
              << t.counters.degenerate_hits << " hits), split votes " << t.counters.split_votes
              << ", disagreements " << t.disagree << "; band max deviation " << b.max_deviation << " mean "
              << b.mean_deviation << " reach " << b.reach << " floor " << b.floor << " max " << b.max_band << '\n';
    return t;
}

void check_oracles_agree(const CellMesh& mesh, std::size_t n, const std::string& label) {
    const Tally t = compare_oracles(mesh, n, label);
    CHECK(t.disagree == 0);
    // Not vacuous: most points are judged, both verdicts occur.
    CHECK(t.judged > n / 2);
    CHECK(t.inside > n / 10);
    CHECK(t.judged - t.inside > n / 10);
    CHECK(t.counters.split_votes == 0);
}

}  // namespace

TEST_CASE("surface oracle agrees with the cell oracle outside the band on hand-built meshes") {
    check_oracles_agree(cube_grid(), 3000, "cube grid");
    check_oracles_agree(pipe_around_axis(), 3000, "pipe");
    check_oracles_agree(annulus_across_seam(), 3000, "sector");
}

TEST_CASE("surface oracle agrees with the cell oracle outside the band on small pump parts") {
    for (const PumpCase& pc : kPumpCases) {
        INFO(pump_part_name(pc.part));
        check_oracles_agree(pump_mesh(pc.part, pc.scale), 4000, std::string(pump_part_name(pc.part)));
    }
}

TEST_CASE("surface oracle band is the bilinear deviation plus reach and floor") {
    // Flat faces: no deviation. A regular block's boundary quads are planar.
    const CellMesh flat = structured_block(2, 2, 2, {0, 0, 0}, {1, 1, 1});
    const BoundarySurface fs = extract_boundary_surface(flat.view());
    const SurfaceOracle fo(flat.view(), fs);
    CHECK(fo.band().max_deviation == 0);
    CHECK(fo.band().floor == Approx(1e-5 * std::sqrt(3.0)));
    // reach = τ(1+2τ)²·(3 edge lengths) + √3(ε+32u)·S with edge 0.5, S = 0.5.
    const double tau = HexPredicateTraits<float>::kTau, eps = HexPredicateTraits<float>::kConverge;
    CHECK(fo.band().reach == Approx(tau * (1 + 2 * tau) * (1 + 2 * tau) * 1.5 + std::sqrt(3.0) * (eps + 32 * 0x1p-24) * 0.5));

    // One cell whose top face is twisted: corner 6 lifted by h; |a − b + c − d|/4 = h/4.
    CellMesh twisted = structured_block(1, 1, 1, {0, 0, 0}, {1, 1, 1});
    const float h = 0.2f;
    twisted.positions[twisted.hexes[0][6]].z += h;
    const BoundarySurface ts = extract_boundary_surface(twisted.view());
    const SurfaceOracle to(twisted.view(), ts);
    CHECK(to.band().max_deviation == Approx(double(h) / 4));
    // Points right next to the twisted top, on either side, are not judged; far ones are.
    CHECK(to.classify({0.5f, 0.5f, 1.0f + h / 2 - 0.001f}).verdict == SurfaceVerdict::in_band);
    CHECK(to.classify({0.5f, 0.5f, 0.5f}).verdict == SurfaceVerdict::inside);
    CHECK(to.classify({0.5f, 0.5f, 2.0f}).verdict == SurfaceVerdict::outside);
    CHECK(to.classify({-0.5f, 0.5f, 0.5f}).verdict == SurfaceVerdict::outside);
}

TEST_CASE("surface oracle rays through edges and vertices abstain and are outvoted") {
    const CellMesh block = structured_block(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    const BoundarySurface s = extract_boundary_surface(block.view());
    // One ray along the first default direction passes exactly through the outer vertex (2,2,2)
    // from a point inside: the vertex hit is ambiguous; the other four directions decide.
    const Vec3d d = default_ray_directions()[0];
    const double t = 1.5 / d.z;  // from z = 0.5 to z = 2
    const Vec3f p{static_cast<float>(2 - t * d.x), static_cast<float>(2 - t * d.y), 0.5f};
    REQUIRE(p.x > 0);
    REQUIRE(p.y > 0);
    const SurfaceOracle o(block.view(), s);
    SurfaceOracleCounters c;
    const SurfaceQuery q = o.classify(p, &c);
    CHECK(q.abstained >= 1);
    CHECK(c.degenerate_rays >= 1);
    CHECK(c.degenerate_hits >= 1);
    CHECK(q.verdict == SurfaceVerdict::inside);
    CHECK(q.inside_votes >= 3);
    CHECK(q.outside_votes == 0);
}
