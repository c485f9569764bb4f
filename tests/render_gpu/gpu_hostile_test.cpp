// Hostile structure and mesh data (out-of-range indices, cycles, inverted ranges) must neither
// hang nor crash the kernel: the render finishes, validation stays silent, the damage is counted
// as invalid references, and the counts are exactly those of format/geometry/locate.h on the same data.
#include <random>

#include "gpu_scenes.h"

using namespace cylacc;

namespace {

struct HostileCase {
    std::string name;
    CellMesh mesh;
    TwoLevelGrid grid;
    Bvh bvh;
    bool is_grid = true;
};

// Renders the case on the GPU and the CPU float path and compares the counters per pixel.
void check_hostile(VulkanContext& context, GpuRenderer& renderer, const test::PartScene& s, const HostileCase& h) {
    INFO(h.name);
    GpuScene::Config config;
    config.part_bounds = s.bounds;
    const GpuScene scene = h.is_grid ? GpuScene::upload(context, h.mesh.view(), s.field, h.grid.view(), config)
                                     : GpuScene::upload(context, h.mesh.view(), s.field, h.bvh.view(), config);
    RenderSettings settings;
    settings.width = settings.height = 24;
    settings.termination_alpha = 2.0;
    GpuRenderConfig g;
    g.settings = settings;
    const Camera camera = default_camera_for(s.bounds);
    const RenderResult r = renderer.render(scene, camera, s.tf, g);
    CHECK(r.stats.invalid_references > 0);

    const bool grid = is_grid(scene.structure());
    const SampleFunction sample = [&](const Vec3d& pd, SampleCounters& counters) -> std::optional<double> {
        const Vec3f p{static_cast<float>(pd.x), static_cast<float>(pd.y), static_cast<float>(pd.z)};
        LocateCounters c;
        const std::uint32_t cell = grid ? locate(h.grid.view(), h.mesh.view(), p, c) : locate(h.bvh.view(), h.mesh.view(), p, c);
        counters.add(c);
        if (cell == kNoCell) return std::nullopt;
        return 0.0;
    };
    RenderStats cs;
    const Image ci = render_cpu(camera, s.bounds, s.tf, sample, {settings, 2, RenderPrecision::kFloat}, &cs);
    test::check_same_work(r.stats.frame, cs);
    CHECK(r.stats.frame.leaf_nodes_visited == cs.leaf_nodes_visited);
    for (const float v : {r.image.rgba_pixels()[0][0], r.image.rgba_pixels().back()[3]}) CHECK(std::isfinite(v));
}

}  // namespace

TEST_CASE("gpu hostile: corrupt grid indices neither hang nor crash and are counted") {
    const test::PartScene& s = test::inlet_scene();
    VulkanContext context(test::validated());
    GpuRenderer renderer(context);
    std::mt19937 rng(3u);
    const TwoLevelGrid& base = s.cylindrical_grid;
    std::vector<HostileCase> cases;
    {
        HostileCase h{"refs out of range", s.mesh, base, {}, true};
        for (std::size_t i = 0; i < h.grid.refs.size(); i += 3) h.grid.refs[i] = 0x7fffffffu + static_cast<std::uint32_t>(i);
        cases.push_back(h);
    }
    {
        HostileCase h{"leaf ranges inverted and past the refs", s.mesh, base, {}, true};
        for (std::size_t i = 0; i < h.grid.leaves.size(); ++i) {
            if (i % 2 == 0) h.grid.leaves[i] = {h.grid.leaves[i].end + 1, h.grid.leaves[i].start};
            else h.grid.leaves[i].end = 0xfffffff0u;
        }
        cases.push_back(h);
    }
    {
        HostileCase h{"top cells with huge offsets and resolutions", s.mesh, base, {}, true};
        for (std::size_t i = 0; i < h.grid.top.size(); ++i) {
            if (i % 4 == 0) h.grid.top[i].leaf_offset = 0xfffffff0u;
            else if (i % 4 == 1) h.grid.top[i].res[0] = h.grid.top[i].res[1] = 0x10000u;
        }
        // The other top cells still lead to cells, half of them with a vertex index out of range.
        for (std::size_t c = 0; c < h.mesh.hexes.size(); c += 2) h.mesh.hexes[c][3] = 0xffffffffu;
        cases.push_back(h);
    }
    for (const HostileCase& h : cases) check_hostile(context, renderer, s, h);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE("gpu hostile: corrupt BVH links, cycles and leaf ranges neither hang nor crash") {
    const test::PartScene& s = test::inlet_scene();
    VulkanContext context(test::validated());
    GpuRenderer renderer(context);
    const Bvh& base = s.cylindrical_bvh;
    std::vector<HostileCase> cases;
    {
        // Right children pointing back at the root: a cycle the parent-before-child check stops.
        HostileCase h{"cycles", s.mesh, {}, base, false};
        for (std::size_t i = 0; i < h.bvh.nodes.size(); ++i)
            if (!h.bvh.nodes[i].is_leaf() && i % 3 == 1) h.bvh.nodes[i].index = 0;
        cases.push_back(h);
    }
    {
        HostileCase h{"leaf ranges past the refs", s.mesh, {}, base, false};
        for (std::size_t i = 0; i < h.bvh.nodes.size(); ++i)
            if (h.bvh.nodes[i].is_leaf() && i % 2 == 0) {
                h.bvh.nodes[i].index = 0xfffffff0u;
                h.bvh.nodes[i].count = 0x20u;
            }
        cases.push_back(h);
    }
    {
        // Every box the whole space and every right child the next node: a chain in which each
        // level pushes one entry, overflowing a 64-entry stack long before the node bound.
        HostileCase h{"stack overflow chain", s.mesh, {}, {}, false};
        h.bvh.header = base.header;
        const std::size_t n = 400;
        for (std::size_t i = 0; i < n; ++i) {
            BvhNode node;
            node.lo = {-1e30f, -1e30f, -1e30f};
            node.hi = {1e30f, 1e30f, 1e30f};
            node.index = static_cast<std::uint32_t>(i + 2);
            h.bvh.nodes.push_back(node);
        }
        for (std::size_t i = n - 2; i < n; ++i) {
            h.bvh.nodes[i].index = 0;
            h.bvh.nodes[i].count = 1;
        }
        h.bvh.refs = {0};
        cases.push_back(h);
    }
    {
        HostileCase h{"refs to cells that do not exist", s.mesh, {}, base, false};
        for (std::uint32_t& r : h.bvh.refs) r += static_cast<std::uint32_t>(h.mesh.hexes.size());
        cases.push_back(h);
    }
    for (const HostileCase& h : cases) check_hostile(context, renderer, s, h);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}
