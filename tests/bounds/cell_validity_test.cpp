// The Bernstein validity certificate (preprocess/bounds/cell_validity.h) against two references
// that share nothing with it: the determinant sampled densely in double, and the same certificate
// run in CGAL's exact rationals instead of the bake's filter and intervals.
#include <catch2/catch.hpp>

#include <CGAL/Exact_rational.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/bounds/cell_validity.h"
#include "preprocess/exact/exact_bounds_check.h"
#include "tests/bounds/corpus.h"

namespace cylacc {
namespace {

using Corners3 = std::array<std::array<double, 3>, 8>;

constexpr std::array<std::array<double, 3>, 8> kUnitCube = {
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};

double sampled_determinant(const Corners3& c, double u, double v, double w) {
    std::array<Vec3d, 8> p;
    for (int i = 0; i < 8; ++i) p[i] = {c[i][0], c[i][1], c[i][2]};
    const double iu = 1 - u, iv = 1 - v, iw = 1 - w;
    const Vec3d ju = (iv * iw) * (p[1] - p[0]) + (v * iw) * (p[2] - p[3]) + (iv * w) * (p[5] - p[4]) + (v * w) * (p[6] - p[7]);
    const Vec3d jv = (iu * iw) * (p[3] - p[0]) + (u * iw) * (p[2] - p[1]) + (iu * w) * (p[7] - p[4]) + (u * w) * (p[6] - p[5]);
    const Vec3d jw = (iu * iv) * (p[4] - p[0]) + (u * iv) * (p[5] - p[1]) + (u * v) * (p[6] - p[2]) + (iu * v) * (p[7] - p[3]);
    return dot(ju, cross(jv, jw));
}

// The smallest and largest determinant on a 17³ grid of the parameter cube.
std::array<double, 2> sampled_range(const Corners3& c) {
    double lo = INFINITY, hi = -INFINITY;
    constexpr int n = 16;
    for (int a = 0; a <= n; ++a)
        for (int b = 0; b <= n; ++b)
            for (int k = 0; k <= n; ++k) {
                const double d = sampled_determinant(c, double(a) / n, double(b) / n, double(k) / n);
                lo = std::min(lo, d);
                hi = std::max(hi, d);
            }
    return {lo, hi};
}

CellValidity exact_validity(const Corners3& c) {
    using Q = CGAL::Exact_rational;
    std::array<std::array<Q, 3>, 8> q;
    for (int i = 0; i < 8; ++i) q[i] = {Q(c[i][0]), Q(c[i][1]), Q(c[i][2])};
    return certify_validity<Q>(q, [](const Q& v) { return int(CGAL::sign(v)); });
}

// Unit cubes with every corner moved by N(0, σ²), rounded to multiples of 1/64 (exact in float32).
Corners3 perturbed_cube(std::mt19937_64& rng, double sigma) {
    std::normal_distribution<double> move(0, sigma);
    Corners3 c = kUnitCube;
    for (auto& p : c)
        for (double& x : p) x = std::round((x + move(rng)) * 64) / 64;
    return c;
}

Corners3 corners_of(const std::array<Vec3d, 8>& c) {
    Corners3 out;
    for (int i = 0; i < 8; ++i) out[i] = {c[i].x, c[i].y, c[i].z};
    return out;
}

}  // namespace

TEST_CASE("cell validity: simple cells get their classes") {
    CHECK(certify_cell_validity(kUnitCube) == CellValidity::kValid);
    Corners3 mirrored = kUnitCube;
    for (int i = 0; i < 4; ++i) std::swap(mirrored[i], mirrored[i + 4]);
    CHECK(certify_cell_validity(mirrored) == CellValidity::kValid);  // one sign, negative
    Corners3 prism = kUnitCube;
    prism[1] = prism[0];
    prism[5] = prism[4];  // det J = 0 along the collapsed edge only
    CHECK(certify_cell_validity(prism) == CellValidity::kValid);
    Corners3 pushed = kUnitCube;
    pushed[6] = {-0.4, -0.4, -0.2};  // through the opposite corner
    CHECK(certify_cell_validity(pushed) == CellValidity::kInvalid);
    Corners3 flat = kUnitCube;
    for (int i = 4; i < 8; ++i) flat[i][2] = 0;  // det J = 0 everywhere: one sign in the weak sense
    CHECK(certify_cell_validity(flat) == CellValidity::kValid);
}

TEST_CASE("cell validity: the corpus cell that folds between the corners and the centre") {
    const CellMesh mesh = corpus::degenerate_inverted_cells();
    const std::array<Vec3d, 8> c = stored_corners(mesh.view(), 7);
    const CellQuality q = assess_cell(c);
    CHECK(q.nine_point_valid);
    CHECK(q.validity == CellValidity::kInvalid);
    const auto [lo, hi] = sampled_range(corners_of(c));
    CHECK(lo < 0);  // the dense samples see the fold the 9 samples miss
    CHECK(hi > 0);
    CHECK(exact_validity(corners_of(c)) == CellValidity::kInvalid);
}

TEST_CASE("cell validity: certified classes agree with exact arithmetic and dense sampling") {
    std::mt19937_64 rng(20261222);
    int counts[3] = {0, 0, 0}, sampled_misses = 0;
    for (double sigma : {0.05, 0.2, 0.35, 0.5}) {
        for (int i = 0; i < 400; ++i) {
            const Corners3 c = perturbed_cube(rng, sigma);
            const CellValidity bake = certify_cell_validity(c);
            const CellValidity exact = exact_validity(c);
            ++counts[int(bake)];
            INFO("sigma " << sigma << " cell " << i);
            // The bake's filter and intervals may be less decided than exact numbers, never contrary.
            if (bake != CellValidity::kUndecided) CHECK(bake == exact);
            const auto [lo, hi] = sampled_range(c);
            const double scale = std::max(std::abs(lo), std::abs(hi));
            const bool samples_fold = lo < -1e-9 * scale && hi > 1e-9 * scale;
            // A fold the samples see is never certified valid; a certified fold the samples may miss.
            if (samples_fold) CHECK(bake == CellValidity::kInvalid);
            if (bake == CellValidity::kInvalid && !samples_fold) ++sampled_misses;
        }
    }
    std::printf("random cells: %d valid, %d invalid, %d undecided; %d certified folds the 17^3 samples miss\n",
                counts[0], counts[1], counts[2], sampled_misses);
    CHECK(counts[int(CellValidity::kValid)] > 100);    // the draw exercises both classes
    CHECK(counts[int(CellValidity::kInvalid)] > 100);
}

TEST_CASE("cell validity: the validity classes of the corpus") {
    int classes[3] = {0, 0, 0}, nine_point_only = 0;
    for (const CellMesh& mesh :
         {corpus::axis_inside_cells(), corpus::axis_vertex_cells(), corpus::axis_edge_cells(), corpus::axis_face_cells(),
          corpus::seam_hair_cells(), corpus::c_shaped_cells(), corpus::twisted_cells(64, 7),
          corpus::needle_pancake_cells(), corpus::tiny_far_cells(), corpus::degenerate_inverted_cells(),
          corpus::huge_cells()}) {
        for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
            const CellQuality q = assess_cell(stored_corners(mesh.view(), c));
            ++classes[int(q.validity)];
            nine_point_only += q.nine_point_valid && q.validity != CellValidity::kValid;
        }
    }
    std::printf("corpus: %d valid, %d invalid, %d undecided; %d valid by the corners and centre only\n", classes[0],
                classes[1], classes[2], nine_point_only);
    CHECK(nine_point_only >= 1);
    CHECK(classes[int(CellValidity::kInvalid)] >= 4);  // inverted, bowtie, near-axis inverted, folded between
}

}  // namespace cylacc

namespace cylacc {

TEST_CASE("cell validity: the exact check finds a folded cell stored without its flag") {
    const CellMesh mesh = corpus::degenerate_inverted_cells();
    std::vector<CellBounds<float>> bounds = compute_stored_bounds(mesh.view());
    const ExactCheckReport flagged = check_bounds_exact(mesh.view(), bounds);
    CHECK(flagged.inverted_unflagged == 0);
    CHECK(flagged.invalid_cells == 4);  // inverted, bowtie, near-axis inverted, folded between samples
    REQUIRE((bounds[7].flags & kCellInverted) != 0);
    bounds[7].flags &= static_cast<std::uint8_t>(~kCellInverted);  // as a bake that sampled 9 points stored it
    const ExactCheckReport unflagged = check_bounds_exact(mesh.view(), bounds);
    CHECK(unflagged.inverted_unflagged == 1);
}

}  // namespace cylacc
