#pragma once
// How a frame is sampled and composited, whichever renderer takes it: image size, sampling
// distance, the length the opacity refers to, interpolation, early termination, the per-ray
// sample cap and the per-pixel counters. The CPU reference renderer (runtime/render/cpu_renderer.h),
// the GPU renderer (runtime/render/gpu_renderer.h), a render of an archive (runtime/render/render_job.h) and
// the sweep (runtime/render/render_sweep.h) all hold one RenderSettings, and one function checks it.
#include <cstdint>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/interpolation.h"
#include "format/geometry/render_params.h"
#include "runtime/render/ray_sampling.h"

namespace cylacc {

// The upper bound on image sides: 16384² RGBA float plus counters is ~6 GB, more is a typo.
inline constexpr std::uint32_t kMaxImageSide = 16384;
// Image sides when none are given (cylacc-render's --size).
inline constexpr std::uint32_t kDefaultImageSide = 512;

struct RenderSettings {
    std::uint32_t width = kDefaultImageSide;
    std::uint32_t height = kDefaultImageSide;
    // Sampling distance along the ray in axis-frame units; 0: the part's diagonal / 512.
    double step = 0;
    // Length the transfer function's opacity refers to; 0: the part's diagonal / 512, so that a
    // finer step changes the sampling and not the look.
    double reference_step = 0;
    double termination_alpha = kDefaultTerminationAlpha;  // > 1 disables early termination
    std::uint32_t max_samples_per_ray = kDefaultMaxSamplesPerRay;  // in [1, kMaxSampleIndex]
    // The GPU kernel interpolates so; on the CPU the sample function does, and must match.
    Interpolation interpolation = Interpolation::kTrilinear;
    // Per-pixel counter channels (the kChannel* names of runtime/render/render_result.h); on the GPU
    // also the frame's work totals, which are zero with counters off.
    bool counters = true;
    // Coherent location (format/geometry/hinted_walk.glsl): each sample first walks from the cell the
    // ray's previous sample was found in, across the scene's cell_neighbours, and asks the
    // structure only when that finds nothing. Scenes without cell_neighbours ignore it.
    bool coherent = true;
    // Gradient shading (shade_headlight of runtime/render/ray_sampling.h): each sample's colour lit
    // by a headlight on the gradient of the trilinear interpolant in its cell.
    bool shading = false;
};

// Throws InputError for settings no renderer can use, naming cylacc-render's option where it has
// one ("--size", "--step", "--reference-step"), else "render settings".
void check_render_settings(const RenderSettings& settings);

// The distances a render samples with, once the settings' zeros are replaced by the defaults
// for the part (its diagonal / kDefaultSamplesPerDiagonal).
struct SampleSpacing {
    double step = 0;
    double reference_step = 0;
};
SampleSpacing sample_spacing(const RenderSettings& settings, const AabbD& part_bounds);

// The default step and reference step for a part: its diagonal / kDefaultSamplesPerDiagonal.
double default_step_for(const AabbD& part_bounds);

}  // namespace cylacc
