// Pins runtime/vulkan/compute_kernel.*: tiling, specialization and push constants, timestamps.
#include <algorithm>
#include <iostream>
#include <numeric>

#include "gather_harness.h"

using namespace cylacc;

TEST_CASE("compute kernel: tiles cover every pixel exactly once, on whole workgroups") {
    struct Case {
        std::uint32_t w, h, tw, th, lx, ly;
    };
    for (const Case& c : {Case{100, 37, 32, 16, 8, 8}, Case{5, 3, 256, 256, 8, 8}, Case{64, 64, 10, 10, 4, 2},
                          Case{1, 1, 1, 1, 1, 1}, Case{257, 130, 256, 64, 16, 16}}) {
        const std::vector<Tile> tiles = plan_tiles(c.w, c.h, c.tw, c.th, {c.lx, c.ly});
        std::vector<int> covered(std::size_t{c.w} * c.h, 0);
        for (const Tile& t : tiles) {
            CHECK(t.x0 % c.lx == 0);
            CHECK(t.y0 % c.ly == 0);
            REQUIRE(t.x0 + t.width <= c.w);
            REQUIRE(t.y0 + t.height <= c.h);
            for (std::uint32_t y = t.y0; y < t.y0 + t.height; ++y) {
                for (std::uint32_t x = t.x0; x < t.x0 + t.width; ++x) {
                    ++covered[std::size_t{y} * c.w + x];
                }
            }
        }
        CHECK(std::all_of(covered.begin(), covered.end(), [](int n) { return n == 1; }));
    }
    CHECK(plan_tiles(0, 10, 8, 8, {8, 8}).empty());
    // 10 rounds up to 16 on a 8-wide workgroup: 100 pixels need 7 tile columns.
    CHECK(plan_tiles(100, 8, 10, 8, {8, 8}).size() == 7);
}

TEST_CASE_METHOD(test::ValidatedContext, "compute kernel: a tiled dispatch over several submissions writes every pixel right") {
    const std::vector<std::uint32_t> source = test::pattern(1000);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "source", test::bytes_of(source), 4);
    // 70 x 45 in 16 x 16 tiles: 5 x 3 tiles, edge tiles overhang, 2 tiles a submission.
    const std::uint32_t w = 70, h = 45;
    const test::GatherRun run = test::gpu_gather(context, buffer, w, h, 31, 5,
                                                 {.tile_width = 16, .tile_height = 16, .tiles_per_submit = 2});
    CHECK(run.stats.tiles == 15);
    CHECK(run.stats.submits == 8);
    CHECK(run.pixels == test::cpu_gather(source, w, h, 31, 5));
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "compute kernel: specialization and push constants reach the shader") {
    const std::vector<std::uint32_t> source = test::pattern(97);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "source", test::bytes_of(source), 4);
    const std::uint32_t w = 16, h = 8;
    const auto a = test::gpu_gather(context, buffer, w, h, 3, 0).pixels;
    const auto b = test::gpu_gather(context, buffer, w, h, 3, 50).pixels;  // another salt
    const auto c = test::gpu_gather(context, buffer, w, h, 7, 0).pixels;  // another multiplier
    CHECK(a == test::cpu_gather(source, w, h, 3, 0));
    CHECK(b == test::cpu_gather(source, w, h, 3, 50));
    CHECK(c == test::cpu_gather(source, w, h, 7, 0));
    CHECK(a != b);
    CHECK(a != c);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "compute kernel: timestamps are positive, per tile, and within the wall clock") {
    const std::vector<std::uint32_t> source = test::pattern(4096);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "source", test::bytes_of(source), 4);
    const test::GatherRun run =
        test::gpu_gather(context, buffer, 256, 128, 17, 1, {.tile_width = 64, .tile_height = 64, .tiles_per_submit = 4});
    REQUIRE(run.stats.gpu_seconds.has_value());
    REQUIRE(run.stats.tile_gpu_seconds.size() == 8);
    const double gpu = *run.stats.gpu_seconds;
    const double tile_sum = std::accumulate(run.stats.tile_gpu_seconds.begin(), run.stats.tile_gpu_seconds.end(), 0.0);
    std::cout << "dispatch 256x128 in 8 tiles: gpu " << gpu * 1e6 << " us, wall " << run.stats.wall_seconds * 1e6
              << " us on " << context.info().summary() << "\n";
    CHECK(gpu > 0);
    CHECK(std::all_of(run.stats.tile_gpu_seconds.begin(), run.stats.tile_gpu_seconds.end(),
                      [](double s) { return s > 0; }));
    // Tiles are consecutive intervals of each submission's span.
    CHECK(tile_sum == Approx(gpu).epsilon(1e-9));
    // The device cannot take longer than the host waited for it.
    CHECK(gpu <= run.stats.wall_seconds);
    // Timestamps off: no device time, same pixels.
    const test::GatherRun untimed = test::gpu_gather(context, buffer, 256, 128, 17, 1, {.timestamps = false});
    CHECK(!untimed.stats.gpu_seconds.has_value());
    CHECK(untimed.pixels == run.pixels);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "compute kernel: the timestamps of a near-empty dispatch lie within its wall time") {
    const std::vector<std::uint32_t> source = test::pattern(16);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "source", test::bytes_of(source), 4);
    std::vector<double> gpu, wall;
    for (int i = 0; i < 20; ++i) {
        const test::GatherRun run = test::gpu_gather(context, buffer, 1, 1, 1, 0);
        gpu.push_back(*run.stats.gpu_seconds);
        wall.push_back(run.stats.wall_seconds);
        // The two timestamps are written by the very submission the wall clock brackets (submit
        // to fence), so the interval between them cannot be longer, however loaded the machine;
        // 1 µs covers the timestamp period's rounding.
        INFO("run " << i);
        CHECK(gpu.back() > 0);
        CHECK(gpu.back() <= wall.back() + 1e-6);
    }
    std::sort(gpu.begin(), gpu.end());
    std::sort(wall.begin(), wall.end());
    std::cout << "1-pixel dispatch, median of 20: gpu " << gpu[10] * 1e6 << " us, wall " << wall[10] * 1e6
              << " us on " << context.info().summary() << "\n";
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE("compute kernel: push constants beyond the device limit are refused by name") {
    VulkanContext context;
    ComputeKernel::Config config;
    config.name = "too_many_push_constants";
    config.push_constant_bytes = context.limits().maxPushConstantsSize + 4;
    CHECK_THROWS_WITH(ComputeKernel(context, shaders::section_gather(), config),
                      Catch::StartsWith("vkCreateComputePipelines(too_many_push_constants, "));
}
