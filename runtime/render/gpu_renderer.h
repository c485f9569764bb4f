#pragma once
// The GPU ray caster: one part, one field frame and one acceleration structure on the device
// (GpuScene), rendered by shaders/raycast.comp (GpuRenderer). It computes what the CPU
// renderer's float mode computes (runtime/render/cpu_renderer.h): the same rays, sample positions,
// cells tested in the same order (format/geometry/locate.h), table transfer function and compositing, so
// images agree closely and the per-pixel work counters exactly.
//
// An archive with two-float positions (CellMeshView::residuals) is rendered by the two-float
// variant of the kernel, which tests cells in double on hi + lo as format/geometry/locate.h does;
// it needs a device with shaderFloat64 (VulkanContext::has_float64).
//
// Inputs are plain spans (positions, hexahedra, field values, structure arrays), typically
// sections of a memory-mapped archive. With UploadConfig's kAuto they are imported zero-copy
// where the device shares host memory and the span is page-aligned (or `enclosing` says the
// pages around it are readable), else staged; GpuScene::loads() says which, per section. An
// imported span aliases host memory: it must outlive the scene and stay unchanged.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/bvh_layout.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/render_params.h"
#include "format/archive/structure_kind.h"
#include "runtime/render/camera.h"
#include "runtime/vulkan/compute_kernel.h"
#include "runtime/render/cpu_renderer.h"
#include "runtime/vulkan/device_buffer.h"
#include "runtime/image/image.h"
#include "runtime/render/render_result.h"
#include "runtime/render/render_settings.h"
#include "runtime/render/transfer_function.h"

namespace cylacc {

class VulkanContext;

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
        // A cell_neighbours section (6 u32 per cell), for coherent location; empty: none, and
        // renders ask the structure for every sample.
        std::span<const std::uint32_t> neighbours;
        // The field holds one value per cell (rendered with kInterpolationCellConstant), not one
        // per vertex.
        bool per_cell_field = false;
        // A periodic archive's periodic_turns section (format/geometry/periodic_fold.h): every sample
        // is folded into the stored sector; empty: nothing is folded. With it, a world vector
        // component's turn parts (SampledField), one per field value, or empty.
        std::span<const PeriodicTurn> periodic_turns;
        std::span<const float> field_turn_cos, field_turn_sin;
    };

    // Throws InputError("scene", ...) when the field does not have one value per vertex (or per
    // cell, with per_cell_field), the mesh has residuals but not one per position, or two-float
    // positions on a device without shaderFloat64 (kNeedsFloat64 says so), the
    // structure's space is unknown, or the mesh is empty. Structure contents are not validated
    // here (that is cylacc-validate's job): the shader range-checks every index.
    static GpuScene upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                           const GridView& grid, const Config& config);
    static GpuScene upload(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                           const BvhView& bvh, const Config& config);

    // The kind the structure's family and header space make it.
    StructureKind structure() const { return structure_; }
    const AabbD& part_bounds() const { return part_bounds_; }
    bool has_neighbours() const { return has_neighbours_; }
    // The mesh has two-float positions: the two-float kernel renders it.
    bool two_float() const { return two_float_; }
    const std::vector<SectionLoad>& loads() const { return loads_; }
    double load_seconds() const;   // sum of the sections' upload times
    std::string load_summary() const;  // "positions imported 1.2 MB 0.3 ms, ..."

    // The shader's view: bindings and the grid header rows of RenderParams.
    void fill(gpu::RenderParams& params) const;

private:
    GpuScene() = default;
    // One section of the structure: what it is called in loads() and errors, its elements.
    struct Section {
        const char* name;
        std::span<const std::byte> bytes;
        std::uint32_t stride;
    };
    static GpuScene upload_scene(VulkanContext& context, const CellMeshView& mesh, std::span<const float> field,
                                 StructureKind structure, const std::array<Section, 3>& sections, const Config& config);
    void add(VulkanContext& context, DeviceBuffer& slot, const Section& section, const Config& config);

    StructureKind structure_ = StructureKind::cart_grid;
    AabbD part_bounds_{};
    GridHeader grid_header_{};
    DeviceBuffer positions_, hexes_, field_, nodes_, leaves_, refs_, neighbours_;
    DeviceBuffer periodic_turns_, field_turn_cos_, field_turn_sin_, residuals_, double_cells_;
    bool has_neighbours_ = false;
    bool two_float_ = false;
    bool periodic_ = false, field_turns_ = false;
    std::vector<SectionLoad> loads_;
};

// Why a device cannot render an archive with two-float positions (the error's text after its subject).
inline constexpr const char* kNeedsFloat64 =
    "has two-float positions and needs a GPU with 64-bit floats (shaderFloat64); render it with --device cpu";

struct GpuRenderConfig {
    RenderSettings settings;  // size, steps, termination, sample cap, interpolation, counters
    // Resumable marching (format/geometry/render_params.h): each pass advances every unfinished ray by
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

// One point located by the kernel as a sample of the render would locate it.
struct GpuLocateResult {
    std::uint32_t cell = gpu::kNoCell;
    std::uint32_t copy = 0;          // a periodic archive's copy the point was found in
    std::uint32_t fold_retries = 0;  // structure queries in a copy beside the window's
    std::uint32_t hint_hits = 0, walk_steps = 0, fallbacks = 0;  // with hints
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

    // Throws InputError for unusable settings or transfer function as render_cpu does, and
    // InputError("render", ...) for zero pass budgets or rays still unfinished after
    // config.max_passes.
    RenderResult render(const GpuScene& scene, const Camera& camera, const TransferFunction& tf,
                        const GpuRenderConfig& config);

    // Locates each point as one sample (tests and diagnostics). With `hints` (one per point,
    // kNoCell: none) and a scene with neighbours, point i walks from hints[i] first, as a sample
    // of a coherent render walks from its ray's previous cell.
    std::vector<GpuLocateResult> locate(const GpuScene& scene, std::span<const Vec3f> points,
                                        Interpolation interpolation = Interpolation::kTrilinear,
                                        std::span<const std::uint32_t> hints = {});
    // Points given in double (split_point): with two-float positions each is located as
    // locate_batch locates a SplitPoint, its lo part read by the double predicate; otherwise as hi.
    std::vector<GpuLocateResult> locate(const GpuScene& scene, std::span<const SplitPoint> points,
                                        Interpolation interpolation = Interpolation::kTrilinear,
                                        std::span<const std::uint32_t> hints = {});

private:
    std::vector<GpuLocateResult> locate_points(const GpuScene& scene, std::span<const Vec3f> points,
                                               std::span<const Vec3f> residuals, Interpolation interpolation,
                                               std::span<const std::uint32_t> hints);
    ComputeKernel& kernel(StructureKind structure, Interpolation interpolation, bool counters, std::uint32_t mode,
                          bool coherent, bool two_float);

    VulkanContext& context_;
    std::map<std::uint32_t, std::unique_ptr<ComputeKernel>> kernels_;  // by specialization
};

}  // namespace cylacc
