#pragma once
// The GPU ray caster: one part, one field frame and one acceleration structure on the device
// (GpuScene), rendered by shaders/raycast.comp (GpuRenderer). It computes what the CPU
// renderer's float mode computes (runtime/cpu_renderer.h): the same rays, sample positions,
// cells tested in the same order (format/locate.h), table transfer function and compositing, so
// images agree closely and the per-pixel work counters exactly.
//
// Inputs are plain spans (positions, hexahedra, field values, structure arrays), typically
// sections of a memory-mapped archive. With UploadConfig's kAuto they are imported zero-copy
// where the device shares host memory and the span is page-aligned (or `enclosing` says the
// pages around it are readable), else staged; GpuScene::loads() says which, per section. An
// imported span aliases host memory: it must outlive the scene and stay unchanged.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "format/bvh_layout.h"
#include "format/cell_bounds.h"
#include "format/cell_mesh.h"
#include "format/grid_layout.h"
#include "format/render_params.h"
#include "runtime/camera.h"
#include "runtime/compute_kernel.h"
#include "runtime/cpu_renderer.h"
#include "runtime/device_buffer.h"
#include "runtime/image.h"
#include "runtime/transfer_function.h"

namespace cylacc {

class VulkanContext;

enum class GpuStructure : std::uint32_t {
    kCartesianGrid = gpu::kStructureCartesianGrid,
    kCylindricalGrid = gpu::kStructureCylindricalGrid,
    kCartesianBvh = gpu::kStructureCartesianBvh,
    kCylindricalBvh = gpu::kStructureCylindricalBvh,
};
const char* gpu_structure_name(GpuStructure s);  // "cartesian-grid", "cylindrical-bvh", ...

enum class Interpolation : std::uint32_t {
    kTrilinear = gpu::kInterpolationTrilinear,
    kInverseDistance = gpu::kInterpolationInverseDistance,
};

// How one section reached the device.
struct SectionLoad {
    std::string name;  // "positions", "hexes", "field", "grid top cells", ...
    UploadStats stats;
};

class GpuScene {
public:
    struct Config {
        DeviceBuffer::UploadConfig upload;  // the same policy for every section
        // The part's axis-frame box the rays are clipped to; empty: the positions' AABB.
        std::optional<AabbD> part_bounds;
    };

    // Throws InputError("scene", ...) when the field does not have one value per vertex, the
    // structure's space does not match its kind, or the mesh is empty. Structure contents are
    // not validated here (that is cylacc-validate's job): the shader range-checks every index.
    static GpuScene upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                           const GridView& grid, const Config& config);
    static GpuScene upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                           const BvhView& bvh, const Config& config);

    GpuStructure structure() const { return structure_; }
    const AabbD& part_bounds() const { return part_bounds_; }
    const std::vector<SectionLoad>& loads() const { return loads_; }
    double load_seconds() const;   // sum of the sections' upload times
    std::string load_summary() const;  // "positions imported 1.2 MB 0.3 ms, ..."

    // The shader's view: bindings and the grid header rows of RenderParams.
    void fill(gpu::RenderParams& params) const;

private:
    GpuScene() = default;
    static GpuScene upload_mesh(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                                const Config& config);
    void add(VulkanContext& context, DeviceBuffer& slot, const std::string& name, std::span<const std::byte> bytes,
             std::uint32_t stride, const Config& config);

    GpuStructure structure_ = GpuStructure::kCartesianGrid;
    AabbD part_bounds_{};
    GridHeader grid_header_{};
    DeviceBuffer positions_, hexes_, field_, nodes_, leaves_, refs_;
    std::vector<SectionLoad> loads_;
};

struct GpuRenderConfig {
    std::uint32_t width = 256;
    std::uint32_t height = 256;
    double step = 0;            // 0: the part's diagonal / 512 (default_step_for)
    double reference_step = 0;  // 0: likewise
    double termination_alpha = kDefaultTerminationAlpha;  // > 1 disables early termination
    std::uint32_t max_samples_per_ray = kDefaultMaxSamplesPerRay;
    Interpolation interpolation = Interpolation::kTrilinear;
    bool counters = true;  // per-pixel counter channels and frame totals (kChannel* names)
    // Resumable marching (format/render_params.h): each pass advances every unfinished ray by
    // at most this many samples, fewer once it has run this many loop iterations, so no
    // invocation nears lavapipe's loop limit; passes repeat until every ray is done.
    std::uint32_t samples_per_pass = gpu::kDefaultSamplesPerPass;
    std::uint32_t loop_iterations_per_pass = gpu::kDefaultLoopIterationsPerPass;
    // Each pass takes at least one sample of every unfinished ray, so max_samples_per_ray + 1
    // passes always suffice; a valid render at the defaults needs tens. More passes than this
    // is an error (a driver not keeping the state, or budgets far too small for the scene).
    std::uint32_t max_passes = 4096;
    // lavapipe runs a 64×64 tile of a few hundred samples per pixel in well under a second.
    ComputeKernel::DispatchConfig dispatch{.tile_width = 64, .tile_height = 64, .tiles_per_submit = 4,
                                           .timestamps = true};
};

struct GpuRenderStats {
    RenderStats frame;                    // the CPU renderer's totals (zero work with counters off)
    std::uint64_t not_converged = 0;      // predicate gave up on a sample's cell
    std::uint64_t invalid_references = 0; // hostile data: index out of range, stack or loop bound
    // Rays the driver stopped before any exit condition (gpu::kRayCutShort: lavapipe's limit of
    // 65535 loop iterations per invocation); their pixels and counters are incomplete. Passes
    // keep each invocation far below the limit, so this stays 0 short of hostile data.
    std::uint64_t rays_cut_short = 0;
};

struct GpuRenderResult {
    Image image;  // RGBA, plus kChannelSamplesTaken ... kChannelLeafNodes with counters on
    GpuRenderStats stats;
    std::optional<double> gpu_seconds;  // timestamps, all tiles of all passes
    std::uint32_t passes = 0;           // dispatches of the whole image until every ray was done
    double wall_seconds = 0;            // parameter upload, dispatch and read-back
    std::string device;                 // DeviceInfo::summary()
    std::string load;                   // GpuScene::load_summary()
    double load_seconds = 0;
};

// One point located by the kernel as a sample of the render would locate it.
struct GpuLocateResult {
    std::uint32_t cell = gpu::kRaycastNoCell;
    Vec3f uvw{};  // the predicate's parametric coordinates in `cell`
    float value = 0;
    std::uint32_t cells_tested = 0, internal_nodes = 0, leaf_nodes = 0;
    std::uint32_t invalid_references = 0, not_converged = 0;
};

class GpuRenderer {
public:
    explicit GpuRenderer(VulkanContext& context);
    GpuRenderer(const GpuRenderer&) = delete;
    GpuRenderer& operator=(const GpuRenderer&) = delete;
    ~GpuRenderer();

    // Throws InputError naming the option ("--size", "--step", "--tf", ...) as render_cpu does,
    // and InputError("render", ...) when rays are still unfinished after config.max_passes.
    GpuRenderResult render(const GpuScene& scene, const Camera& camera, const TransferFunction& tf,
                           const GpuRenderConfig& config);

    // Locates each point as one sample (tests and diagnostics).
    std::vector<GpuLocateResult> locate(const GpuScene& scene, std::span<const Vec3f> points,
                                        Interpolation interpolation = Interpolation::kTrilinear);

private:
    ComputeKernel& kernel(GpuStructure structure, Interpolation interpolation, bool counters, std::uint32_t mode);

    VulkanContext& context_;
    std::map<std::uint32_t, std::unique_ptr<ComputeKernel>> kernels_;  // by specialization
};

}  // namespace cylacc
