#pragma once
// The CPU reference renderer: the paper's ray casting (runtime/ray_sampling.h) over a part's
// axis-frame AABB, with point location and interpolation supplied by the caller, so it serves every
// acceleration structure (and analytic volumes in tests) alike.
//
// Two precisions:
//   - kDouble: ray set-up, sample positions, transfer function (its control points, evaluated
//     directly) and compositing in double. The reference image.
//   - kFloat: ray set-up and sample positions in float exactly as the compute shader computes them
//     (RayGenerator<float>, the float slab test against the box rounded outward to float, t and
//     p = o + t·d in float), the transfer function through its 256-entry table and compositing in
//     float. The points handed to the sample function are those floats, widened exactly to double,
//     so a caller that locates in float tests the same cells in the same order as the GPU and the
//     per-pixel counters can be compared one for one.
//
// Rows are shared among std::threads; the sample function is called concurrently and must be safe
// to call from several threads (a const structure and field are).
#include <cstdint>
#include <functional>
#include <optional>

#include "format/cell_bounds.h"
#include "format/vec3.h"
#include "runtime/camera.h"
#include "runtime/image.h"
#include "runtime/ray_sampling.h"
#include "runtime/transfer_function.h"

namespace cylacc {

// Work one sample cost, added up by the sample function (the paper's indicators, section 7).
struct SampleCounters {
    std::uint64_t cells_tested = 0;
    std::uint64_t internal_nodes_visited = 0;
    std::uint64_t leaf_nodes_visited = 0;
};

// Returns the field's value at an axis-frame point, or nullopt outside every cell, and adds the
// work it did to `counters`.
using SampleFunction = std::function<std::optional<double>(const Vec3d& point, SampleCounters& counters)>;

enum class RenderPrecision : std::uint8_t { kDouble, kFloat };

// Names of the per-pixel counter channels (UINT, saturating at 2^32 − 1).
inline constexpr const char* kChannelSamplesTaken = "samples_taken";
inline constexpr const char* kChannelCellsTested = "cells_tested";
inline constexpr const char* kChannelInternalNodes = "internal_nodes_visited";
inline constexpr const char* kChannelLeafNodes = "leaf_nodes_visited";

struct CpuRenderConfig {
    std::uint32_t width = 256;
    std::uint32_t height = 256;
    // Sampling distance along the ray in axis-frame units; 0: the part's diagonal / 512.
    double step = 0;
    // Length the transfer function's opacity refers to; 0: the part's diagonal / 512, so that a
    // finer step changes the sampling and not the look.
    double reference_step = 0;
    double termination_alpha = kDefaultTerminationAlpha;  // > 1 disables early termination
    std::uint32_t max_samples_per_ray = kDefaultMaxSamplesPerRay;
    unsigned threads = 0;  // 0: one per hardware thread
    RenderPrecision precision = RenderPrecision::kDouble;
    bool counter_channels = true;  // add the four kChannel* channels to the image
};

// Frame totals.
struct RenderStats {
    std::uint64_t rays = 0;
    std::uint64_t rays_hit = 0;         // rays that met the part's box
    std::uint64_t rays_terminated = 0;  // stopped early, pixel saturated
    std::uint64_t rays_truncated = 0;   // stopped by max_samples_per_ray
    std::uint64_t samples = 0;          // sample positions, one point-location query each
    std::uint64_t samples_found = 0;    // samples the sample function gave a value
    std::uint64_t cells_tested = 0;
    std::uint64_t internal_nodes_visited = 0;
    std::uint64_t leaf_nodes_visited = 0;
    double step = 0;                    // the step used (after defaults)
    double reference_step = 0;
    double seconds = 0;                 // wall clock of the render
};

// The default step and reference step for a part: its diagonal / kDefaultSamplesPerDiagonal.
double default_step_for(const AabbD& part_bounds);

// The upper bound on image sides: 16384² RGBA float plus counters is ~6 GB, more is a typo.
inline constexpr std::uint32_t kMaxImageSide = 16384;

// The checks of a render's settings that every renderer makes: InputError naming the setting by
// its cylacc-render option ("--size", "--step", "--reference-step", "--tf"); the termination
// threshold, which the tool sets only through --no-early-termination, is named
// "--termination-alpha".
void check_render_settings(std::uint32_t width, std::uint32_t height, double step, double reference_step,
                           double termination_alpha, const TransferFunction& tf);

// Throws InputError naming the option ("--step", "--size", ...) for an unusable configuration,
// and InputError("--tf", ...) for a transfer function without a range. Exceptions thrown by the
// sample function are rethrown after all threads have stopped.
Image render_cpu(const Camera& camera, const AabbD& part_bounds, const TransferFunction& tf,
                 const SampleFunction& sample, const CpuRenderConfig& config, RenderStats* stats = nullptr);

}  // namespace cylacc
