#include "runtime/render/gpu_renderer.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "format/common/error.h"
#include "format/geometry/cell_neighbours.h"
#include "runtime/vulkan/vulkan_context.h"
#include "shaders/raycast.spv.h"
#include "shaders/raycast_two_float.spv.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;


template <class T>
std::span<const std::byte> bytes_of(std::span<const T> v) {
    return std::as_bytes(v);
}

gpu::vec4 row(Vec3f v, float w) { return {v.x, v.y, v.z, w}; }

// The kernel's structure constants (format/geometry/render_params.h) are StructureKind's values.
static_assert(gpu::kStructureCartesianGrid == static_cast<std::uint32_t>(StructureKind::cart_grid) &&
              gpu::kStructureCylindricalGrid == static_cast<std::uint32_t>(StructureKind::cyl_grid) &&
              gpu::kStructureCartesianBvh == static_cast<std::uint32_t>(StructureKind::cart_bvh) &&
              gpu::kStructureCylindricalBvh == static_cast<std::uint32_t>(StructureKind::cyl_bvh));

std::uint32_t kernel_key(StructureKind s, Interpolation i, bool counters, std::uint32_t mode, bool coherent,
                         bool two_float) {
    return static_cast<std::uint32_t>(s) | static_cast<std::uint32_t>(i) << 4 | (counters ? 1u : 0u) << 8 |
           mode << 12 | (coherent ? 1u : 0u) << 16 | (two_float ? 1u : 0u) << 20;
}

void check_config(const GpuRenderConfig& c, const TransferFunction& tf) {
    check_render_settings(c.settings);
    check_transfer_function(tf);
    if (c.samples_per_pass == 0 || c.loop_iterations_per_pass == 0 || c.max_passes == 0)
        throw InputError("render", "samples per pass, loop iterations per pass and the pass limit must be positive");
}

// The grid or BVH kind whose space the header names; `family` ("grid", "BVH") names it in the error.
StructureKind structure_of(bool grid, std::uint32_t space, const char* family) {
    for (StructureKind k : kAllStructures)
        if (is_grid(k) == grid && static_cast<std::uint32_t>(structure_space(k)) == space) return k;
    throw InputError("scene", std::string(family) + " space " + std::to_string(space) + " is unknown");
}

AabbD positions_box(const CellMeshView& mesh) {
    Vec3f lo = mesh.positions[0], hi = mesh.positions[0];
    for (const Vec3f& p : mesh.positions)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    return {{lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}};
}

}  // namespace

// --- GpuScene ---------------------------------------------------------------------------

void GpuScene::add(VulkanContext& context, DeviceBuffer& slot, const Section& section, const Config& config) {
    slot = DeviceBuffer::upload(context, section.name, section.bytes, section.stride, config.upload);
    loads_.push_back({section.name, slot.stats()});
}

GpuScene GpuScene::upload_scene(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                                StructureKind structure, const std::array<Section, 3>& sections,
                                const Config& config) {
    if (mesh.positions.empty() || mesh.hexes.empty())
        throw InputError("scene", "the mesh has no cells or no vertices");
    const std::size_t expected = config.per_cell_field ? mesh.hexes.size() : mesh.positions.size();
    if (field.size() != expected)
        throw InputError("scene", "the field frame has " + std::to_string(field.size()) + " values for " +
                                      std::to_string(expected) + (config.per_cell_field ? " cells" : " vertices"));
    if (mesh.two_float()) {
        // SceneArchive refuses such a section (K065); a mesh from elsewhere is checked here.
        if (mesh.residuals.size() != mesh.positions.size())
            throw InputError("scene", "the mesh has " + std::to_string(mesh.residuals.size()) + " position residuals for " +
                                          std::to_string(mesh.positions.size()) + " positions");
        if (!mesh.double_cells.empty() && mesh.double_cells.size() != (mesh.hexes.size() + 31) / 32)
            throw InputError("scene", "the mesh's set of cells located in double has " +
                                          std::to_string(mesh.double_cells.size()) + " words for " +
                                          std::to_string(mesh.hexes.size()) + " cells");
        if (!context.has_float64()) throw InputError("scene", std::string("the mesh ") + kNeedsFloat64);
    }
    GpuScene s;
    s.structure_ = structure;
    s.part_bounds_ = config.part_bounds ? *config.part_bounds : positions_box(mesh);
    s.add(context, s.positions_, {"positions", bytes_of(mesh.positions), sizeof(Vec3f)}, config);
    s.add(context, s.hexes_, {"hexes", bytes_of(mesh.hexes), sizeof(Hex)}, config);
    if (mesh.two_float()) {
        s.add(context, s.residuals_, {"position residuals", bytes_of(mesh.residuals), sizeof(Vec3f)}, config);
        if (!mesh.double_cells.empty())
            s.add(context, s.double_cells_, {"double cells", bytes_of(mesh.double_cells), sizeof(std::uint32_t)}, config);
        s.two_float_ = true;
    }
    s.add(context, s.field_, {"field", bytes_of(field), sizeof(float)}, config);
    s.add(context, s.nodes_, sections[0], config);
    s.add(context, s.leaves_, sections[1], config);
    s.add(context, s.refs_, sections[2], config);
    if (!config.neighbours.empty()) {
        if (config.neighbours.size() != mesh.hexes.size() * kHexFaceCount)
            throw InputError("scene", "the cell neighbours have " + std::to_string(config.neighbours.size()) +
                                          " entries for " + std::to_string(mesh.hexes.size()) + " cells");
        s.add(context, s.neighbours_, {"cell neighbours", bytes_of(config.neighbours), sizeof(std::uint32_t)}, config);
        s.has_neighbours_ = true;
    }
    if (!config.periodic_turns.empty()) {
        s.add(context, s.periodic_turns_, {"periodic turns", bytes_of(config.periodic_turns), sizeof(PeriodicTurn)}, config);
        s.periodic_ = true;
        if (!config.field_turn_cos.empty()) {
            if (config.field_turn_cos.size() != field.size() || config.field_turn_sin.size() != field.size())
                throw InputError("scene", "the field's turn parts have " + std::to_string(config.field_turn_cos.size()) +
                                              " values for " + std::to_string(field.size()));
            s.add(context, s.field_turn_cos_, {"field turn cos", bytes_of(config.field_turn_cos), sizeof(float)}, config);
            s.add(context, s.field_turn_sin_, {"field turn sin", bytes_of(config.field_turn_sin), sizeof(float)}, config);
            s.field_turns_ = true;
        }
    }
    return s;
}

GpuScene GpuScene::upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                          const GridView& grid, const Config& config) {
    const StructureKind kind = structure_of(true, grid.header.space, "grid");
    GpuScene s = upload_scene(context, mesh, field, kind,
                              {{{"grid top cells", bytes_of(grid.top), sizeof(GridTopCell)},
                                {"grid leaves", bytes_of(grid.leaves), sizeof(GridLeaf)},
                                {"grid refs", bytes_of(grid.refs), sizeof(std::uint32_t)}}},
                              config);
    s.grid_header_ = grid.header;
    return s;
}

// A BVH's leaves are nodes: its leaves binding stays empty.
GpuScene GpuScene::upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                          const BvhView& bvh, const Config& config) {
    const StructureKind kind = structure_of(false, bvh.header.space, "BVH");
    return upload_scene(context, mesh, field, kind,
                        {{{"bvh nodes", bytes_of(bvh.nodes), sizeof(BvhNode)},
                          {"bvh unused", {}, 4},
                          {"bvh refs", bytes_of(bvh.refs), sizeof(std::uint32_t)}}},
                        config);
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
    p.grid = grid_header_;
    p.positions = positions_.binding();
    p.hexes = hexes_.binding();
    p.field = field_.binding();
    p.nodes = nodes_.binding();
    p.leaves = leaves_.binding();
    p.refs = refs_.binding();
    // No section: a binding of no elements, which the walk never reads past.
    p.neighbours = has_neighbours_ ? neighbours_.binding() : gpu::SectionBinding{};
    p.periodic = periodic_ ? periodic_turns_.binding() : gpu::SectionBinding{};
    p.turn_cos = field_turns_ ? field_turn_cos_.binding() : gpu::SectionBinding{};
    p.turn_sin = field_turns_ ? field_turn_sin_.binding() : gpu::SectionBinding{};
    p.residuals = two_float_ ? residuals_.binding() : gpu::SectionBinding{};
    // No set: every cell of a two-float archive in double (CellMeshView::cell_in_double).
    p.double_cells = double_cells_.size() != 0 ? double_cells_.binding() : gpu::SectionBinding{};
}

// --- GpuRenderer ------------------------------------------------------------------------

namespace {

// Host-visible memory holding `bytes` of `data`, for a buffer the kernel reads.
DeviceBuffer filled_buffer(VulkanContext& context, const char* name, const void* data, std::size_t bytes) {
    DeviceBuffer buffer = DeviceBuffer::output(context, name, bytes);
    std::memcpy(buffer.host_bytes_mutable().data(), data, bytes);
    return buffer;
}

// The frame's rows of RenderParams: the float constants the CPU float renderer derives, rounded
// the same way.
void set_frame_params(gpu::RenderParams& p, const Camera& camera, const AabbD& part_bounds, const TfTable& table,
                      const GpuRenderConfig& config, const SampleSpacing& spacing) {
    const RenderSettings& s = config.settings;
    const RayGenerator<float> rays = make_ray_generator<float>(camera, s.width, s.height);
    const AabbF box = outward_float_box(part_bounds);
    p.eye_step = row(rays.eye, static_cast<float>(spacing.step));
    p.forward_sor = row(rays.forward, static_cast<float>(spacing.step / spacing.reference_step));
    p.right_term = row(rays.right_extent, static_cast<float>(std::min(s.termination_alpha, 2.0)));
    p.up_invw = row(rays.up_extent, rays.inv_width);
    p.box_lo = row(box.lo, rays.inv_height);
    p.box_hi = row(box.hi, 0);
    p.tf = {table.lo, table.inv_span, 0, 0};
    p.image = {s.width, s.height, s.max_samples_per_ray, 0};
    p.march = {config.samples_per_pass, config.loop_iterations_per_pass, s.shading ? 1u : 0u, 0};
}

bool ray_done(const gpu::RaycastCounters& r) { return (r.misc[3] & gpu::kRayDone) != 0; }

// Dispatches `kernel` over the image, tile by tile, pass after pass until every ray is done, and
// returns the rays' final state; the kernel waits, so each pass's writes are visible to the host
// and to the next pass. Counts passes and GPU time into `result`.
std::vector<gpu::RaycastCounters> march_all_rays(ComputeKernel& kernel, const gpu::RaycastPush& push,
                                                 const DeviceBuffer& counters, const GpuRenderConfig& config,
                                                 RenderResult& result) {
    const RenderSettings& s = config.settings;
    std::vector<gpu::RaycastCounters> rays(std::size_t{s.width} * s.height);
    for (;;) {
        if (result.passes == config.max_passes) {
            const auto unfinished = std::count_if(rays.begin(), rays.end(), [](const auto& r) { return !ray_done(r); });
            throw InputError("render", std::to_string(unfinished) + " rays still unfinished after " +
                                           std::to_string(config.max_passes) + " passes of at most " +
                                           std::to_string(config.samples_per_pass) + " samples and " +
                                           std::to_string(config.loop_iterations_per_pass) +
                                           " loop iterations; raise the pass budgets or the pass limit");
        }
        const DispatchStats dispatch = kernel.dispatch_image(s.width, s.height, push, config.dispatch);
        ++result.passes;
        if (dispatch.gpu_seconds) result.gpu_seconds = result.gpu_seconds.value_or(0.0) + *dispatch.gpu_seconds;
        std::memcpy(rays.data(), counters.host_bytes().data(), rays.size() * sizeof(gpu::RaycastCounters));
        if (std::all_of(rays.begin(), rays.end(), ray_done)) return rays;
    }
}

// The image's counter channels and the totals, from the rays' final state. The safety net
// (rays cut short) is counted with counters off too: the status travels in the state anyway.
void count_rays(const std::vector<gpu::RaycastCounters>& rays, bool counters, RenderResult& result) {
    RenderTotals& totals = result.stats;
    RenderStats& f = totals.frame;
    f.rays = rays.size();
    for (const gpu::RaycastCounters& r : rays) totals.rays_cut_short += (r.misc[3] & gpu::kRayCutShort) ? 1 : 0;
    if (!counters) return;
    const CounterChannels channels = add_counter_channels(result.image);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const gpu::RaycastCounters& r = rays[i];
        channels.set(i, r.work[0], r.work[1], r.work[2], r.work[3]);
        f.hint_hits += r.walk[1];
        f.walk_steps += r.walk[2];
        f.fallbacks += r.walk[3];
        f.samples += r.work[0];
        f.cells_tested += r.work[1];
        f.internal_nodes_visited += r.work[2];
        f.leaf_nodes_visited += r.work[3];
        f.samples_found += r.misc[0];
        totals.invalid_references += r.misc[1];
        totals.not_converged += r.misc[2];
        f.rays_hit += (r.misc[3] & gpu::kRayHitBox) ? 1 : 0;
        f.rays_terminated += (r.misc[3] & gpu::kRayTerminated) ? 1 : 0;
        f.rays_truncated += (r.misc[3] & gpu::kRayTruncated) ? 1 : 0;
    }
}

Image read_image(const DeviceBuffer& rgba, std::uint32_t width, std::uint32_t height) {
    Image image(width, height);
    std::vector<std::array<float, 4>> px(image.pixel_count());
    std::memcpy(px.data(), rgba.host_bytes().data(), px.size() * 16);
    for (std::uint32_t y = 0; y < height; ++y)
        for (std::uint32_t x = 0; x < width; ++x) image.rgba(x, y) = px[image.index(x, y)];
    return image;
}

}  // namespace

GpuRenderer::GpuRenderer(VulkanContext& context) : context_(context) {}
GpuRenderer::~GpuRenderer() = default;

ComputeKernel& GpuRenderer::kernel(StructureKind structure, Interpolation interpolation, bool counters,
                                   std::uint32_t mode, bool coherent, bool two_float) {
    const std::uint32_t key = kernel_key(structure, interpolation, counters, mode, coherent, two_float);
    auto it = kernels_.find(key);
    if (it == kernels_.end()) {
        ComputeKernel::Config config;
        config.name = std::string(two_float ? "raycast two-float " : "raycast ") + structure_name(structure);
        config.spec_constants = {{gpu::kRaycastStructureId, static_cast<std::uint32_t>(structure)},
                                 {gpu::kRaycastInterpolationId, static_cast<std::uint32_t>(interpolation)},
                                 {gpu::kRaycastCountersId, counters ? 1u : 0u},
                                 {gpu::kRaycastModeId, mode},
                                 {gpu::kRaycastCoherentId, coherent ? 1u : 0u}};
        config.push_constant_bytes = sizeof(gpu::RaycastPush);
        // Only archives with two-float positions take the module that uses double.
        const std::span<const std::uint32_t> module = two_float ? shaders::raycast_two_float() : shaders::raycast();
        it = kernels_.emplace(key, std::make_unique<ComputeKernel>(context_, module, config)).first;
    }
    return *it->second;
}

RenderResult GpuRenderer::render(const GpuScene& scene, const Camera& camera, const TransferFunction& tf,
                                 const GpuRenderConfig& config) {
    check_config(config, tf);
    const auto started = Clock::now();
    const RenderSettings& settings = config.settings;
    const SampleSpacing spacing = sample_spacing(settings, scene.part_bounds());
    const std::size_t pixels = std::size_t{settings.width} * settings.height;

    // 1. Parameters, the transfer-function table and the outputs, zero-initialised: the state
    // of every ray before the first pass.
    const TfTable table = sample_table(tf);
    const DeviceBuffer tf_buffer = filled_buffer(context_, "tf table", table.rgba.data(), sizeof(table.rgba));
    const DeviceBuffer rgba = DeviceBuffer::output(context_, "rgba", pixels * 16);
    const DeviceBuffer counters = DeviceBuffer::output(context_, "counters", pixels * sizeof(gpu::RaycastCounters));
    gpu::RenderParams p{};
    set_frame_params(p, camera, scene.part_bounds(), table, config, spacing);
    scene.fill(p);
    p.tables = {tf_buffer.address(), 0};
    p.outputs = {rgba.address(), counters.address()};
    const DeviceBuffer params = filled_buffer(context_, "render params", &p, sizeof(p));

    // 2. Every pass. The counters carry each ray's state, so one kernel serves counters on and off.
    RenderResult result;
    const bool coherent = settings.coherent && scene.has_neighbours();
    ComputeKernel& k =
        kernel(scene.structure(), settings.interpolation, true, gpu::kModeRender, coherent, scene.two_float());
    const std::vector<gpu::RaycastCounters> rays =
        march_all_rays(k, gpu::RaycastPush{{params.address(), 0}}, counters, config, result);

    // 3. Read back.
    result.image = read_image(rgba, settings.width, settings.height);
    count_rays(rays, settings.counters, result);
    RenderStats& f = result.stats.frame;
    f.coherent = coherent;
    f.step = spacing.step;
    f.reference_step = spacing.reference_step;
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
    f.seconds = result.wall_seconds;
    result.device = context_.info().summary();
    result.load = scene.load_summary();
    result.load_seconds = scene.load_seconds();
    return result;
}

std::vector<GpuLocateResult> GpuRenderer::locate(const GpuScene& scene, std::span<const Vec3f> points,
                                                 Interpolation interpolation, std::span<const std::uint32_t> hints) {
    return locate_points(scene, points, {}, interpolation, hints);
}

std::vector<GpuLocateResult> GpuRenderer::locate(const GpuScene& scene, std::span<const SplitPoint> points,
                                                 Interpolation interpolation, std::span<const std::uint32_t> hints) {
    std::vector<Vec3f> hi(points.size()), lo(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        hi[i] = points[i].hi;
        lo[i] = points[i].lo;
    }
    return locate_points(scene, hi, lo, interpolation, hints);
}

// residuals: one per point (the lo parts), or empty; read only by the two-float kernel.
std::vector<GpuLocateResult> GpuRenderer::locate_points(const GpuScene& scene, std::span<const Vec3f> points,
                                                        std::span<const Vec3f> residuals, Interpolation interpolation,
                                                        std::span<const std::uint32_t> hints) {
    std::vector<GpuLocateResult> out(points.size());
    if (points.empty()) return out;
    // Points as rows of a square-ish image, one invocation each.
    const auto n = static_cast<std::uint32_t>(points.size());
    const std::uint32_t w = std::min<std::uint32_t>(n, 256), h = (n + w - 1) / w;
    const std::size_t slots = std::size_t{w} * h;
    std::vector<gpu::vec4> rows(slots, gpu::vec4{0, 0, 0, 0});
    // The hint travels in w, as its bits.
    for (std::size_t i = 0; i < points.size(); ++i)
        rows[i] = row(points[i], std::bit_cast<float>(i < hints.size() ? hints[i] : gpu::kNoCell));
    const bool coherent = !hints.empty() && scene.has_neighbours();
    const DeviceBuffer input = filled_buffer(context_, "points", rows.data(), slots * 16);
    std::optional<DeviceBuffer> lo_input;
    if (scene.two_float() && !residuals.empty()) {
        std::vector<gpu::vec4> lo_rows(slots, gpu::vec4{0, 0, 0, 0});
        for (std::size_t i = 0; i < points.size() && i < residuals.size(); ++i) lo_rows[i] = row(residuals[i], 0);
        lo_input = filled_buffer(context_, "point residuals", lo_rows.data(), slots * 16);
    }
    DeviceBuffer values = DeviceBuffer::output(context_, "locate values", slots * 16);
    DeviceBuffer counters = DeviceBuffer::output(context_, "locate counters", slots * sizeof(gpu::RaycastCounters));

    gpu::RenderParams p{};
    p.image = {w, h, 1, n};
    scene.fill(p);
    p.tables = {0, input.address()};
    p.outputs = {values.address(), counters.address()};
    p.point_lo = {lo_input ? lo_input->address() : 0, 0};
    const DeviceBuffer params = filled_buffer(context_, "locate params", &p, sizeof(p));
    const gpu::RaycastPush push{{params.address(), 0}};
    kernel(scene.structure(), interpolation, true, gpu::kModeLocate, coherent, scene.two_float())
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
        r.hint_hits = c[i].walk[1];
        r.walk_steps = c[i].walk[2];
        r.fallbacks = c[i].walk[3];
        r.copy = c[i].fold[0];
        r.fold_retries = c[i].fold[1];
        r.uvw = {v[i][0], v[i][1], v[i][2]};
        r.value = v[i][3];
    }
    return out;
}

}  // namespace cylacc
