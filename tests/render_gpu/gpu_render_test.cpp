// Pins runtime/render/gpu_renderer.* and shaders/raycast.comp: every structure renders the same image,
// the image is the CPU float renderer's, and the per-pixel work counters are the CPU's exactly.
#include <iostream>

#include "gpu_scenes.h"

using namespace cylacc;

namespace {

constexpr std::uint32_t kSide = 40;

// The default sample density: resumable marching completes every ray whatever lavapipe's loop
// limit, and the exact comparisons assert they were complete (rays_cut_short == 0).
GpuRenderConfig gpu_config(const AabbD& bounds, std::uint32_t side = kSide) {
    GpuRenderConfig c;
    c.settings.width = side;
    c.settings.height = side;
    c.settings.step = default_step_for(bounds);
    return c;
}

CpuRenderConfig cpu_float_config(const GpuRenderConfig& g) { return {g.settings, 2, RenderPrecision::kFloat}; }

// `tf` with eight times the opacity: rays saturate inside the part.
TransferFunction saturating(TransferFunction tf) {
    for (TfOpacityPoint& p : tf.opacity) p.a = std::min(1.0, 8.0 * p.a);
    return tf;
}

// Per-pixel counters of the GPU against the CPU float render; returns pixels that differ.
std::size_t counter_mismatches(const Image& gpu, const Image& cpu) {
    std::size_t bad = 0;
    for (const char* name : {kChannelSamplesTaken, kChannelCellsTested, kChannelInternalNodes, kChannelLeafNodes}) {
        const ImageChannel* g = gpu.channel(name);
        const ImageChannel* c = cpu.channel(name);
        REQUIRE(g != nullptr);
        REQUIRE(c != nullptr);
        for (std::size_t i = 0; i < gpu.pixel_count(); ++i) bad += g->uints[i] != c->uints[i] ? 1 : 0;
    }
    return bad;
}

}  // namespace

// Tolerance between structures: they take the same samples; where two cells share a face the
// grids answer with the lowest-numbered containing cell and the BVHs with the first found, and
// trilinear interpolation from either side agrees up to float rounding of the (u, v, w) (1e-5 of
// the field range), which the compositing carries into the colour.
TEST_CASE_METHOD(test::GpuDevice, "gpu render: every structure renders the same image from each test view") {
    const test::PartScene& s = test::rotor_scene();
    std::vector<GpuScene> scenes;
    for (StructureKind st : kAllStructures) scenes.push_back(s.upload(context, st));
    for (const test::TestView& view : test::test_views(s.bounds)) {
        INFO(view.name);
        const RenderResult base = renderer.render(scenes[0], view.camera, s.tf, gpu_config(s.bounds));
        const test::ImageDiff self = test::compare(base.image, base.image);
        if (view.expect_empty) {
            CHECK(self.mean_alpha == 0.0);
            CHECK(base.stats.frame.samples == 0);
        } else {
            CHECK(self.mean_alpha > 0.01);
            CHECK(base.stats.frame.samples_found > 0);
        }
        for (std::size_t i = 1; i < scenes.size(); ++i) {
            const RenderResult other = renderer.render(scenes[i], view.camera, s.tf, gpu_config(s.bounds));
            const test::ImageDiff d = test::compare(base.image, other.image);
            std::cout << view.name << ": " << structure_name(kAllStructures[i]) << " vs cart-grid rmse "
                      << d.rmse << " max " << d.max_abs << " (mean alpha " << self.mean_alpha << ", samples found "
                      << other.stats.frame.samples_found << " vs " << base.stats.frame.samples_found << ")\n";
            INFO(structure_name(kAllStructures[i]));
            CHECK(d.rmse <= 1e-5);
            CHECK(d.max_abs <= 1e-4);
            CHECK(other.stats.frame.samples == base.stats.frame.samples);
            CHECK(other.stats.frame.samples_found == base.stats.frame.samples_found);
            CHECK(other.stats.invalid_references == 0);
            CHECK(other.stats.rays_cut_short == 0);
        }
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

// Tolerance against the CPU: the same floats except the opacity correction, where GLSL's pow
// is allowed a few ulp more than std::pow; an ulp of α' moves a composited component by about
// 1e-7, and a ray ending one sample earlier or later (termination at 0.99) by at most 1 − 0.99.
TEST_CASE_METHOD(test::GpuDevice, "gpu render: the image matches the CPU float renderer through the same structure") {
    const test::PartScene& s = test::rotor_scene();
    const std::vector<test::TestView> views = test::test_views(s.bounds);
    for (StructureKind st : kAllStructures) {
        const GpuScene scene = s.upload(context, st);
        for (const test::TestView& view : {views[0], views[3]}) {
            const RenderResult g = renderer.render(scene, view.camera, s.tf, gpu_config(s.bounds));
            RenderStats cpu_stats;
            const Image c = render_cpu(view.camera, s.bounds, s.tf, s.sampler(st), cpu_float_config(gpu_config(s.bounds)), &cpu_stats);
            const test::ImageDiff d = test::compare(c, g.image);
            std::cout << structure_name(st) << ", " << view.name << ": GPU vs CPU float rmse " << d.rmse << " max "
                      << d.max_abs << ", mean alpha " << d.mean_alpha << "\n";
            INFO(structure_name(st) << ", " << view.name);
            CHECK(d.mean_alpha > 0.01);
            CHECK(d.rmse <= 1e-4);
            CHECK(d.max_abs <= 1e-2);
            CHECK(g.stats.frame.rays_hit == cpu_stats.rays_hit);
        }
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu render: inverse distance weighting matches the CPU float renderer") {
    const test::PartScene& s = test::inlet_scene();
    const Camera camera = default_camera_for(s.bounds);
    for (StructureKind st : {StructureKind::cyl_grid, StructureKind::cyl_bvh}) {
        const GpuScene scene = s.upload(context, st);
        GpuRenderConfig config = gpu_config(s.bounds);
        config.settings.interpolation = Interpolation::kInverseDistance;
        const RenderResult idw = renderer.render(scene, camera, s.tf, config);
        const RenderResult tri = renderer.render(scene, camera, s.tf, gpu_config(s.bounds));
        const Image c = render_cpu(camera, s.bounds, s.tf, s.sampler(st, Interpolation::kInverseDistance),
                                   cpu_float_config(config));
        const test::ImageDiff d = test::compare(c, idw.image);
        const test::ImageDiff vs_tri = test::compare(tri.image, idw.image);
        std::cout << structure_name(st) << " IDW: GPU vs CPU rmse " << d.rmse << " max " << d.max_abs
                  << "; IDW vs trilinear rmse " << vs_tri.rmse << "\n";
        INFO(structure_name(st));
        CHECK(d.rmse <= 1e-4);
        CHECK(d.max_abs <= 1e-2);
        CHECK(vs_tri.rmse > 10 * d.rmse);  // the option really changes the interpolation
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

// Without early termination the samples a ray takes depend on geometry alone, so every
// pixel's samples, cells tested and nodes visited must equal the CPU float path's.
TEST_CASE_METHOD(test::GpuDevice, "gpu render: per-pixel counters equal the CPU float path's exactly") {
    for (const test::PartScene* s : {&test::rotor_scene(), &test::inlet_scene()}) {
        const std::vector<test::TestView> views = test::test_views(s->bounds);
        for (StructureKind st : kAllStructures) {
            const GpuScene scene = s->upload(context, st);
            for (const test::TestView& view : {views[0], views[4]}) {
                GpuRenderConfig config = gpu_config(s->bounds, 32);
                config.settings.termination_alpha = 2.0;
                const RenderResult g = renderer.render(scene, view.camera, s->tf, config);
                RenderStats c_stats;
                const Image c = render_cpu(view.camera, s->bounds, s->tf, s->sampler(st), cpu_float_config(config), &c_stats);
                INFO(s->name << ", " << structure_name(st) << ", " << view.name);
                CHECK(g.stats.frame.samples > 1000);
                REQUIRE(g.stats.rays_cut_short == 0);
                CHECK(counter_mismatches(g.image, c) == 0);
                test::check_same_work(g.stats.frame, c_stats);
                CHECK(g.stats.frame.leaf_nodes_visited == c_stats.leaf_nodes_visited);
                if (!is_grid(st)) {
                    CHECK(g.stats.frame.internal_nodes_visited > 0);
                    CHECK(g.stats.frame.cells_tested == g.stats.frame.leaf_nodes_visited);  // one cell per leaf
                }
            }
        }
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

// With early termination the last sample of a ray depends on the accumulated opacity, where
// GLSL's pow may differ from std::pow by an ulp; measured: no pixel differs on these views.
TEST_CASE_METHOD(test::GpuDevice, "gpu render: with early termination the counters still equal the CPU's") {
    const test::PartScene& s = test::rotor_scene();
    const TransferFunction dense = saturating(s.tf);
    for (StructureKind st : {StructureKind::cyl_grid, StructureKind::cyl_bvh}) {
        const GpuScene scene = s.upload(context, st);
        const Camera camera = default_camera_for(s.bounds);
        const RenderResult g = renderer.render(scene, camera, dense, gpu_config(s.bounds, 32));
        RenderStats c_stats;
        const Image c = render_cpu(camera, s.bounds, dense, s.sampler(st), cpu_float_config(gpu_config(s.bounds, 32)), &c_stats);
        std::cout << structure_name(st) << " with termination: " << g.stats.frame.rays_terminated << " of "
                  << g.stats.frame.rays_hit << " rays terminated, " << counter_mismatches(g.image, c)
                  << " counter mismatches\n";
        INFO(structure_name(st));
        CHECK(g.stats.frame.rays_terminated > 50);
        CHECK(g.stats.frame.rays_terminated == c_stats.rays_terminated);
        CHECK(counter_mismatches(g.image, c) == 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu render: the result reports device, timings, load path and totals") {
    const test::PartScene& s = test::inlet_scene();
    const GpuScene scene = s.upload(context, StructureKind::cyl_bvh);
    const RenderResult r = renderer.render(scene, default_camera_for(s.bounds), s.tf, gpu_config(s.bounds, 24));
    std::cout << "device " << r.device << "\nload " << r.load << "\n";
    CHECK(r.device == context.info().summary());
    REQUIRE(r.gpu_seconds.has_value());
    CHECK(*r.gpu_seconds > 0);
    CHECK(*r.gpu_seconds <= r.wall_seconds);
    CHECK(scene.loads().size() == 6);
    // std::vector storage is not page-aligned, so with kAuto lavapipe stages and says why.
    for (const SectionLoad& l : scene.loads()) CHECK((l.stats.path == UploadPath::kImported || !l.stats.why_staged.empty()));
    CHECK(r.stats.frame.rays == 24u * 24u);
    std::uint64_t samples = 0;
    for (std::uint32_t v : r.image.channel(kChannelSamplesTaken)->uints) samples += v;
    CHECK(samples == r.stats.frame.samples);
    CHECK(r.stats.frame.rays_hit > 0);
    CHECK(r.stats.frame.samples_found <= r.stats.frame.samples);
    CHECK(r.stats.frame.cells_tested >= r.stats.frame.samples_found);

    GpuRenderConfig off = gpu_config(s.bounds, 24);
    off.settings.counters = false;
    const RenderResult quiet = renderer.render(scene, default_camera_for(s.bounds), s.tf, off);
    CHECK(quiet.image.channels().empty());
    CHECK(test::compare(r.image, quiet.image).max_abs == 0.0);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu render: unusable configurations are input errors naming the option") {
    const test::PartScene& s = test::inlet_scene();
    const GpuScene scene = s.upload(context, StructureKind::cart_grid);
    const Camera camera = default_camera_for(s.bounds);
    GpuRenderConfig zero = gpu_config(s.bounds);
    zero.settings.width = 0;
    CHECK_THROWS_WITH(renderer.render(scene, camera, s.tf, zero), Catch::Contains("--size"));
    GpuRenderConfig nan_step = gpu_config(s.bounds);
    nan_step.settings.step = std::nan("");
    CHECK_THROWS_WITH(renderer.render(scene, camera, s.tf, nan_step), Catch::Contains("--step"));
    CHECK_THROWS_WITH(renderer.render(scene, camera, builtin_transfer_function("viridis"), gpu_config(s.bounds)),
                      Catch::Contains("--tf"));
    const std::vector<float> short_field(s.field.begin(), s.field.end() - 1);
    CHECK_THROWS_WITH(GpuScene::upload(context, s.mesh.view(), short_field, s.cartesian_grid.view(), {}),
                      Catch::Contains("field"));
}

// The fine default step through the Cartesian BVH of the rotor, seen from inside: in one
// uninterrupted march some rays exceed lavapipe's loop limit (21 of 555 were cut short before
// marching was resumable). Over passes every ray completes, and its counters are the CPU's.
TEST_CASE_METHOD(test::GpuDevice, "gpu render: rays past the driver's loop limit finish over several passes") {
    const test::PartScene& s = test::rotor_scene();
    const GpuScene scene = s.upload(context, StructureKind::cart_bvh);
    const Camera camera = test::test_views(s.bounds)[3].camera;
    GpuRenderConfig config = gpu_config(s.bounds, 24);
    config.settings.termination_alpha = 2.0;
    const RenderResult g = renderer.render(scene, camera, s.tf, config);
    RenderStats c_stats;
    const Image c = render_cpu(camera, s.bounds, s.tf, s.sampler(StructureKind::cart_bvh), cpu_float_config(config), &c_stats);
    std::cout << "cart-bvh from inside at the default step: " << g.passes << " passes, "
              << g.stats.rays_cut_short << " of " << g.stats.frame.rays_hit << " rays cut short; samples "
              << g.stats.frame.samples << " of " << c_stats.samples << "\n";
    CHECK(g.passes > 1);
    REQUIRE(g.stats.rays_cut_short == 0);
    CHECK(counter_mismatches(g.image, c) == 0);
    test::check_same_work(g.stats.frame, c_stats);
    CHECK(g.stats.frame.rays_hit == c_stats.rays_hit);
    const test::ImageDiff d = test::compare(c, g.image);
    CHECK(d.rmse <= 1e-4);
    CHECK(d.max_abs <= 1e-2);

    // The same rays in one pass, budgets unlimited: whatever the driver, a ray is either complete
    // or reported cut short, never silently short (the safety net).
    GpuRenderConfig one_pass = config;
    one_pass.samples_per_pass = kMaxSampleIndex;
    one_pass.loop_iterations_per_pass = 0xffffffffu;
    const RenderResult u = renderer.render(scene, camera, s.tf, one_pass);
    std::cout << "  in one pass: " << u.stats.rays_cut_short << " rays cut short by the driver; samples "
              << u.stats.frame.samples << "\n";
    CHECK(u.passes == 1);
    if (u.stats.rays_cut_short == 0) {
        CHECK(u.stats.frame.samples == c_stats.samples);
    } else {
        CHECK(u.stats.frame.samples < c_stats.samples);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

// Resuming is exact: one sample per pass (hundreds of passes) gives the bits of a render whose
// passes are limited by the iteration budget alone, with early termination on, so the resumed
// accumulator decides when to stop.
TEST_CASE_METHOD(test::GpuDevice, "gpu render: the pass budgets change the number of passes, never the result") {
    const test::PartScene& s = test::inlet_scene();
    const TransferFunction dense = saturating(s.tf);
    const Camera camera = default_camera_for(s.bounds);
    for (StructureKind st : {StructureKind::cyl_grid, StructureKind::cyl_bvh}) {
        INFO(structure_name(st));
        const GpuScene scene = s.upload(context, st);
        GpuRenderConfig wide = gpu_config(s.bounds, 16);
        wide.samples_per_pass = 1u << 20;
        const RenderResult a = renderer.render(scene, camera, dense, wide);
        GpuRenderConfig narrow = wide;
        narrow.samples_per_pass = 1;
        const RenderResult b = renderer.render(scene, camera, dense, narrow);
        std::cout << structure_name(st) << ": " << a.passes << " passes at the iteration budget, " << b.passes
                  << " at one sample per pass\n";
        CHECK(b.passes > 10 * a.passes);
        CHECK(b.stats.frame.rays_terminated > 0);
        CHECK(test::compare(a.image, b.image).max_abs == 0.0);
        CHECK(counter_mismatches(a.image, b.image) == 0);
        CHECK(a.stats.frame.rays_terminated == b.stats.frame.rays_terminated);
        CHECK(a.stats.frame.samples_found == b.stats.frame.samples_found);
        CHECK(a.stats.not_converged == b.stats.not_converged);
        CHECK(b.stats.rays_cut_short == 0);
        // GPU time is summed over passes, but a timing is no test on a shared machine: only its presence is.
        CHECK(b.gpu_seconds.has_value());
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::GpuDevice, "gpu render: rays unfinished after the pass limit are an error") {
    const test::PartScene& s = test::inlet_scene();
    const GpuScene scene = s.upload(context, StructureKind::cyl_grid);
    GpuRenderConfig config = gpu_config(s.bounds, 8);
    config.samples_per_pass = 1;
    config.max_passes = 3;
    CHECK_THROWS_WITH(renderer.render(scene, default_camera_for(s.bounds), s.tf, config),
                      Catch::Contains("unfinished after 3 passes"));
    config.samples_per_pass = 0;
    CHECK_THROWS_WITH(renderer.render(scene, default_camera_for(s.bounds), s.tf, config), Catch::Contains("per pass"));
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}
