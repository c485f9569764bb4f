// Pins the default view's framing on the pump's parts (small versions, rendered on the CPU):
// the image of the part, the pixels its rays hit, spans at least 85% of the width or the height.
#include <catch2/catch.hpp>

#include <iostream>

#include "runtime/image/image.h"
#include "runtime/render/camera.h"
#include "runtime/render/cpu_renderer.h"
#include "tests/render_gpu/gpu_scenes.h"

namespace cylacc {
namespace {

TEST_CASE("default framing: every pump part's image spans at least 85% of the width or the height") {
    const std::unique_ptr<test::PartScene> diffuser = test::make_part_scene(PumpPart::diffuser, 0.002);
    for (const test::PartScene* s : std::vector<const test::PartScene*>{diffuser.get(), &test::rotor_scene(), &test::inlet_scene()})
        for (const auto& [width, height] : {std::pair{64u, 64u}, std::pair{96u, 48u}}) {
            const double aspect = double(width) / double(height);
            const Camera camera = resolve_camera({}, s->bounds, aspect, s->mesh.positions);
            CpuRenderConfig config;
            config.settings.width = width;
            config.settings.height = height;
            config.settings.counters = false;
            config.precision = RenderPrecision::kFloat;
            const Image image = render_cpu(camera, s->bounds, s->tf, s->sampler(StructureKind::cyl_bvh), config);
            const ImageSpan span = covered_span(image);
            std::cout << s->name << " " << width << "x" << height << ": image spans " << span.width_fraction
                      << " of the width, " << span.height_fraction << " of the height\n";
            INFO(s->name << " " << width << "x" << height);
            CHECK(std::max(span.width_fraction, span.height_fraction) >= 0.85);
            // The margin: nothing touches the image's border.
            CHECK(std::max(span.width_fraction, span.height_fraction) < 1.0);
        }
}

}  // namespace
}  // namespace cylacc
