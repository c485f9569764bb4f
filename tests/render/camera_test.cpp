// Pins runtime/render/camera.h: orientation conventions, ray generation against an independent
// projection, degenerate views, and the --camera option.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "format/common/error.h"
#include "runtime/render/camera.h"

namespace cylacc {
namespace {

bool orthonormal(const Camera& c) {
    const double e = 1e-12;
    return std::abs(length(c.forward) - 1) < e && std::abs(length(c.right) - 1) < e &&
           std::abs(length(c.up) - 1) < e && std::abs(dot(c.forward, c.right)) < e &&
           std::abs(dot(c.forward, c.up)) < e && std::abs(dot(c.right, c.up)) < e &&
           // right-handed: right × up = −forward (the camera looks down its −z)
           length(cross(c.right, c.up) + c.forward) < e;
}

// Continuous pixel coordinates of a world point, written from the pinhole model directly
// (image plane at distance 1, half extents tan(fov/2)·aspect and tan(fov/2), row 0 at the top).
void project(const Camera& c, std::uint32_t w, std::uint32_t h, Vec3d p, double& px, double& py) {
    const Vec3d v = p - c.eye;
    const double z = dot(v, c.forward);
    const double th = std::tan(c.vertical_fov_deg * std::numbers::pi / 360.0);
    const double tw = th * double(w) / double(h);
    const double sx = dot(v, c.right) / (z * tw), sy = dot(v, c.up) / (z * th);
    px = (sx + 1) * 0.5 * w;
    py = (1 - sy) * 0.5 * h;
}

TEST_CASE("orbit conventions: azimuth about e3 from e1, elevation from the e1-e2 plane") {
    const Vec3d t{1, 2, 3};
    CHECK(length(camera_orbit(t, 0, 0, 2).eye - Vec3d{3, 2, 3}) < 1e-12);
    CHECK(length(camera_orbit(t, 90, 0, 2).eye - Vec3d{1, 4, 3}) < 1e-12);
    CHECK(length(camera_orbit(t, 0, 90, 2).eye - Vec3d{1, 2, 5}) < 1e-12);
    CHECK(length(camera_orbit(t, 0, -90, 2).eye - Vec3d{1, 2, 1}) < 1e-12);
    const Camera c = camera_orbit(t, 0, 0, 2);
    CHECK(length(c.up - Vec3d{0, 0, 1}) < 1e-12);  // the axis is up in a side view
    for (double az : {0.0, 37.0, 180.0, -45.0})
        for (double el : {-90.0, -30.0, 0.0, 25.0, 90.0}) {
            const Camera o = camera_orbit(t, az, el, 3);
            CHECK(orthonormal(o));
            CHECK(length(o.eye + 3.0 * o.forward - t) < 1e-12);
        }
}

TEST_CASE("pixel rays pass through the pixel a point projects to") {
    const Camera c = camera_look_at({4, -3, 2}, {0.2, 0.1, -0.3}, {0, 0, 1}, 40);
    const std::uint32_t w = 64, h = 48;  // non-square: aspect enters the horizontal extent
    for (const auto& [x, y] : {std::pair{0u, 0u}, {63u, 0u}, {0u, 47u}, {63u, 47u}, {17u, 30u}, {32u, 24u}}) {
        for (const bool use_float : {false, true}) {
            Vec3d origin, dir;
            if (use_float) {
                const Ray<float> r = generate_ray(make_ray_generator<float>(c, w, h), x, y);
                origin = {r.origin.x, r.origin.y, r.origin.z};
                dir = {r.direction.x, r.direction.y, r.direction.z};
            } else {
                const Ray<double> r = generate_ray(make_ray_generator<double>(c, w, h), x, y);
                origin = r.origin;
                dir = r.direction;
            }
            CHECK(std::abs(length(dir) - 1) < (use_float ? 1e-6 : 1e-14));
            double px = 0, py = 0;
            project(c, w, h, origin + 5.0 * dir, px, py);
            const double tol = use_float ? 1e-3 : 1e-9;
            CHECK(px == Approx(x + 0.5).margin(tol));
            CHECK(py == Approx(y + 0.5).margin(tol));
        }
    }
}

TEST_CASE("a point above and right of the target appears up and right in the image") {
    const Camera c = camera_look_at({0, -5, 0}, {0, 0, 0}, {0, 0, 1}, 30);
    double px = 0, py = 0;
    project(c, 101, 101, {0.3, 0, 0.2}, px, py);
    CHECK(px > 50.5);  // +x is to the right looking along +y with z up
    CHECK(py < 50.5);
    // The centre pixel of an odd image looks straight at the target.
    const Ray<double> r = generate_ray(make_ray_generator<double>(c, 101, 101), 50, 50);
    CHECK(length(r.direction - c.forward) < 1e-14);
}

TEST_CASE("look-at along the axis with the axis as up hint stays orthonormal") {
    for (const Vec3d eye : {Vec3d{0, 0, 5}, Vec3d{0, 0, -5}, Vec3d{1e-9, 0, 5}}) {
        const Camera c = camera_look_at(eye, {0, 0, 0}, {0, 0, 1});
        CHECK(orthonormal(c));
        CHECK(std::isfinite(c.right.x));
    }
    // A zero up hint also falls back instead of producing NaN.
    CHECK(orthonormal(camera_look_at({1, 2, 3}, {0, 0, 0}, {0, 0, 0})));
}

TEST_CASE("default camera frames the part's bounding sphere") {
    const AabbD box{{-1, -2, 0}, {3, 2, 5}};
    for (const double aspect : {1.0, 2.0, 0.5}) {
        const Camera c = default_camera_for(box, aspect);
        CHECK(orthonormal(c));
        const Vec3d centre{1, 0, 2.5};
        CHECK(length(c.eye + length(c.eye - centre) * c.forward - centre) < 1e-9);
        // The sphere's tangent cone from the eye just fits the narrower half field of view.
        const double radius = 0.5 * length(box.hi - box.lo);
        const double half_v = 15.0 * std::numbers::pi / 180.0;
        const double half = std::min(half_v, std::atan(std::tan(half_v) * aspect));
        CHECK(std::asin(radius / length(c.eye - centre)) == Approx(half).epsilon(1e-12));
        // Every box corner is in front of the camera and inside the frame.
        const std::uint32_t h = 100, w = static_cast<std::uint32_t>(100 * aspect);
        for (int k = 0; k < 8; ++k) {
            const Vec3d p{(k & 1) ? box.hi.x : box.lo.x, (k & 2) ? box.hi.y : box.lo.y, (k & 4) ? box.hi.z : box.lo.z};
            double px = 0, py = 0;
            project(c, w, h, p, px, py);
            CHECK(dot(p - c.eye, c.forward) > 0);
            CHECK((px >= 0 && px <= w && py >= 0 && py <= h));
        }
    }
    // Elevation 25° is above the e1-e2 plane through the centre, azimuth 30° in the first quadrant.
    const Camera c = default_camera_for(box);
    CHECK(c.eye.z > 2.5);
    CHECK(c.eye.x > 1);
    CHECK(c.eye.y > 0);
}

// The extents of points' images in screen coordinates [−1, 1], projected independently of the
// fitting code, and whether all of them are in front of the eye.
struct ScreenExtent {
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    bool in_front = true;
};
ScreenExtent screen_extent(const Camera& c, const std::vector<Vec3f>& points, double aspect) {
    ScreenExtent e;
    const double th = std::tan(c.vertical_fov_deg * std::numbers::pi / 360.0), tw = th * aspect;
    for (const Vec3f& q : points) {
        const Vec3d v = Vec3d{q.x, q.y, q.z} - c.eye;
        const double z = dot(v, c.forward);
        e.in_front = e.in_front && z > 0;
        const double x = dot(v, c.right) / (z * tw), y = dot(v, c.up) / (z * th);
        e.x_lo = std::min(e.x_lo, x), e.x_hi = std::max(e.x_hi, x);
        e.y_lo = std::min(e.y_lo, y), e.y_hi = std::max(e.y_hi, y);
    }
    return e;
}

TEST_CASE("fitted camera: the part's image is centred and spans the fill fraction of one side") {
    // A thin off-centre ring (the diffuser's shape), a flat disk and a tall thin column.
    std::vector<std::vector<Vec3f>> parts(3);
    for (int i = 0; i < 360; ++i) {
        const double a = i * std::numbers::pi / 180.0;
        for (const double z : {0.0, 0.05}) parts[0].push_back(Vec3f{float(5 + 2 * std::cos(a)), float(1 + 2 * std::sin(a)), float(z)});
        parts[1].push_back(Vec3f{float(std::cos(a)), float(std::sin(a)), 0.0f});
        for (int k = 0; k <= 10; ++k) parts[2].push_back(Vec3f{float(0.1 * std::cos(a)), float(0.1 * std::sin(a)), float(k)});
    }
    for (const double aspect : {1.0, 2.0, 0.5})
        for (const std::vector<Vec3f>& part : parts)
            for (const double elevation : {25.0, 0.0, 90.0}) {
                const Camera oriented = camera_orbit({0, 0, 0}, 30.0, elevation, 1.0);
                const Camera c = fit_camera_to_points(oriented, part, aspect);
                INFO("aspect " << aspect << " elevation " << elevation << " points " << part.size());
                CHECK(length(c.forward - oriented.forward) == 0.0);
                CHECK(length(c.up - oriented.up) == 0.0);
                const ScreenExtent e = screen_extent(c, part, aspect);
                CHECK(e.in_front);
                CHECK(std::max(e.x_hi - e.x_lo, e.y_hi - e.y_lo) / 2 == Approx(kFramingFill).epsilon(1e-6));
                CHECK((e.x_lo >= -kFramingFill - 1e-9 && e.x_hi <= kFramingFill + 1e-9));
                CHECK((e.y_lo >= -kFramingFill - 1e-9 && e.y_hi <= kFramingFill + 1e-9));
                CHECK(std::abs(e.x_lo + e.x_hi) < 1e-3);
                CHECK(std::abs(e.y_lo + e.y_hi) < 1e-3);
            }
}

TEST_CASE("resolve_camera fits the default view and an orbit without a distance to the points, and nothing else") {
    const std::vector<Vec3f> points{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {0, 0, 0.1f}, {4, 4, 0.1f}};
    const AabbD box{{0, 0, 0}, {4, 4, 0.1}};
    const Camera unfitted = resolve_camera(parse_camera_option("azimuth=30:elevation=25"), box);
    const Camera fitted = resolve_camera(parse_camera_option("azimuth=30:elevation=25"), box, 1.0, points);
    CHECK(length(fitted.forward - unfitted.forward) < 1e-12);
    // The bounding sphere leaves the flat part small; the fit brings the eye closer.
    CHECK(length(fitted.eye - Vec3d{2, 2, 0.05}) < length(unfitted.eye - Vec3d{2, 2, 0.05}));
    const ScreenExtent e = screen_extent(fitted, points, 1.0);
    CHECK(std::max(e.x_hi - e.x_lo, e.y_hi - e.y_lo) / 2 == Approx(kFramingFill).epsilon(1e-6));
    // With a target the eye stays on the line through it; distance= and eye= are taken as given.
    const Camera about = resolve_camera(parse_camera_option("azimuth=30:elevation=25:target=1,1,0"), box, 1.0, points);
    CHECK(length(cross(Vec3d{1, 1, 0} - about.eye, about.forward)) < 1e-9);
    const Camera far = resolve_camera(parse_camera_option("azimuth=30:elevation=25:distance=40"), box, 1.0, points);
    CHECK(length(far.eye - Vec3d{2, 2, 0.05}) == Approx(40.0));
    const Camera eye = resolve_camera(parse_camera_option("eye=9,9,9"), box, 1.0, points);
    CHECK(eye.eye == Vec3d{9, 9, 9});
}

TEST_CASE("camera option: eye/target/up form") {
    const CameraSpec s = parse_camera_option("eye=1,2,3:target=0,0.5,-1e-1:up=0,1,0");
    REQUIRE(s.eye);
    CHECK(*s.eye == Vec3d{1, 2, 3});
    CHECK(*s.target == Vec3d{0, 0.5, -0.1});
    CHECK(*s.up == Vec3d{0, 1, 0});
    const Camera c = resolve_camera(s, AabbD{{0, 0, 0}, {1, 1, 1}});
    CHECK(c.eye == Vec3d{1, 2, 3});
    CHECK(dot(c.up, Vec3d{0, 1, 0}) > 0);
    // Without a target the box centre is looked at.
    const Camera d = resolve_camera(parse_camera_option("eye=5,0.5,0.5"), AabbD{{0, 0, 0}, {1, 1, 1}});
    CHECK(length(d.forward - Vec3d{-1, 0, 0}) < 1e-12);
}

TEST_CASE("camera option: azimuth/elevation/distance form") {
    const AabbD box{{0, 0, 0}, {2, 2, 2}};
    const Camera c = resolve_camera(parse_camera_option("azimuth=90:elevation=0:distance=4"), box);
    CHECK(length(c.eye - Vec3d{1, 5, 1}) < 1e-12);
    const Camera d = resolve_camera(parse_camera_option("azimuth=30:elevation=20"), box);
    CHECK(length(d.eye - Vec3d{1, 1, 1}) == Approx(framing_distance(box, kDefaultVerticalFovDeg, 1.0)));
    const Camera e = resolve_camera(parse_camera_option("elevation=90:fov=50"), box);
    CHECK(e.vertical_fov_deg == 50);
    CHECK(orthonormal(e));
}

TEST_CASE("camera option: malformed text is rejected with the offending part named") {
    const auto message = [](const std::string& text) {
        try {
            parse_camera_option(text);
        } catch (const InputError& e) {
            CHECK(e.subject() == "--camera");
            return e.problem();
        }
        FAIL("accepted '" << text << "'");
        return std::string();
    };
    CHECK_THAT(message(""), Catch::Contains("expected"));
    CHECK_THAT(message("eye=1,2"), Catch::Contains("three comma-separated"));
    CHECK_THAT(message("eye=1,2,x"), Catch::Contains("finite number"));
    CHECK_THAT(message("eye=1,2,3,4"), Catch::Contains("three"));
    CHECK_THAT(message("eye=1,2,inf"), Catch::Contains("finite"));
    CHECK_THAT(message("zoom=2"), Catch::Contains("unknown key 'zoom'"));
    CHECK_THAT(message("azimuth"), Catch::Contains("key=value"));
    CHECK_THAT(message("azimuth=1:azimuth=2"), Catch::Contains("twice"));
    CHECK_THAT(message("eye=1,2,3:azimuth=3"), Catch::Contains("not both"));
    CHECK_THAT(message("target=1,2,3"), Catch::Contains("needs eye"));
    CHECK_THAT(message("azimuth=0:elevation=91"), Catch::Contains("[-90, 90]"));
    CHECK_THAT(message("azimuth=0:distance=0"), Catch::Contains("positive"));
    CHECK_THAT(message("azimuth=0:up=0,0,1"), Catch::Contains("'up'"));
    CHECK_THAT(message("eye=1,1,1:target=1,1,1"), Catch::Contains("differ"));
    CHECK_THAT(message("eye=1,1,1:fov=180"), Catch::Contains("field of view"));
    CHECK_THAT(message("azimuth=10:"), Catch::Contains("key=value"));
}

}  // namespace
}  // namespace cylacc
