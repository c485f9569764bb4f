// Pins coherent location in shaders/raycast.comp (shaders/raycast_walk.glsl over
// format/geometry/hinted_walk.glsl) against format/geometry/locate.h's locate_hinted: the same cell,
// (u, v, w) and counters at given (point, hint) pairs, hostile neighbour tables included; and the
// coherent render against the CPU float renderer walking the same way, and against the render
// that asks the structure for every sample.
#include <iostream>
#include <random>

#include "gpu_scenes.h"

using namespace cylacc;

namespace {

// Samples along rays through the part's box, so that consecutive points are close (hint hits
// and one-step walks), and the CPU answers chained as hints, as a ray's samples chain them.
struct HintedPoints {
    std::vector<Vec3f> points;
    std::vector<std::uint32_t> hints;
};

HintedPoints ray_samples(const test::PartScene& s, StructureKind structure, std::span<const std::uint32_t> table) {
    std::mt19937 rng(31u);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto in_box = [&] {
        return Vec3d{s.bounds.lo.x + unit(rng) * (s.bounds.hi.x - s.bounds.lo.x),
                     s.bounds.lo.y + unit(rng) * (s.bounds.hi.y - s.bounds.lo.y),
                     s.bounds.lo.z + unit(rng) * (s.bounds.hi.z - s.bounds.lo.z)};
    };
    HintedPoints h;
    for (int r = 0; r < 60; ++r) {
        const Vec3d a = in_box(), b = in_box();
        std::uint32_t hint = kNoCell;
        for (int i = 0; i < 80; ++i) {
            const Vec3d p = a + ((i + 0.5) / 80.0) * (b - a);
            const Vec3f pf{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
            h.points.push_back(pf);
            h.hints.push_back(hint);
            LocateCounters c;
            hint = s.locate_hinted(structure, pf, hint, c, table);
        }
    }
    return h;
}

struct Mismatches {
    std::size_t found = 0, cell = 0, counters = 0, uvw = 0;
    LocateCounters cpu;
};

Mismatches compare_hinted(const test::PartScene& s, StructureKind structure, const HintedPoints& h,
                          const std::vector<GpuLocateResult>& gpu, std::span<const std::uint32_t> table) {
    Mismatches m;
    for (std::size_t i = 0; i < h.points.size(); ++i) {
        LocateCounters c;
        const std::uint32_t cell = s.locate_hinted(structure, h.points[i], h.hints[i], c, table);
        m.cpu += c;
        const GpuLocateResult& g = gpu[i];
        if (g.cell != cell) ++m.cell;
        if (g.cells_tested != c.cells_tested || g.internal_nodes != c.internal_nodes_visited ||
            g.leaf_nodes != c.leaf_nodes_visited || g.not_converged != c.not_converged ||
            g.invalid_references != c.invalid_references || g.hint_hits != c.hint_hits ||
            g.walk_steps != c.walk_steps || g.fallbacks != c.fallbacks)
            ++m.counters;
        if (cell == kNoCell || g.cell != cell) continue;
        ++m.found;
        if (!(locate_in_hex(s.corners(cell), h.points[i]).uvw == g.uvw)) ++m.uvw;
    }
    return m;
}

GpuScene upload_with(VulkanContext& context, const test::PartScene& s, StructureKind structure,
                     std::span<const std::uint32_t> table) {
    GpuScene::Config config;
    config.neighbours = table;
    return s.upload(context, structure, config);
}

}  // namespace

TEST_CASE_METHOD(test::GpuDevice, "gpu coherence: hinted points give the CPU's cell, uvw and walk counters exactly") {
    for (const test::PartScene* s : {&test::rotor_scene(), &test::inlet_scene()}) {
        for (StructureKind structure : kAllStructures) {
            const std::span<const std::uint32_t> table = s->neighbour_entries();
            const HintedPoints h = ray_samples(*s, structure, table);
            const GpuScene scene = upload_with(context, *s, structure, table);
            const std::vector<GpuLocateResult> gpu = renderer.locate(scene, h.points, Interpolation::kTrilinear, h.hints);
            const Mismatches m = compare_hinted(*s, structure, h, gpu, table);
            INFO(s->name << ", " << structure_name(structure) << ": " << m.found << " of " << h.points.size()
                         << " found, " << m.cpu.hint_hits << " hint hits, " << m.cpu.walk_steps << " steps, "
                         << m.cpu.fallbacks << " fallbacks");
            CHECK(m.found > h.points.size() / 10);
            CHECK(m.cpu.hint_hits > 0);
            CHECK(m.cpu.walk_steps > 0);
            CHECK(m.cpu.fallbacks > 0);
            CHECK(m.cell == 0);
            CHECK(m.counters == 0);
            CHECK(m.uvw == 0);
        }
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu coherence: a hostile neighbour section neither hangs nor reads out of range") {
    const test::PartScene& s = test::rotor_scene();
    const std::size_t entries = s.neighbours.size() * kHexFaceCount;
    std::mt19937 rng(5u);
    std::vector<std::uint32_t> garbage(entries), selves(entries), far(entries);
    for (std::uint32_t& v : garbage) v = static_cast<std::uint32_t>(rng());
    for (std::size_t i = 0; i < entries; ++i) selves[i] = static_cast<std::uint32_t>(i / kHexFaceCount);
    for (std::size_t i = 0; i < entries; ++i) far[i] = static_cast<std::uint32_t>((i * 7919) % s.neighbours.size());
    for (const std::vector<std::uint32_t>* table : {&garbage, &selves, &far}) {
        const StructureKind structure = StructureKind::cyl_grid;
        HintedPoints h = ray_samples(s, structure, *table);
        // Hints out of range as well.
        for (std::size_t i = 0; i < h.hints.size(); i += 7) h.hints[i] = static_cast<std::uint32_t>(s.neighbours.size() + i);
        const GpuScene scene = upload_with(context, s, structure, *table);
        const std::vector<GpuLocateResult> gpu = renderer.locate(scene, h.points, Interpolation::kTrilinear, h.hints);
        const Mismatches m = compare_hinted(s, structure, h, gpu, *table);
        INFO(m.found << " found, " << m.cpu.invalid_references << " invalid references");
        CHECK(m.cell == 0);
        CHECK(m.counters == 0);
        CHECK(m.cpu.invalid_references > 0);
        // The answers are still brute force's: none exactly where no cell contains the point.
        std::size_t wrong = 0;
        for (std::size_t i = 0; i < h.points.size(); ++i) {
            LocateCounters c;
            wrong += (locate_brute_force(s.mesh.view(), h.points[i], c) == kNoCell) != (gpu[i].cell == kNoCell) ? 1 : 0;
        }
        CHECK(wrong == 0);
    }
    // A section shorter than the mesh's cells is refused at upload, naming what is wrong.
    GpuScene::Config short_table;
    short_table.neighbours = std::span<const std::uint32_t>(garbage).first(10);
    CHECK_THROWS_WITH(s.upload(context, StructureKind::cyl_grid, short_table),
                      Catch::Contains("cell neighbours have 10 entries"));
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu coherence: the coherent render is the CPU float renderer's, counters included") {
    for (const test::PartScene* s : {&test::rotor_scene(), &test::inlet_scene()}) {
        const std::vector<test::TestView> views = test::test_views(s->bounds);
        for (StructureKind st : kAllStructures) {
            const GpuScene scene = upload_with(context, *s, st, s->neighbour_entries());
            for (const test::TestView& view : {views[0], views[3]}) {
                GpuRenderConfig config;
                config.settings.width = config.settings.height = 40;
                config.settings.step = default_step_for(s->bounds);
                // Small passes: a ray's hint must survive being resumed.
                config.samples_per_pass = 7;
                const RenderResult g = renderer.render(scene, view.camera, s->tf, config);
                RenderStats c_stats;
                const Image c = render_cpu(view.camera, s->bounds, s->tf, s->sampler(st, Interpolation::kTrilinear, true),
                                           {config.settings, 2, RenderPrecision::kFloat}, &c_stats);
                const test::ImageDiff d = test::compare(c, g.image);
                INFO(s->name << ", " << structure_name(st) << ", " << view.name << ": rmse " << d.rmse << ", "
                             << g.stats.frame.hint_hits << " hint hits of " << g.stats.frame.samples_found
                             << " found, " << g.passes << " passes");
                CHECK(g.stats.frame.coherent);
                CHECK(g.passes > 2);
                REQUIRE(g.stats.rays_cut_short == 0);
                CHECK(d.rmse <= 1e-4);
                test::check_same_work(g.stats.frame, c_stats);
                CHECK(g.stats.frame.hint_hits == c_stats.hint_hits);
                CHECK(g.stats.frame.walk_steps == c_stats.walk_steps);
                CHECK(g.stats.frame.fallbacks == c_stats.fallbacks);
                CHECK(g.stats.frame.hint_hits > g.stats.frame.samples_found / 4);
            }
        }
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu coherence: walking changes the work, not the image") {
    const test::PartScene& s = test::rotor_scene();
    const std::vector<test::TestView> views = test::test_views(s.bounds);
    for (StructureKind st : kAllStructures) {
        const GpuScene scene = upload_with(context, s, st, s.neighbour_entries());
        GpuRenderConfig config;
        config.settings.width = config.settings.height = 48;
        config.settings.step = default_step_for(s.bounds);
        const RenderResult walked = renderer.render(scene, views[0].camera, s.tf, config);
        config.settings.coherent = false;
        const RenderResult plain = renderer.render(scene, views[0].camera, s.tf, config);
        const test::ImageDiff d = test::compare(plain.image, walked.image);
        std::cout << structure_name(st) << ": coherent vs structure-only rmse " << d.rmse << ", cells tested "
                  << walked.stats.frame.cells_tested << " vs " << plain.stats.frame.cells_tested << "\n";
        INFO(structure_name(st));
        CHECK(walked.stats.frame.coherent);
        CHECK(!plain.stats.frame.coherent);
        CHECK(d.mean_alpha > 0.01);
        CHECK(d.rmse <= 1e-6);
        CHECK(walked.stats.frame.samples_found == plain.stats.frame.samples_found);
        CHECK(walked.stats.frame.cells_tested < plain.stats.frame.cells_tested);
        CHECK(plain.stats.frame.hint_hits == 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}
