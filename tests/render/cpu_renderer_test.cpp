// Pins runtime/render/cpu_renderer.h on an analytic volume (a radial "cone" field in a sphere, given by
// a lambda): the image's symmetry, the centre pixel against an independently integrated emission-
// absorption line integral, the per-pixel counters, the float mode, threading and errors.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "format/common/error.h"
#include "runtime/render/cpu_renderer.h"

namespace cylacc {
namespace {

constexpr double kRadius = 0.8;
const AabbD kBox{{-1, -1, -1}, {1, 1, 1}};

// Value 1 at the centre falling linearly to 0 at the sphere; no cell outside it. Each query
// "tests" one cell and visits two internal nodes; a found sample visits one leaf.
std::optional<double> cone(const Vec3d& p, SampleCounters& c) {
    c.cells_tested += 1;
    c.internal_nodes_visited += 2;
    const double r = length(p);
    if (r > kRadius) return std::nullopt;
    c.leaf_nodes_visited += 1;
    return 1.0 - r / kRadius;
}

// Grey colour = value, opacity 0.01·value per reference step: thin enough that no ray saturates.
TransferFunction thin_grey() {
    TransferFunction tf = builtin_transfer_function("grayscale");
    tf.opacity = {{0, 0}, {1, 0.01}};
    tf.set_range(0, 1);
    return tf;
}

CpuRenderConfig small_config() {
    CpuRenderConfig c;
    c.settings.width = 33;
    c.settings.height = 33;
    c.settings.step = 0.02;
    c.settings.reference_step = 0.01;
    c.threads = 2;
    return c;
}

// The emission-absorption integral along a chord through the centre, from s = a to s = b (s the
// signed distance from the centre), by a fine midpoint rule independent of the renderer:
// colour = ∫ c(v) σ(v) T(s) ds, alpha = 1 − T(b), σ(v) = −ln(1 − α(v)) / reference.
Rgba<double> integrate_chord(double a, double b, double reference) {
    const int n = 200000;
    const double ds = (b - a) / n;
    double transmittance = 1, colour = 0;
    for (int i = 0; i < n; ++i) {
        const double s = a + (i + 0.5) * ds;
        const double v = std::abs(s) < kRadius ? 1 - std::abs(s) / kRadius : 0;
        const double sigma = -std::log(1 - 0.01 * v) / reference;
        const double absorbed = 1 - std::exp(-sigma * ds);
        colour += transmittance * absorbed * v;
        transmittance *= 1 - absorbed;
    }
    return {colour, colour, colour, 1 - transmittance};
}

TEST_CASE("a view along the axis of a spherical field is mirror symmetric") {
    const Camera camera = camera_orbit({0, 0, 0}, 0, 90, 4, 60);
    RenderStats stats;
    const Image image = render_cpu(camera, kBox, thin_grey(), cone, small_config(), &stats);
    const ImageChannel* samples = image.channel(kChannelSamplesTaken);
    REQUIRE(samples != nullptr);
    const std::uint32_t n = 33;
    for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
            const auto& p = image.rgba(x, y);
            for (const auto& [mx, my] : {std::pair{n - 1 - x, y}, {x, n - 1 - y}, {y, x}}) {
                const auto& q = image.rgba(mx, my);
                for (int k = 0; k < 4; ++k) CHECK(p[k] == Approx(q[k]).margin(1e-6));
            }
            CHECK(samples->uints[image.index(x, y)] == samples->uints[image.index(n - 1 - x, y)]);
        }
    // The centre is the brightest pixel, and brightness falls off towards the rim.
    // (The sphere spans about ±5.7 pixels around the centre.)
    CHECK(image.rgba(16, 16)[3] > image.rgba(16, 14)[3]);
    CHECK(image.rgba(16, 14)[3] > image.rgba(16, 12)[3]);
    CHECK(image.rgba(16, 12)[3] > 0);
    CHECK(image.rgba(16, 10)[3] == 0);
    // The corners look past the box: no hit, no samples, nothing drawn.
    CHECK(image.rgba(0, 0)[3] == 0);
    CHECK(samples->uints[0] == 0);
    CHECK(stats.rays == n * n);
    CHECK(stats.rays_hit < stats.rays);
    CHECK(stats.rays_terminated == 0);
}

TEST_CASE("the centre pixel matches the emission-absorption integral") {
    const Camera camera = camera_orbit({0, 0, 0}, 0, 90, 4, 60);
    const Image image = render_cpu(camera, kBox, thin_grey(), cone, small_config());
    const Rgba<double> want = integrate_chord(-1, 1, 0.01);
    const auto& got = image.rgba(16, 16);
    CHECK(want.a > 0.5);  // a non-trivial opacity, so the comparison has teeth
    CHECK(got[3] == Approx(want.a).epsilon(2e-3));
    CHECK(got[0] == Approx(want.r).epsilon(5e-3));
    // The centre ray crosses the box over [3, 5]: samples at (k + 0.5)·0.02 for k = 150..249.
    CHECK(image.channel(kChannelSamplesTaken)->uints[image.index(16, 16)] == 100);
}

TEST_CASE("counters come back per pixel and add up to the frame totals") {
    const Camera camera = camera_orbit({0, 0, 0}, 30, 20, 4, 60);
    RenderStats stats;
    const Image image = render_cpu(camera, kBox, thin_grey(), cone, small_config(), &stats);
    const auto& samples = image.channel(kChannelSamplesTaken)->uints;
    const auto& cells = image.channel(kChannelCellsTested)->uints;
    const auto& internal = image.channel(kChannelInternalNodes)->uints;
    const auto& leaves = image.channel(kChannelLeafNodes)->uints;
    std::uint64_t total = 0, found = 0;
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        CHECK(cells[i] == samples[i]);
        CHECK(internal[i] == 2 * samples[i]);
        CHECK(leaves[i] <= samples[i]);
        CHECK((image.rgba_pixels()[i][3] > 0) == (leaves[i] > 0));
        total += samples[i];
        found += leaves[i];
    }
    CHECK(total == stats.samples);
    CHECK(total == stats.cells_tested);
    CHECK(found == stats.samples_found);
    CHECK(found == stats.leaf_nodes_visited);
    CHECK(stats.internal_nodes_visited == 2 * total);
    CHECK(found > 0);
    CHECK(found < total);
}

TEST_CASE("a camera inside the volume samples from the eye outwards") {
    const Camera camera = camera_look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60);
    const Image image = render_cpu(camera, kBox, thin_grey(), cone, small_config());
    // Every ray starts inside the box.
    for (const std::uint32_t s : image.channel(kChannelSamplesTaken)->uints) CHECK(s >= 50);
    const Rgba<double> want = integrate_chord(0, 1, 0.01);
    CHECK(image.rgba(16, 16)[3] == Approx(want.a).epsilon(5e-3));
    CHECK(image.channel(kChannelSamplesTaken)->uints[image.index(16, 16)] == 50);
}

TEST_CASE("float mode samples at float positions and stays close to the double image") {
    const Camera camera = camera_orbit({0.01, 0.02, 0}, 30, 25, 3.5, 45);
    std::atomic<bool> all_float{true};
    const SampleFunction probe = [&](const Vec3d& p, SampleCounters& c) {
        if (double(float(p.x)) != p.x || double(float(p.y)) != p.y || double(float(p.z)) != p.z) all_float = false;
        return cone(p, c);
    };
    CpuRenderConfig config = small_config();
    config.precision = RenderPrecision::kFloat;
    RenderStats fs;
    const Image f = render_cpu(camera, kBox, thin_grey(), probe, config, &fs);
    CHECK(all_float);
    config.precision = RenderPrecision::kDouble;
    RenderStats ds;
    const Image d = render_cpu(camera, kBox, thin_grey(), cone, config, &ds);
    double worst = 0;
    std::size_t same_count = 0;
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
        for (int k = 0; k < 4; ++k) worst = std::max(worst, double(std::abs(f.rgba_pixels()[i][k] - d.rgba_pixels()[i][k])));
        same_count += f.channel(kChannelSamplesTaken)->uints[i] == d.channel(kChannelSamplesTaken)->uints[i];
    }
    CHECK(worst < 1e-4);
    CHECK(same_count >= f.pixel_count() * 98 / 100);
    CHECK(fs.rays_hit == ds.rays_hit);
}

TEST_CASE("the image does not depend on the thread count") {
    const Camera camera = default_camera_for(kBox);
    CpuRenderConfig config = small_config();
    config.threads = 1;
    const Image one = render_cpu(camera, kBox, thin_grey(), cone, config);
    config.threads = 3;
    const Image three = render_cpu(camera, kBox, thin_grey(), cone, config);
    CHECK(one.rgba_pixels() == three.rgba_pixels());
    CHECK(one.channel(kChannelCellsTested)->uints == three.channel(kChannelCellsTested)->uints);
}

TEST_CASE("opacity correction keeps the look when the step changes") {
    const Camera camera = camera_orbit({0, 0, 0}, 0, 90, 4, 60);
    CpuRenderConfig config = small_config();
    config.settings.counters = false;
    const Image coarse = render_cpu(camera, kBox, thin_grey(), cone, config);
    config.settings.step = 0.005;
    const Image fine = render_cpu(camera, kBox, thin_grey(), cone, config);
    CHECK(fine.channels().empty());
    CHECK(fine.rgba(16, 16)[3] == Approx(coarse.rgba(16, 16)[3]).epsilon(2e-3));
    CHECK(fine.rgba(16, 12)[3] == Approx(coarse.rgba(16, 12)[3]).epsilon(1e-2));
}

TEST_CASE("early termination stops saturated rays and counts them") {
    TransferFunction dense = builtin_transfer_function("grayscale");
    dense.opacity = {{0, 0.5}, {1, 0.5}};
    dense.set_range(0, 1);
    RenderStats stats;
    const Image image = render_cpu(camera_orbit({0, 0, 0}, 0, 90, 4, 60), kBox, dense, cone, small_config(), &stats);
    CHECK(stats.rays_terminated > 0);
    CHECK(image.rgba(16, 16)[3] >= 0.99f);
    CHECK(image.channel(kChannelSamplesTaken)->uints[image.index(16, 16)] < 100);
}

TEST_CASE("render errors: bad configuration, missing range, a failing sample function") {
    const Camera camera = default_camera_for(kBox);
    CpuRenderConfig config = small_config();
    config.settings.step = -1;
    CHECK_THROWS_AS(render_cpu(camera, kBox, thin_grey(), cone, config), InputError);
    config = small_config();
    config.settings.width = 0;
    CHECK_THROWS_AS(render_cpu(camera, kBox, thin_grey(), cone, config), InputError);
    TransferFunction no_range = builtin_transfer_function("viridis");
    try {
        render_cpu(camera, kBox, no_range, cone, small_config());
        FAIL("rendered without a range");
    } catch (const InputError& e) {
        CHECK(e.subject() == "--tf");
    }
    std::atomic<int> calls{0};
    const SampleFunction failing = [&](const Vec3d& p, SampleCounters& c) -> std::optional<double> {
        if (++calls == 500) throw std::runtime_error("corrupt cell");
        return cone(p, c);
    };
    CHECK_THROWS_WITH(render_cpu(camera, kBox, thin_grey(), failing, small_config()), "corrupt cell");
}

}  // namespace
}  // namespace cylacc
