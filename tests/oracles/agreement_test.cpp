// Pins preprocess/oracles/agreement.*: the harness reports zero mismatches for the brute-force
// locator, and catches locators that are wrong in known ways.
#include <catch2/catch.hpp>

#include "format/geometry/error_model.h"
#include "preprocess/bounds/cell_bounds_builder.h"

#include <cmath>
#include <iostream>
#include <numbers>

#include "oracle_test_meshes.h"
#include "preprocess/oracles/agreement.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/brute_force_locator.h"
#include "preprocess/oracles/cell_oracle.h"
#include "preprocess/oracles/surface_oracle.h"

using namespace cylacc;
using namespace cylacc::oracle_test;

namespace {

struct Setup {
    const CellMesh& mesh;
    BoundarySurface surface;
    CellOracle cells;
    SurfaceOracle rays;
    explicit Setup(const CellMesh& m)
        : mesh(m), surface(extract_boundary_surface(m.view())), cells(m.view()), rays(m.view(), surface) {}
};

}  // namespace

TEST_CASE("agreement points cover every kind and aim where they say") {
    const CellMesh mesh = pipe_around_axis();
    const BoundarySurface surface = extract_boundary_surface(mesh.view());
    AgreementConfig config;
    config.points = 6000;
    const auto points = draw_agreement_points(mesh.view(), surface, config);
    REQUIRE(points.size() == config.points);
    std::array<std::size_t, kSampleKindCount> per_kind{};
    std::size_t on_axis = 0, on_seam = 0;
    for (const SamplePoint& sp : points) {
        ++per_kind[static_cast<std::size_t>(sp.kind)];
        const double r = std::hypot(double(sp.p.x), double(sp.p.y));
        if (sp.kind == SampleKind::near_axis) {
            CHECK(r <= config.axis_width * 1.0 * 1.0001);  // r_max of the pipe is 1
            on_axis += r == 0 ? 1 : 0;
        }
        if (sp.kind == SampleKind::near_seam) {
            CHECK(sp.p.x >= 0);
            CHECK(std::fabs(sp.p.y) <= config.seam_width * 1.0001);
            on_seam += sp.p.y == 0 ? 1 : 0;
        }
    }
    for (std::size_t k = 0; k < kSampleKindCount; ++k) CHECK(per_kind[k] > 0);
    CHECK(on_axis > 0);
    CHECK(on_seam > 0);
    // Deterministic.
    const auto again = draw_agreement_points(mesh.view(), surface, config);
    bool same = true;
    for (std::size_t i = 0; i < points.size(); ++i) same = same && points[i].p == again[i].p && points[i].kind == again[i].kind;
    CHECK(same);
}

TEST_CASE("agreement run with the brute-force locator reports zero mismatches") {
    const std::vector<const CellMesh*> meshes = {&pump_mesh(PumpPart::rotor, 0.001), &pump_mesh(PumpPart::inlet, 0.002)};
    for (const CellMesh* mesh : meshes) {
        const Setup s(*mesh);
        const BruteForceLocator brute(mesh->view());
        const std::vector<NamedLocator> locators = {{"brute force", [&](Vec3f p) { return brute(p); }}};
        AgreementConfig config;
        config.points = 3000;
        const auto points = draw_agreement_points(mesh->view(), s.surface, config);
        const AgreementReport r = run_agreement(s.cells, s.rays, points, locators, config);
        std::cout << format_agreement_report(r);
        REQUIRE(r.locators.size() == 1);
        const LocatorReport& lr = r.locators[0];
        CHECK(lr.mismatches() == 0);
        CHECK(r.oracle_disagreements == 0);
        CHECK(lr.count(Outcome::same_cell) > config.points / 5);
        CHECK(lr.count(Outcome::same_cell) + lr.count(Outcome::both_none) == config.points);
        CHECK(lr.queries_per_second > 0);
        CHECK(r.cell_oracle_qps > 0);
        std::size_t judged = 0;
        for (std::uint64_t j : lr.surface_judged) judged += j;
        CHECK(judged > config.points / 2);
    }
}

TEST_CASE("agreement run catches wrong, missing and spurious answers") {
    const CellMesh mesh = cube_grid();
    const Setup s(mesh);
    const BruteForceLocator brute(mesh.view());
    const std::uint32_t cells = static_cast<std::uint32_t>(mesh.hexes.size());
    // Wrong in three known ways: every 5th found point reports the next cell (far from p for
    // most points), every 7th a found point is dropped, and points beyond x = 1.12 (outside the
    // grid, whose jittered vertices end by x = 1.1) get cell 0.
    std::size_t calls = 0;
    const std::vector<NamedLocator> locators = {
        {"brute force", [&](Vec3f p) { return brute(p); }},
        {"broken", [&](Vec3f p) -> std::optional<std::uint32_t> {
             const auto c = brute(p);
             ++calls;
             if (p.x > 1.12f) return 0u;
             if (!c) return std::nullopt;
             if (calls % 7 == 0) return std::nullopt;
             if (calls % 5 == 0) return (*c + cells / 2) % cells;
             return c;
         }},
    };
    AgreementConfig config;
    config.points = 3000;
    config.max_listed = 10;
    const auto points = draw_agreement_points(mesh.view(), s.surface, config);
    const AgreementReport r = run_agreement(s.cells, s.rays, points, locators, config);
    REQUIRE(r.locators.size() == 2);
    CHECK(r.locators[0].mismatches() == 0);
    const LocatorReport& bad = r.locators[1];
    CHECK(bad.count(Outcome::missed) > 0);
    CHECK(bad.count(Outcome::wrong_cell) > 0);
    CHECK(bad.count(Outcome::spurious) > 0);
    CHECK(bad.surface_mismatch_total() > 0);
    CHECK(bad.listed.size() == config.max_listed);
    for (const Mismatch& m : bad.listed) {
        CHECK(m.p == points[m.index].p);
        if (!m.surface) CHECK(is_mismatch(m.outcome));
    }
    const std::string text = format_agreement_report(r);
    CHECK(text.find("broken") != std::string::npos);
    CHECK(text.find("wrong-cell") != std::string::npos);
}

TEST_CASE("agreement run counts a cell just past a shared face as a tie, not a mismatch") {
    // Two cells sharing x = 1. A locator with a looser predicate answers cell 0 for points a
    // little beyond x = 1 (within the float predicate's tolerance): that is a face tie. Much
    // further, it is a wrong cell.
    const CellMesh mesh = structured_block(2, 1, 1, {0, 0, 0}, {2, 1, 1});
    const Setup s(mesh);
    const std::vector<SamplePoint> points = {
        {{1.0f + 3e-5f, 0.5f, 0.5f}, SampleKind::near_face},
        {{1.0f + 0.01f, 0.5f, 0.5f}, SampleKind::near_face},
        {{1.0f, 0.5f, 0.5f}, SampleKind::near_face},
    };
    const std::vector<NamedLocator> locators = {{"loose", [](Vec3f) { return std::optional<std::uint32_t>(0u); }},
                                                {"second", [](Vec3f p) {
                                                     return std::optional<std::uint32_t>(p.x >= 1.0f ? 1u : 0u);
                                                 }}};
    const AgreementReport r = run_agreement(s.cells, s.rays, points, locators);
    const auto kind = static_cast<std::size_t>(SampleKind::near_face);
    const LocatorReport& loose = r.locators[0];
    CHECK(loose.outcomes[kind][static_cast<std::size_t>(Outcome::face_tie)] == 1);
    CHECK(loose.outcomes[kind][static_cast<std::size_t>(Outcome::wrong_cell)] == 1);
    CHECK(loose.outcomes[kind][static_cast<std::size_t>(Outcome::same_cell)] == 1);
    const LocatorReport& second = r.locators[1];
    CHECK(second.outcomes[kind][static_cast<std::size_t>(Outcome::other_containing)] == 1);  // on the face: 0 and 1 hold it
    CHECK(second.cell_mismatches() == 0);
}

namespace {

// The bounds a bake would store without the error model's padding: the exact bounds rounded
// outward to float32 and nothing more (format/geometry/error_model.h steps 1 to 4 left out).
std::vector<CellBounds<float>> unpadded_bounds(const CellMeshView& mesh) {
    std::vector<CellBounds<float>> out(mesh.hexes.size());
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const CellBounds<double> exact = compute_cell_bounds(stored_corners(mesh, c));
        CellBounds<float>& b = out[c];
        for (int k = 0; k < 3; ++k) {
            b.box.lo[k] = round_down(exact.box.lo[k]);
            b.box.hi[k] = round_up(exact.box.hi[k]);
        }
        b.cyl_count = exact.cyl_count;
        b.flags = exact.flags;
        for (int i = 0; i < exact.cyl_count; ++i) {
            const CylBox<double>& e = exact.cyl[i];
            b.cyl[i] = {round_down(e.r_min), round_up(e.r_max), round_down(e.theta_min),
                        std::min(round_up(e.theta_max), kCylTwoPiF), round_down(e.h_min), round_up(e.h_max)};
        }
    }
    return out;
}

}  // namespace

TEST_CASE("agreement run fails structures built without the error model's padding, and passes the padded ones") {
    // The oracle judges with the double predicate and excuses no miss, so a structure whose boxes
    // are the exact bounds, rounded but not padded for the float conversion to (r, θ, h), loses
    // the points inside a cell by less than that conversion's error. The mesh's own vertices are
    // such points, on the boundary of their cells, where the extreme r and θ of a cell lie; the
    // drawn points come too.
    std::uint64_t unpadded_misses = 0;
    // A thin sector just past θ = 0, where the angle's absolute error is many of its ULPs, and
    // the rotor and diffuser.
    const CellMesh sector = cylindrical_block(1.0, 1.2, 1e-3, 0.05, 0.0, 0.1, 4, 16, 2, 0.2);
    for (const CellMesh* mesh : {&sector, &pump_mesh(PumpPart::rotor, 0.001), &pump_mesh(PumpPart::diffuser, 0.001)}) {
        const Setup s(*mesh);
        AgreementConfig config;
        config.points = 20000;
        std::vector<SamplePoint> points = draw_agreement_points(mesh->view(), s.surface, config);
        for (const Vec3f& v : mesh->positions) points.push_back({v, SampleKind::near_face});
        const FourStructures padded(compute_stored_bounds(mesh->view()));
        const FourStructures unpadded(unpadded_bounds(mesh->view()));
        const AgreementReport good = run_agreement(s.cells, s.rays, points, padded.locators(mesh->view()), config);
        const AgreementReport bad = run_agreement(s.cells, s.rays, points, unpadded.locators(mesh->view()), config);
        for (const LocatorReport& lr : good.locators) {
            INFO(lr.name);
            CHECK(lr.cell_mismatches() == 0);
            CHECK(lr.max_excused_share <= 1.0);
        }
        for (const LocatorReport& lr : bad.locators) {
            std::cout << "without padding, " << lr.name << ": " << lr.count(Outcome::missed) << " missed of "
                      << points.size() << "\n";
            unpadded_misses += lr.count(Outcome::missed);
        }
    }
    CHECK(unpadded_misses > 0);
}
