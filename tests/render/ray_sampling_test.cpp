// Pins runtime/render/ray_sampling.h: the slab test (including rays parallel to the faces), the global
// sample grid, the sample cap, opacity correction and front-to-back compositing against
// Beer–Lambert.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "runtime/render/ray_sampling.h"

namespace cylacc {
namespace {

template <class T>
bool inside(const Aabb<T>& b, Vec3<T> p, T eps) {
    for (int k = 0; k < 3; ++k)
        if (p[k] < b.lo[k] - eps || p[k] > b.hi[k] + eps) return false;
    return true;
}

TEMPLATE_TEST_CASE("slab test: rays parallel to faces, including -0 components", "", float, double) {
    using T = TestType;
    const Aabb<T> box{{T(-1), T(-2), T(0)}, {T(1), T(2), T(3)}};
    RayInterval<T> iv;
    for (const T zero : {T(0), T(-0.0)}) {
        // Along +x inside the y and z slabs.
        REQUIRE(intersect_ray_aabb<T>({T(-5), T(0), T(1)}, {T(1), zero, zero}, box, iv));
        CHECK(iv.t0 == T(4));
        CHECK(iv.t1 == T(6));
        // Along -x.
        REQUIRE(intersect_ray_aabb<T>({T(5), T(0), T(1)}, {T(-1), zero, zero}, box, iv));
        CHECK(iv.t0 == T(4));
        CHECK(iv.t1 == T(6));
        // Exactly in the face plane y = hi: the box is closed, the ray grazes it.
        REQUIRE(intersect_ray_aabb<T>({T(-5), T(2), T(1)}, {T(1), zero, zero}, box, iv));
        CHECK(iv.t0 == T(4));
        // Just outside the y slab: a miss, not a NaN-driven hit.
        CHECK_FALSE(intersect_ray_aabb<T>({T(-5), std::nextafter(T(2), T(3)), T(1)}, {T(1), zero, zero}, box, iv));
        CHECK_FALSE(intersect_ray_aabb<T>({T(-5), T(0), T(-1)}, {T(1), zero, zero}, box, iv));
        // Along the axis e3 (the usual axis view), x and y components zero.
        REQUIRE(intersect_ray_aabb<T>({T(0.5), T(-1), T(10)}, {zero, zero, T(-1)}, box, iv));
        CHECK(iv.t0 == T(7));
        CHECK(iv.t1 == T(10));
    }
    // Behind the eye: a miss.
    CHECK_FALSE(intersect_ray_aabb<T>({T(5), T(0), T(1)}, {T(1), T(0), T(0)}, box, iv));
}

TEMPLATE_TEST_CASE("slab test: eye inside the box starts at t = 0", "", float, double) {
    using T = TestType;
    const Aabb<T> box{{T(0), T(0), T(0)}, {T(1), T(1), T(1)}};
    RayInterval<T> iv;
    REQUIRE(intersect_ray_aabb<T>({T(0.5), T(0.5), T(0.5)}, {T(0), T(1), T(0)}, box, iv));
    CHECK(iv.t0 == T(0));
    CHECK(iv.t1 == T(0.5));
}

TEST_CASE("slab test agrees with a brute-force march on random rays") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3, 3);
    const AabbD box{{-1, -0.5, 0}, {1.5, 0.5, 2}};
    int hits = 0;
    for (int n = 0; n < 2000; ++n) {
        const Vec3d o{u(rng), u(rng), u(rng)};
        Vec3d d{u(rng), u(rng), u(rng)};
        if (n % 5 == 0) d[n % 3] = 0;  // a share of face-parallel rays
        d = (1.0 / length(d)) * d;
        RayInterval<double> iv;
        const bool hit = intersect_ray_aabb(o, d, box, iv);
        // Reference: march the ray finely and record where it is inside.
        double first = -1, last = -1;
        for (int k = 0; k <= 20000; ++k) {
            const double t = 12.0 * k / 20000.0;
            if (inside(box, o + t * d, 0.0)) {
                if (first < 0) first = t;
                last = t;
            }
        }
        if (first < 0) {
            // The march can miss a grazing chord shorter than its step; anything hit is short.
            if (hit) CHECK(iv.t1 - iv.t0 < 1e-2);
            continue;
        }
        ++hits;
        REQUIRE(hit);
        CHECK(iv.t0 == Approx(first).margin(1e-3));
        CHECK(iv.t1 == Approx(last).margin(1e-3));
    }
    CHECK(hits > 100);
}

TEMPLATE_TEST_CASE("samples lie on the global grid between entry and exit and number about chord over step", "", float,
                   double) {
    using T = TestType;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 50);
    for (int n = 0; n < 500; ++n) {
        const T t0 = static_cast<T>(u(rng)), t1 = t0 + static_cast<T>(u(rng) * 0.2);
        const T step = static_cast<T>(0.001 + u(rng) * 0.001);
        const RayInterval<T> iv{t0, t1};
        std::vector<T> ts;
        RayMarchParams<T> p;
        p.step = step;
        const auto r = march_ray(iv, p, [&](T t, Rgba<T>&) {
            ts.push_back(t);
            return false;
        });
        CHECK(r.samples == ts.size());
        CHECK_FALSE(r.truncated);
        const double chord = double(t1) - double(t0);
        CHECK(std::abs(double(ts.size()) - chord / double(step)) <= 1.0 + 1e-3 * chord / double(step));
        for (std::size_t i = 0; i < ts.size(); ++i) {
            CHECK(ts[i] >= t0);
            CHECK(ts[i] < t1);
            const double k = double(ts[i]) / double(step) - 0.5;
            CHECK(std::abs(k - std::round(k)) < (sizeof(T) == 4 ? 1e-2 : 1e-9));
        }
        // The grid point just before the first sample lies before t0, so none was skipped.
        if (!ts.empty()) CHECK(ts.front() - step < t0);
    }
}

TEST_CASE("sample positions do not move when the box grows") {
    const double step = 0.01;
    std::vector<double> small, big;
    RayMarchParams<double> p;
    p.step = step;
    march_ray(RayInterval<double>{1.2345, 1.6}, p, [&](double t, Rgba<double>&) { small.push_back(t); return false; });
    march_ray(RayInterval<double>{0.9, 2.0}, p, [&](double t, Rgba<double>&) { big.push_back(t); return false; });
    REQUIRE_FALSE(small.empty());
    std::size_t found = 0;
    for (const double t : small)
        for (const double b : big) found += t == b ? 1 : 0;
    CHECK(found == small.size());
}

TEST_CASE("the sample cap truncates and says so") {
    RayMarchParams<double> p;
    p.step = 0.001;
    p.max_samples = 100;
    const auto r = march_ray(RayInterval<double>{0, 1}, p, [](double, Rgba<double>&) { return false; });
    CHECK(r.samples == 100);
    CHECK(r.truncated);
    CHECK(count_samples(RayInterval<double>{0, 1}, 0.001, 2000) == 1000);
    // A box more than 2^24 steps away cannot be sampled on an exact float grid: truncated, not empty.
    p.step = 1;
    const auto far = march_ray(RayInterval<double>{1e8, 1e8 + 10}, p, [](double, Rgba<double>&) { return false; });
    CHECK(far.samples == 0);
    CHECK(far.truncated);
}

TEST_CASE("front-to-back compositing equals back-to-front over") {
    Rgba<double> acc;
    const Rgba<double> a{1, 0, 0, 0}, b{0, 0, 1, 0};
    composite_front_to_back(acc, a, 0.5);
    composite_front_to_back(acc, b, 0.4);
    // Back to front: b over background, then a over that.
    const double blue = 0.4, red = 0.5;
    const double out_b = red * 0 + (1 - red) * blue;
    CHECK(acc.r == Approx(0.5));
    CHECK(acc.b == Approx(out_b));
    CHECK(acc.a == Approx(1 - (1 - 0.5) * (1 - 0.4)));
}

TEMPLATE_TEST_CASE("a constant medium composites to the Beer-Lambert result", "", float, double) {
    using T = TestType;
    const double alpha_ref = 0.02, reference = 0.01, L = 0.8;
    const double sigma = -std::log(1 - alpha_ref) / reference;  // extinction per unit length
    const Rgba<double> colour{0.9, 0.5, 0.2, alpha_ref};
    for (const double step : {0.01, 0.004, 0.001}) {
        RayMarchParams<T> p;
        p.step = static_cast<T>(step);
        p.step_over_reference = static_cast<T>(step / reference);
        p.termination_alpha = T(2);
        const auto r = march_ray(RayInterval<T>{T(0), static_cast<T>(L)}, p, [&](T, Rgba<T>& c) {
            c = {T(colour.r), T(colour.g), T(colour.b), T(colour.a)};
            return true;
        });
        // The chord is a whole number of steps, so the discrete sum has no boundary error.
        CHECK(r.samples == static_cast<std::uint32_t>(std::lround(L / step)));
        const double transmitted = std::exp(-sigma * L);
        const double tol = sizeof(T) == 4 ? 1e-4 : 1e-12;
        CHECK(double(r.color.a) == Approx(1 - transmitted).margin(tol));
        CHECK(double(r.color.r) == Approx(colour.r * (1 - transmitted)).margin(tol));
        CHECK(double(r.color.b) == Approx(colour.b * (1 - transmitted)).margin(tol));
    }
}

TEST_CASE("opacity correction makes two step sizes agree on a homogeneous medium") {
    const double reference = 0.005;
    const auto render = [&](double step, bool corrected) {
        RayMarchParams<double> p;
        p.step = step;
        p.step_over_reference = corrected ? step / reference : 1.0;
        p.termination_alpha = 2;
        return march_ray(RayInterval<double>{0, 0.6}, p, [](double, Rgba<double>& c) {
                   c = {1, 1, 1, 0.01};
                   return true;
               })
            .color.a;
    };
    CHECK(render(0.01, true) == Approx(render(0.0025, true)).epsilon(1e-12));
    // Without the correction the finer step is visibly more opaque: the test can tell.
    CHECK(render(0.0025, false) > render(0.01, false) * 1.5);
}

TEST_CASE("early termination stops at the threshold") {
    RayMarchParams<double> p;
    p.step = 0.01;
    p.termination_alpha = 0.99;
    const auto r = march_ray(RayInterval<double>{0, 10}, p, [](double, Rgba<double>& c) {
        c = {1, 1, 1, 0.3};
        return true;
    });
    CHECK(r.terminated);
    // 1 − 0.7^n ≥ 0.99 first at n = 13.
    CHECK(r.samples == 13);
    CHECK(r.color.a >= 0.99);
    p.termination_alpha = 2;
    CHECK(march_ray(RayInterval<double>{0, 10}, p, [](double, Rgba<double>& c) {
              c = {1, 1, 1, 0.3};
              return true;
          }).samples == 1000);
}

}  // namespace
}  // namespace cylacc
