// Pins gradient shading: trilinear_gradient (format/geometry/hex_predicate.h) against central
// differences of the interpolant through the cell's inverse map, and the shaded image of the GPU
// (lavapipe) against the CPU float renderer's.
#include <iostream>
#include <random>

#include "gpu_scenes.h"

using namespace cylacc;

namespace {

// The interpolant at a point of the cell, through the double predicate's inverse map.
double field_at(const std::array<Vec3d, 8>& corners, const std::array<double, 8>& values, Vec3d p) {
    const HexLocation<double> loc = locate_in_hex(corners, p, HexMode::kNewtonOnly);
    REQUIRE(loc.converged);
    return interpolate_trilinear(values, loc.uvw);
}

TEST_CASE("shading: the trilinear gradient agrees with central differences at 10^4 interior points") {
    const test::PartScene& s = test::rotor_scene();
    std::mt19937 rng(19);
    std::uniform_int_distribution<std::uint32_t> pick_cell(0, static_cast<std::uint32_t>(s.mesh.hexes.size() - 1));
    std::uniform_real_distribution<double> interior(0.1, 0.9);
    double worst = 0;
    int compared = 0;
    for (int n = 0; n < 10000; ++n) {
        const std::uint32_t cell = pick_cell(rng);
        std::array<Vec3d, 8> corners;
        std::array<double, 8> values;
        for (int k = 0; k < 8; ++k) {
            const Vec3f c = s.mesh.positions[s.mesh.hexes[cell][k]];
            corners[k] = {c.x, c.y, c.z};
            values[k] = s.field[s.mesh.hexes[cell][k]];
        }
        const Vec3d uvw{interior(rng), interior(rng), interior(rng)};
        const std::array<double, 8> weights = hex_detail::trilinear_weights(uvw);
        Vec3d p{0, 0, 0};
        for (int k = 0; k < 8; ++k) p = p + weights[k] * corners[k];
        const Vec3d gradient = trilinear_gradient(corners, values, uvw);
        // A step well inside the cell: 10^-4 of its diagonal (truncation ~h², far below 1e-3).
        const double h = 1e-4 * length(corners[6] - corners[0]);
        Vec3d fd;
        for (int a = 0; a < 3; ++a) {
            Vec3d e{0, 0, 0};
            e[a] = h;
            fd[a] = (field_at(corners, values, p + e) - field_at(corners, values, p - e)) / (2 * h);
        }
        const double scale = length(gradient);
        if (!(scale > 0)) continue;  // a constant cell: nothing to compare
        ++compared;
        const double relative = length(fd - gradient) / scale;
        worst = std::max(worst, relative);
        INFO("cell " << cell << " uvw " << uvw.x << "," << uvw.y << "," << uvw.z);
        REQUIRE(relative <= 1e-3);
    }
    std::cout << "gradient vs central differences: " << compared << " points, worst relative error " << worst << "\n";
    CHECK(compared > 9000);
}

// Stated bounds for shaded images, GPU against the CPU float renderer on the same rays (measured
// on lavapipe: rmse 2e-8, max 3e-7): the
// colour differs by the transfer-function table's float rounding as without shading, plus
// GLSL's pow and sqrt against the CPU's (a few ulp each) through the shading term.
constexpr double kShadedRmse = 1e-5;
constexpr double kShadedMaxAbs = 1e-3;

TEST_CASE_METHOD(test::GpuDevice, "shading: the GPU's shaded image is the CPU float renderer's, and differs from the unshaded one") {
    const test::PartScene& s = test::rotor_scene();
    GpuRenderConfig config;
    config.settings.width = config.settings.height = 40;
    config.settings.step = default_step_for(s.bounds);
    config.settings.shading = true;
    const Camera camera = resolve_camera({}, s.bounds, 1.0, s.mesh.positions);
    TransferFunction tf = s.tf;
    tf.opacity = opacity_preset("bands");
    for (StructureKind st : {StructureKind::cyl_bvh, StructureKind::cart_grid}) {
        const GpuScene scene = s.upload(context, st);
        const RenderResult shaded = renderer.render(scene, camera, tf, config);
        const Image cpu = render_cpu(camera, s.bounds, tf, s.sampler(st), {config.settings, 2, RenderPrecision::kFloat});
        GpuRenderConfig flat = config;
        flat.settings.shading = false;
        const RenderResult unshaded = renderer.render(scene, camera, tf, flat);
        const test::ImageDiff d = test::compare(cpu, shaded.image);
        const test::ImageDiff vs_flat = test::compare(unshaded.image, shaded.image);
        std::cout << structure_name(st) << " shading: GPU vs CPU rmse " << d.rmse << " max " << d.max_abs
                  << "; shaded vs unshaded rmse " << vs_flat.rmse << "\n";
        INFO(structure_name(st));
        CHECK(d.mean_alpha > 0.01);
        CHECK(d.rmse <= kShadedRmse);
        CHECK(d.max_abs <= kShadedMaxAbs);
        CHECK(vs_flat.rmse > 20 * d.rmse);  // the option really shades
        CHECK(shaded.stats.rays_cut_short == 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

}  // namespace
