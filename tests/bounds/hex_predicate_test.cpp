// The point-in-hexahedron predicate in float and double against independent references:
// points built from known parameters, the affine case solved in closed form, and
// interpolation of functions the schemes reproduce exactly.
#include <catch2/catch.hpp>

#include <random>

#include "format/geometry/hex_predicate.h"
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

namespace cylacc {
namespace {

// A boundary-layer cell of the full-scale inlet (synthetic:inlet:1, cell 535560, corners as the
// archive stores them): 3.2e-3 along the wall, 2.3e-5 thick in u. The residual test alone
// leaves u off by up to ε·S/t ≈ 2.7e-4 there, four times τ. Found by cylacc-validate --oracle
// 1000000 (seed 24301), which reported the point below as missed by every structure.
std::array<Vec3f, 8> inlet_wall_cell() {
    return {Vec3f{0x1.604a34p-5f, 0x1.e0eef8p-5f, 0x1.0cd662p-2f}, Vec3f{0x1.6063b4p-5f, 0x1.e1160ap-5f, 0x1.0cd662p-2f},
            Vec3f{0x1.4d4294p-5f, 0x1.ed0ab2p-5f, 0x1.0cd662p-2f}, Vec3f{0x1.4d2accp-5f, 0x1.ece16p-5f, 0x1.0cd662p-2f},
            Vec3f{0x1.60b166p-5f, 0x1.e2e844p-5f, 0x1.10255ep-2f}, Vec3f{0x1.60cad2p-5f, 0x1.e30f8p-5f, 0x1.10255ep-2f},
            Vec3f{0x1.4d9608p-5f, 0x1.eefa64p-5f, 0x1.10255ep-2f}, Vec3f{0x1.4d7e58p-5f, 0x1.eed0eap-5f, 0x1.10255ep-2f}};
}

std::array<Vec3d, 8> to_double(const std::array<Vec3f, 8>& c) {
    std::array<Vec3d, 8> out;
    for (int i = 0; i < 8; ++i) out[i] = {c[i].x, c[i].y, c[i].z};
    return out;
}

// The parameters of p in the cell by the double predicate, checked independently: they must
// map back to p by the trilinear map to within 1e-14 (4e-10 of the cell's thickness).
Vec3d reference_uvw(const std::array<Vec3d, 8>& cd, Vec3f p) {
    const Vec3d pd{p.x, p.y, p.z};
    const HexLocation<double> ref = locate_in_hex(cd, pd);
    REQUIRE(ref.converged);
    const Vec3d back = test::trilinear(cd, ref.uvw) - pd;
    REQUIRE(std::max({std::abs(back.x), std::abs(back.y), std::abs(back.z)}) < 1e-14);
    return ref.uvw;
}

double margin(Vec3d uvw) { return std::min({uvw.x, uvw.y, uvw.z, 1 - uvw.x, 1 - uvw.y, 1 - uvw.z}); }

}  // namespace

TEST_CASE("predicate: a point inside a thin inlet wall cell by twice tau is accepted in float") {
    const auto cf = inlet_wall_cell();
    const auto cd = to_double(cf);
    const Vec3f p{0x1.4fd89ep-5f, 0x1.ebf5cap-5f, 0x1.0da8ep-2f};
    const Vec3d ref = reference_uvw(cd, p);
    const double tau = HexPredicateTraits<float>::kTau;
    REQUIRE(margin(ref) > 2 * tau);  // u ≈ 0.99987: inside the u = 1 face by 1.3e-4
    const HexLocation<float> loc = locate_in_hex(cf, p);
    CHECK(loc.converged);
    CHECK(loc.inside);
    CHECK(std::abs(double(loc.uvw.x) - ref.x) < 1e-5);
    CHECK(std::abs(double(loc.uvw.y) - ref.y) < 1e-5);
    CHECK(std::abs(double(loc.uvw.z) - ref.z) < 1e-5);
}

TEST_CASE("predicate: the float verdict in a thin inlet wall cell matches double beyond twice tau") {
    const auto cf = inlet_wall_cell();
    const auto cd = to_double(cf);
    const double tau = HexPredicateTraits<float>::kTau;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(0.02, 0.98), depth(2.5, 6);
    std::size_t checked = 0;
    for (int n = 0; n < 800; ++n) {
        // Just inside or just outside a u face, the thin direction, then rounded to float.
        Vec3d uvw{0, unit(rng), unit(rng)};
        const double off = depth(rng) * tau * (n % 4 < 2 ? 1 : -1);
        uvw.x = n % 2 ? 1 - off : off;
        const Vec3d pd = test::trilinear(cd, uvw);
        const Vec3f p = test::to_float(pd);
        const Vec3d ref = reference_uvw(cd, p);
        if (std::abs(margin(ref)) <= 2 * tau) continue;  // rounding p to float moved it into the tie band
        const HexLocation<float> loc = locate_in_hex(cf, p);
        CHECK(loc.converged);
        CHECK(loc.inside == (margin(ref) > 0));
        ++checked;
    }
    CHECK(checked > 400);
}

}  // namespace cylacc
