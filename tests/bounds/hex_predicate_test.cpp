// The point-in-hexahedron predicate in float and double against independent references:
// points built from known parameters, the affine case solved in closed form, and
// interpolation of functions the schemes reproduce exactly.
#include <catch2/catch.hpp>

#include <random>

#include "format/hex_predicate.h"
#include "tests/bounds/bounds_checks.h"
#include "tests/bounds/corpus.h"

namespace cylacc {
namespace {

template <class T>
std::array<Vec3<T>, 8> cast_corners(const std::array<Vec3d, 8>& c) {
    std::array<Vec3<T>, 8> out;
    for (int i = 0; i < 8; ++i) out[i] = {T(c[i].x), T(c[i].y), T(c[i].z)};
    return out;
}

// A twisted, tapered cell, valid.
std::array<Vec3d, 8> twisted_corners() {
    std::array<Vec3d, 8> c = corpus::box_cell({1, 2, 3}, {2, 3.5, 4});
    c[6] = c[6] + Vec3d{0.3, -0.2, 0.25};
    c[4] = c[4] + Vec3d{-0.2, 0.1, 0};
    c[1] = c[1] + Vec3d{0.1, 0.2, -0.1};
    return c;
}

template <class T>
void recover_parameters(double tolerance) {
    const auto cd = twisted_corners();
    const auto ct = cast_corners<T>(cd);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int n = 0; n < 2000; ++n) {
        const Vec3d uvw{unit(rng), unit(rng), unit(rng)};
        const Vec3d p = test::trilinear(cd, uvw);
        const HexLocation<T> loc = locate_in_hex(ct, Vec3<T>{T(p.x), T(p.y), T(p.z)});
        REQUIRE(loc.converged);
        REQUIRE(loc.inside);
        CHECK(std::abs(double(loc.uvw.x) - uvw.x) < tolerance);
        CHECK(std::abs(double(loc.uvw.y) - uvw.y) < tolerance);
        CHECK(std::abs(double(loc.uvw.z) - uvw.z) < tolerance);
        CHECK(loc.iterations <= 6);
    }
}

}  // namespace

TEST_CASE("predicate: recovers the parameters of interior points in double") { recover_parameters<double>(1e-9); }
TEST_CASE("predicate: recovers the parameters of interior points in float") { recover_parameters<float>(2e-5); }

TEST_CASE("predicate: affine cell matches the closed-form inverse") {
    // X(u,v,w) = o + A·(u,v,w) for a parallelepiped: (u,v,w) = A⁻¹(p − o) by Cramer.
    const Vec3d o{0.5, -1, 2}, a{2, 0.3, 0}, b{-0.4, 1.5, 0.2}, c{0.1, 0.2, 0.7};
    std::array<Vec3d, 8> cd;
    for (int i = 0; i < 8; ++i)
        cd[i] = o + double(kHexCornerUvw[i][0]) * a + double(kHexCornerUvw[i][1]) * b + double(kHexCornerUvw[i][2]) * c;
    const double det = dot(a, cross(b, c));
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> box(-0.2, 1.2);
    std::size_t inside = 0;
    for (int n = 0; n < 3000; ++n) {
        const Vec3d p = o + box(rng) * a + box(rng) * b + box(rng) * c;
        const Vec3d d = p - o;
        const Vec3d ref{dot(d, cross(b, c)) / det, dot(a, cross(d, c)) / det, dot(a, cross(b, d)) / det};
        const HexLocation<double> loc = locate_in_hex(cd, p);
        const bool expect = ref.x >= 0 && ref.x <= 1 && ref.y >= 0 && ref.y <= 1 && ref.z >= 0 && ref.z <= 1;
        CHECK(loc.converged);
        CHECK(loc.inside == expect);
        if (loc.converged && loc.iterations > 0) {
            CHECK(std::abs(loc.uvw.x - ref.x) < 1e-9);
            CHECK(std::abs(loc.uvw.z - ref.z) < 1e-9);
        }
        inside += expect;
    }
    CHECK(inside > 1000);
}

TEST_CASE("predicate: points just outside a face by more than tau are rejected") {
    const auto cd = twisted_corners();
    const auto cf = cast_corners<float>(cd);
    const double tau = HexPredicateTraits<float>::kTau;
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> unit(0.05, 0.95);
    for (int n = 0; n < 600; ++n) {
        Vec3d uvw{unit(rng), unit(rng), unit(rng)};
        uvw[n % 3] = n % 2 ? 1 + 20 * tau : -20 * tau;
        const HexLocation<float> loc = locate_in_hex(cf, test::to_float(test::trilinear(cd, uvw)));
        CHECK(loc.converged);
        CHECK(!loc.inside);
    }
}

TEST_CASE("predicate: a collapsed cell reports non-convergence and no verdict") {
    std::array<Vec3f, 8> flat;
    for (int i = 0; i < 8; ++i) flat[i] = {float(kHexCornerUvw[i][0]), float(kHexCornerUvw[i][1]), 0.0f};
    const HexLocation<float> loc = locate_in_hex(flat, Vec3f{0.3f, 0.4f, 0.0f});
    CHECK(!loc.inside);
    // The centre maps to (0.5, 0.5, 0), not the point, and the Jacobian there is singular.
    CHECK(!loc.converged);
}

TEST_CASE("predicate: far outside the box is rejected without iterating") {
    const auto cf = cast_corners<float>(twisted_corners());
    const HexLocation<float> loc = locate_in_hex(cf, Vec3f{10, 10, 10});
    CHECK(loc.converged);
    CHECK(!loc.inside);
    CHECK(loc.iterations == 0);
    const HexLocation<float> nan = locate_in_hex(cf, Vec3f{std::nanf(""), 2.5f, 3.5f});
    CHECK(!nan.inside);
}

TEST_CASE("interpolation: trilinear reproduces trilinear functions and IDW hits corners within range") {
    const auto cd = twisted_corners();
    std::array<double, 8> values;
    for (int i = 0; i < 8; ++i) {
        const auto& q = kHexCornerUvw[i];
        values[i] = 1 + 2 * q[0] - 3 * q[1] + 0.5 * q[2] + 0.25 * q[0] * q[1] * q[2];
    }
    const Vec3d uvw{0.2, 0.7, 0.4};
    CHECK(interpolate_trilinear(values, uvw) == Approx(1 + 0.4 - 2.1 + 0.2 + 0.25 * 0.056).epsilon(1e-12));
    CHECK(interpolate_inverse_distance(cd, values, cd[3]) == values[3]);
    const double idw = interpolate_inverse_distance(cd, values, test::trilinear(cd, uvw));
    CHECK(idw >= *std::min_element(values.begin(), values.end()));
    CHECK(idw <= *std::max_element(values.begin(), values.end()));
    // Symmetric weights at the centre of a cube: the plain mean.
    const auto cube = corpus::box_cell({0, 0, 0}, {1, 1, 1});
    double mean = 0;
    for (double v : values) mean += v / 8;
    CHECK(interpolate_inverse_distance(cube, values, Vec3d{0.5, 0.5, 0.5}) == Approx(mean).epsilon(1e-12));
}

}  // namespace cylacc
