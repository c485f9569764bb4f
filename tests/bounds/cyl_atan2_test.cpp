// cyl_atan2 and the shader conversion against a double reference, and the GLSL sources the
// shaders will use compiled by glslangValidator.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

#include "format/geometry/cylindrical.h"

namespace cylacc {
namespace {

// Circular distance between a float angle and the exact angle of (x, y).
double angle_error(float y, float x) {
    const double ref = cyl_atan2(double(y), double(x));
    const double got = cyl_atan2(y, x);
    double d = std::abs(got - ref);
    return std::min(d, 2 * std::numbers::pi - d);
}

}  // namespace

TEST_CASE("atan2: float polynomial within its stated bound everywhere") {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), scale(-30, 30);
    double worst = 0;
    for (int n = 0; n < 400000; ++n) {
        const double t = angle(rng), r = std::exp2(scale(rng));
        const float x = float(r * std::cos(t)), y = float(r * std::sin(t));
        worst = std::max(worst, angle_error(y, x));
    }
    // Dense sweep of the reduced argument t = y/x ∈ [0, 1] in all eight octants.
    for (int n = 0; n <= 200000; ++n) {
        const float t = float(n) / 200000.0f;
        for (int oct = 0; oct < 8; ++oct) {
            float x = oct & 1 ? t : 1.0f, y = oct & 1 ? 1.0f : t;
            if (oct & 2) x = -x;
            if (oct & 4) y = -y;
            worst = std::max(worst, angle_error(y, x));
        }
    }
    std::printf("atan2: worst error %.3g rad (bound %.3g)\n", worst, double(kCylAtan2MaxError));
    CHECK(worst <= double(kCylAtan2MaxError));
    CHECK(worst > 1e-8);  // the check itself sees float rounding
}

TEST_CASE("atan2: range 0 to 2pi and the seam") {
    CHECK(cyl_atan2(0.0f, 1.0f) == 0.0f);
    CHECK(cyl_atan2(0.0f, 0.0f) == 0.0f);
    CHECK(cyl_atan2(-1e-30f, 1.0f) == 0.0f);  // 2π − 1e-30 rounds to 2π: returned as 0
    // 2π − 1e-7 lies within 1.8e-7 of kCylTwoPiF: either neighbour of the seam is right.
    CHECK((cyl_atan2(-1e-7f, 1.0f) == 0.0f || cyl_atan2(-1e-7f, 1.0f) > 6.2831f));
    CHECK(cyl_atan2(-1e-6f, 1.0f) < kCylTwoPiF);
    CHECK(cyl_atan2(-1e-6f, 1.0f) > 6.2831f);
    CHECK(cyl_atan2(1.0f, -1.0f) == Approx(0.75 * std::numbers::pi).epsilon(1e-6));
    CHECK(cyl_atan2(-0.0f, -1.0f) == Approx(std::numbers::pi).epsilon(1e-7));
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int n = 0; n < 100000; ++n) {
        const float a = cyl_atan2(u(rng), u(rng));
        REQUIRE(a >= 0.0f);
        REQUIRE(a < kCylTwoPiF);
    }
}

TEST_CASE("atan2: float radius within its stated error") {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> e(-60, 60);
    for (int n = 0; n < 200000; ++n) {
        const float x = float(std::exp2(e(rng))), y = float(-std::exp2(e(rng)));
        const Cyl<float> c = to_cylindrical(Vec3f{x, y, 1.5f});
        const double ref = std::hypot(double(x), double(y));
        REQUIRE(std::abs(double(c.r) - ref) <= ref * double(kCylRadiusRelError) + double(kCylRadiusAbsError));
        REQUIRE(c.h == 1.5f);
    }
}

TEST_CASE("shaders: cyl_math.glsl and hex_predicate.glsl compile as GLSL") {
    const std::string dir = std::string(CYLACC_SOURCE_DIR);
    if (std::system("glslangValidator --version > /dev/null 2>&1") != 0) {
        WARN("glslangValidator not found: GLSL check not run");
        return;
    }
    const std::string cmd = "glslangValidator -V -S comp -I" + dir + " " + dir +
                            "/tests/bounds/data/geometry_check.comp -o /tmp/cylacc_geometry_check.spv > /tmp/cylacc_geometry_check.log 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) (void)std::system("cat /tmp/cylacc_geometry_check.log");
    CHECK(rc == 0);
}

}  // namespace cylacc
