// Not part of the suite (hidden tag): a 256×256 frame of each small pump part through each
// structure on the device, with its counters and times. Run with
//   render_gpu_tests "[.measure]"
#include <iostream>

#include "gpu_scenes.h"

using namespace cylacc;

TEST_CASE("gpu measure: 256x256 frame of each pump part at scale 0.002 per structure", "[.measure]") {
    VulkanContext context;
    GpuRenderer renderer(context);
    std::cout << "device " << context.info().summary() << "\n";
    for (PumpPart part : {PumpPart::diffuser, PumpPart::inlet, PumpPart::rotor}) {
        const auto s = test::make_part_scene(part, 0.002);
        std::cout << s->name << ": " << s->mesh.hexes.size() << " cells, default step " << default_step_for(s->bounds) << "\n";
        for (StructureKind st : kAllStructures) {
            const GpuScene scene = s->upload(context, st);
            GpuRenderConfig config;
            config.settings.width = config.settings.height = 256;
            const RenderResult r = renderer.render(scene, default_camera_for(s->bounds), s->tf, config);
            const RenderStats& f = r.stats.frame;
            std::cout << "  " << structure_name(st) << ": gpu " << r.gpu_seconds.value_or(-1) << " s, wall "
                      << r.wall_seconds << " s, load " << r.load_seconds * 1e3 << " ms; samples " << f.samples
                      << " found " << f.samples_found << " cells tested " << f.cells_tested << " internal "
                      << f.internal_nodes_visited << " leaf " << f.leaf_nodes_visited << " terminated "
                      << f.rays_terminated << " cut short " << r.stats.rays_cut_short << " not converged "
                      << r.stats.not_converged << "\n";
        }
    }
}
