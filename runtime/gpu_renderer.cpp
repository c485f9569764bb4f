#include "runtime/gpu_renderer.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "format/error.h"
#include "runtime/vulkan_context.h"
#include "shaders/raycast.spv.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;

static_assert(kBvhMaxDepth == 64, "shaders/raycast_bvh.glsl kBvhMaxDepthGpu");
static_assert(kMaxSampleIndex == 16777216u, "shaders/raycast_sampling.glsl kMaxSampleIndexGpu");
static_assert(kTfTableSize == 256, "shaders/raycast_sampling.glsl kTfTableSizeGpu");
static_assert(sizeof(Hex) == 32 && sizeof(GridTopCell) == 16 && sizeof(GridLeaf) == 8 && sizeof(BvhNode) == 32);

template <class T>
std::span<const std::byte> bytes_of(std::span<const T> v) {
    return std::as_bytes(v);
}

gpu::vec4 row(Vec3f v, float w) { return {v.x, v.y, v.z, w}; }

std::uint32_t kernel_key(GpuStructure s, Interpolation i, bool counters, std::uint32_t mode) {
    return static_cast<std::uint32_t>(s) | static_cast<std::uint32_t>(i) << 4 | (counters ? 1u : 0u) << 8 |
           mode << 12;
}

void check_config(const GpuRenderConfig& c, const TransferFunction& tf) {
    check_render_settings(c.width, c.height, c.step, c.reference_step, c.termination_alpha, tf);
    if (c.max_samples_per_ray == 0 || c.max_samples_per_ray > kMaxSampleIndex)
        throw InputError("--max-samples", "samples per ray must be in [1, 2^24]");
    if (c.samples_per_pass == 0 || c.loop_iterations_per_pass == 0 || c.max_passes == 0)
        throw InputError("render", "samples per pass, loop iterations per pass and the pass limit must be positive");
}

}  // namespace

const char* gpu_structure_name(GpuStructure s) {
    switch (s) {
        case GpuStructure::kCartesianGrid: return "cartesian-grid";
        case GpuStructure::kCylindricalGrid: return "cylindrical-grid";
        case GpuStructure::kCartesianBvh: return "cartesian-bvh";
        case GpuStructure::kCylindricalBvh: return "cylindrical-bvh";
    }
    return "?";
}

// --- GpuScene ---------------------------------------------------------------------------

void GpuScene::add(VulkanContext& context, DeviceBuffer& slot, const std::string& name,
                   std::span<const std::byte> bytes, std::uint32_t stride, const Config& config) {
    slot = DeviceBuffer::upload(context, name, bytes, stride, config.upload);
    loads_.push_back({name, slot.stats()});
}

GpuScene GpuScene::upload_mesh(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                               const Config& config) {
    if (mesh.positions.empty() || mesh.hexes.empty())
        throw InputError("scene", "the mesh has no cells or no vertices");
    if (field.size() != mesh.positions.size())
        throw InputError("scene", "the field frame has " + std::to_string(field.size()) + " values for " +
                                      std::to_string(mesh.positions.size()) + " vertices");
    GpuScene s;
    if (config.part_bounds) {
        s.part_bounds_ = *config.part_bounds;
    } else {
        Vec3f lo = mesh.positions[0], hi = mesh.positions[0];
        for (const Vec3f& p : mesh.positions)
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], p[k]);
                hi[k] = std::max(hi[k], p[k]);
            }
        s.part_bounds_ = {{lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}};
    }
    s.add(context, s.positions_, "positions", bytes_of(mesh.positions), sizeof(Vec3f), config);
    s.add(context, s.hexes_, "hexes", bytes_of(mesh.hexes), sizeof(Hex), config);
    s.add(context, s.field_, "field", bytes_of(field), sizeof(float), config);
    return s;
}

GpuScene GpuScene::upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                          const GridView& grid, const Config& config) {
    GpuScene s = upload_mesh(context, mesh, field, config);
    const auto space = static_cast<StructureSpace>(grid.header.space);
    if (space != StructureSpace::kCartesian && space != StructureSpace::kCylindrical)
        throw InputError("scene", "grid space " + std::to_string(grid.header.space) + " is unknown");
    s.structure_ = space == StructureSpace::kCylindrical ? GpuStructure::kCylindricalGrid : GpuStructure::kCartesianGrid;
    s.grid_header_ = grid.header;
    s.add(context, s.nodes_, "grid top cells", bytes_of(grid.top), sizeof(GridTopCell), config);
    s.add(context, s.leaves_, "grid leaves", bytes_of(grid.leaves), sizeof(GridLeaf), config);
    s.add(context, s.refs_, "grid refs", bytes_of(grid.refs), sizeof(std::uint32_t), config);
    return s;
}

GpuScene GpuScene::upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                          const BvhView& bvh, const Config& config) {
    GpuScene s = upload_mesh(context, mesh, field, config);
    const auto space = static_cast<StructureSpace>(bvh.header.space);
    if (space != StructureSpace::kCartesian && space != StructureSpace::kCylindrical)
        throw InputError("scene", "BVH space " + std::to_string(bvh.header.space) + " is unknown");
    s.structure_ = space == StructureSpace::kCylindrical ? GpuStructure::kCylindricalBvh : GpuStructure::kCartesianBvh;
    s.add(context, s.nodes_, "bvh nodes", bytes_of(bvh.nodes), sizeof(BvhNode), config);
    s.add(context, s.leaves_, "bvh unused", {}, 4, config);
    s.add(context, s.refs_, "bvh refs", bytes_of(bvh.refs), sizeof(std::uint32_t), config);
    return s;
}

double GpuScene::load_seconds() const {
    double total = 0;
    for (const SectionLoad& l : loads_) total += l.stats.seconds;
    return total;
}

std::string GpuScene::load_summary() const {
    std::ostringstream s;
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        const SectionLoad& l = loads_[i];
        s << (i ? ", " : "") << l.name << " " << upload_path_name(l.stats.path) << " " << l.stats.bytes << " B "
          << l.stats.seconds * 1e3 << " ms";
        if (!l.stats.why_staged.empty()) s << " (" << l.stats.why_staged << ")";
    }
    return s.str();
}

void GpuScene::fill(gpu::RenderParams& p) const {
    const GridHeader& h = grid_header_;
    p.grid_lo = row(h.lo, 0);
    p.grid_hi = row(h.hi, 0);
    p.grid_scale = row(h.scale, 0);
    p.grid_res = {h.res[0], h.res[1], h.res[2], h.space};
    p.positions = positions_.binding();
    p.hexes = hexes_.binding();
    p.field = field_.binding();
    p.nodes = nodes_.binding();
    p.leaves = leaves_.binding();
    p.refs = refs_.binding();
}

// --- GpuRenderer ------------------------------------------------------------------------

GpuRenderer::GpuRenderer(VulkanContext& context) : context_(context) {}
GpuRenderer::~GpuRenderer() = default;

ComputeKernel& GpuRenderer::kernel(GpuStructure structure, Interpolation interpolation, bool counters,
                                   std::uint32_t mode) {
    const std::uint32_t key = kernel_key(structure, interpolation, counters, mode);
    auto it = kernels_.find(key);
    if (it == kernels_.end()) {
        ComputeKernel::Config config;
        config.name = std::string("raycast ") + gpu_structure_name(structure);
        config.spec_constants = {{gpu::kRaycastStructureId, static_cast<std::uint32_t>(structure)},
                                 {gpu::kRaycastInterpolationId, static_cast<std::uint32_t>(interpolation)},
                                 {gpu::kRaycastCountersId, counters ? 1u : 0u},
                                 {gpu::kRaycastModeId, mode}};
        config.push_constant_bytes = sizeof(gpu::RaycastPush);
        it = kernels_.emplace(key, std::make_unique<ComputeKernel>(context_, shaders::raycast(), config)).first;
    }
    return *it->second;
}

GpuRenderResult GpuRenderer::render(const GpuScene& scene, const Camera& camera, const TransferFunction& tf,
                                    const GpuRenderConfig& config) {
    check_config(config, tf);
    const auto started = Clock::now();
    const double step = config.step > 0.0 ? config.step : default_step_for(scene.part_bounds());
    const double reference = config.reference_step > 0.0 ? config.reference_step : default_step_for(scene.part_bounds());
    const std::uint32_t w = config.width, h = config.height;
    const std::size_t pixels = std::size_t{w} * h;

    // 1. Parameters: the float constants the CPU float renderer derives, rounded the same way.
    const RayGenerator<float> rays = make_ray_generator<float>(camera, w, h);
    const AabbF box = outward_float_box(scene.part_bounds());
    const TfTable table = sample_table(tf);
    DeviceBuffer tf_buffer = DeviceBuffer::output(context_, "tf table", sizeof(table.rgba));
    std::memcpy(tf_buffer.host_bytes_mutable().data(), table.rgba.data(), sizeof(table.rgba));
    // Zero-initialised: the state of every ray before the first pass.
    DeviceBuffer rgba = DeviceBuffer::output(context_, "rgba", pixels * 16);
    DeviceBuffer counters = DeviceBuffer::output(context_, "counters", pixels * sizeof(gpu::RaycastCounters));

    gpu::RenderParams p{};
    p.eye_step = row(rays.eye, static_cast<float>(step));
    p.forward_sor = row(rays.forward, static_cast<float>(step / reference));
    p.right_term = row(rays.right_extent, static_cast<float>(std::min(config.termination_alpha, 2.0)));
    p.up_invw = row(rays.up_extent, rays.inv_width);
    p.box_lo = row(box.lo, rays.inv_height);
    p.box_hi = row(box.hi, 0);
    p.tf = {table.lo, table.inv_span, 0, 0};
    p.image = {w, h, config.max_samples_per_ray, 0};
    scene.fill(p);
    p.tables = {tf_buffer.address(), 0};
    p.outputs = {rgba.address(), counters.address()};
    p.march = {config.samples_per_pass, config.loop_iterations_per_pass, 0, 0};
    DeviceBuffer params = DeviceBuffer::output(context_, "render params", sizeof(p));
    std::memcpy(params.host_bytes_mutable().data(), &p, sizeof(p));

    // 2. Dispatch, tile by tile, pass after pass until every ray is done; the kernel waits, so
    // each pass's writes are visible to the host and to the next pass.
    const gpu::RaycastPush push{{params.address(), 0}};
    // The counters carry each ray's state, so one kernel serves counters on and off.
    ComputeKernel& k = kernel(scene.structure(), config.interpolation, true, gpu::kModeRender);
    GpuRenderResult result;
    std::vector<gpu::RaycastCounters> c(pixels);
    for (;;) {
        if (result.passes == config.max_passes) {
            const auto unfinished = std::count_if(c.begin(), c.end(), [](const gpu::RaycastCounters& r) {
                return (r.misc[3] & gpu::kRayDone) == 0;
            });
            throw InputError("render", std::to_string(unfinished) + " rays still unfinished after " +
                                           std::to_string(config.max_passes) + " passes of at most " +
                                           std::to_string(config.samples_per_pass) + " samples and " +
                                           std::to_string(config.loop_iterations_per_pass) +
                                           " loop iterations; raise the pass budgets or the pass limit");
        }
        const DispatchStats dispatch = k.dispatch_image(w, h, push, config.dispatch);
        ++result.passes;
        if (dispatch.gpu_seconds) result.gpu_seconds = result.gpu_seconds.value_or(0.0) + *dispatch.gpu_seconds;
        std::memcpy(c.data(), counters.host_bytes().data(), pixels * sizeof(gpu::RaycastCounters));
        if (std::all_of(c.begin(), c.end(), [](const gpu::RaycastCounters& r) { return (r.misc[3] & gpu::kRayDone) != 0; }))
            break;
    }

    // 3. Read back.
    result.image = Image(w, h);
    {
        std::vector<std::array<float, 4>> px(pixels);
        std::memcpy(px.data(), rgba.host_bytes().data(), pixels * 16);
        for (std::uint32_t y = 0; y < h; ++y)
            for (std::uint32_t x = 0; x < w; ++x) result.image.rgba(x, y) = px[result.image.index(x, y)];
    }
    RenderStats& f = result.stats.frame;
    f.rays = pixels;
    if (config.counters) {
        ImageChannel& samples = result.image.add_channel(kChannelSamplesTaken, ChannelType::kUint);
        ImageChannel& cells = result.image.add_channel(kChannelCellsTested, ChannelType::kUint);
        ImageChannel& internal = result.image.add_channel(kChannelInternalNodes, ChannelType::kUint);
        ImageChannel& leaves = result.image.add_channel(kChannelLeafNodes, ChannelType::kUint);
        for (std::size_t i = 0; i < pixels; ++i) {
            const gpu::RaycastCounters& r = c[i];
            samples.uints[i] = r.work[0];
            cells.uints[i] = r.work[1];
            internal.uints[i] = r.work[2];
            leaves.uints[i] = r.work[3];
            f.samples += r.work[0];
            f.cells_tested += r.work[1];
            f.internal_nodes_visited += r.work[2];
            f.leaf_nodes_visited += r.work[3];
            f.samples_found += r.misc[0];
            result.stats.invalid_references += r.misc[1];
            result.stats.not_converged += r.misc[2];
            f.rays_hit += (r.misc[3] & gpu::kRayHitBox) ? 1 : 0;
            f.rays_terminated += (r.misc[3] & gpu::kRayTerminated) ? 1 : 0;
            f.rays_truncated += (r.misc[3] & gpu::kRayTruncated) ? 1 : 0;
        }
    }
    // The safety net is reported with counters off too: the status travels in the state anyway.
    for (const gpu::RaycastCounters& r : c) result.stats.rays_cut_short += (r.misc[3] & gpu::kRayCutShort) ? 1 : 0;
    f.step = step;
    f.reference_step = reference;
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
    f.seconds = result.wall_seconds;
    result.device = context_.info().summary();
    result.load = scene.load_summary();
    result.load_seconds = scene.load_seconds();
    return result;
}

std::vector<GpuLocateResult> GpuRenderer::locate(const GpuScene& scene, std::span<const Vec3f> points,
                                                 Interpolation interpolation) {
    std::vector<GpuLocateResult> out(points.size());
    if (points.empty()) return out;
    // Points as rows of a square-ish image, one invocation each.
    const auto n = static_cast<std::uint32_t>(points.size());
    const std::uint32_t w = std::min<std::uint32_t>(n, 256), h = (n + w - 1) / w;
    const std::size_t slots = std::size_t{w} * h;
    DeviceBuffer input = DeviceBuffer::output(context_, "points", slots * 16);
    std::vector<gpu::vec4> rows(slots, gpu::vec4{0, 0, 0, 0});
    for (std::size_t i = 0; i < points.size(); ++i) rows[i] = row(points[i], 0);
    std::memcpy(input.host_bytes_mutable().data(), rows.data(), slots * 16);
    DeviceBuffer values = DeviceBuffer::output(context_, "locate values", slots * 16);
    DeviceBuffer counters = DeviceBuffer::output(context_, "locate counters", slots * sizeof(gpu::RaycastCounters));

    gpu::RenderParams p{};
    p.image = {w, h, 1, n};
    scene.fill(p);
    p.tables = {0, input.address()};
    p.outputs = {values.address(), counters.address()};
    DeviceBuffer params = DeviceBuffer::output(context_, "locate params", sizeof(p));
    std::memcpy(params.host_bytes_mutable().data(), &p, sizeof(p));
    const gpu::RaycastPush push{{params.address(), 0}};
    kernel(scene.structure(), interpolation, true, gpu::kModeLocate)
        .dispatch_image(w, h, push, ComputeKernel::DispatchConfig{.tile_width = 256, .tile_height = 64});

    std::vector<gpu::vec4> v(slots);
    std::vector<gpu::RaycastCounters> c(slots);
    std::memcpy(v.data(), values.host_bytes().data(), slots * 16);
    std::memcpy(c.data(), counters.host_bytes().data(), slots * sizeof(gpu::RaycastCounters));
    for (std::size_t i = 0; i < points.size(); ++i) {
        GpuLocateResult& r = out[i];
        r.cell = c[i].work[0];
        r.cells_tested = c[i].work[1];
        r.internal_nodes = c[i].work[2];
        r.leaf_nodes = c[i].work[3];
        r.invalid_references = c[i].misc[1];
        r.not_converged = c[i].misc[2];
        r.uvw = {v[i][0], v[i][1], v[i][2]};
        r.value = v[i][3];
    }
    return out;
}

}  // namespace cylacc
