#include "runtime/render/render_settings.h"

#include <cmath>
#include <string>

#include "format/common/error.h"

namespace cylacc {

void check_render_settings(const RenderSettings& s) {
    if (s.width == 0 || s.height == 0 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        throw InputError("--size", "width and height must be in [1, " + std::to_string(kMaxImageSide) + "], got " +
                                       std::to_string(s.width) + "x" + std::to_string(s.height));
    if (!(s.step >= 0.0) || !std::isfinite(s.step))
        throw InputError("--step", "the sampling step must be positive and finite");
    if (!(s.reference_step >= 0.0) || !std::isfinite(s.reference_step))
        throw InputError("--reference-step", "the reference step must be positive and finite");
    if (!(s.termination_alpha > 0.0))
        throw InputError("render settings", "the termination threshold must be positive");
    // Past kMaxSampleIndex a sample's position is no longer exact in float (ray_sampling.h).
    if (s.max_samples_per_ray == 0 || s.max_samples_per_ray > kMaxSampleIndex)
        throw InputError("render settings", "samples per ray must be in [1, 2^24]");
}

double default_step_for(const AabbD& part_bounds) {
    const double diagonal = length(part_bounds.hi - part_bounds.lo);
    return diagonal > 0.0 ? diagonal / kDefaultSamplesPerDiagonal : 1.0;
}

SampleSpacing sample_spacing(const RenderSettings& settings, const AabbD& part_bounds) {
    const double fallback = default_step_for(part_bounds);
    return {settings.step > 0.0 ? settings.step : fallback,
            settings.reference_step > 0.0 ? settings.reference_step : fallback};
}

}  // namespace cylacc
