#pragma once
// Where a ray takes its samples and how they add up: the paper's ray casting (section 3) with
// samples evenly spaced along the ray, a transfer function per sample, front-to-back compositing
// and termination once the pixel is saturated (section 7.3). Header-only and templated on
// float/double so the compute shader is a line-by-line port: only +, −, ×, ÷, min, max, floor,
// ceil, sqrt and pow, no library calls whose precision differs between C++ and GLSL beyond the
// Vulkan spec's ulp bounds.
//
// Choices, stated once:
//   - Rays are unit length, so t is the distance from the eye.
//   - The sample grid is global along each ray and anchored at the eye: sample k sits at
//     t_k = (k + 0.5)·step. A ray entering the part's box at t0 starts at the first k with
//     t_k ≥ t0 and stops before t_k ≥ t1. Samples therefore do not swim when the box changes
//     (a tighter box, another structure, a moving frame with the same camera) and every structure
//     sees the same sample positions for the same camera and step.
//   - A camera inside the box starts at t0 = 0: nothing behind the eye is sampled.
//   - The number of samples per ray is capped (RayMarchParams::max_samples); a ray that reaches
//     the cap is reported as truncated, never silently cut.
//   - Transfer-function opacity is defined per reference_step. A sample taken over `step`
//     contributes α' = 1 − (1 − α)^(step / reference_step) (the exact Beer–Lambert rescaling for
//     a medium that is constant over the step), so changing the step changes the sampling, not
//     the look.
//   - Colours are composited front to back with premultiplied accumulation:
//     C += (1 − A)·α'·c, A += (1 − A)·α'; the ray stops once A ≥ termination_alpha.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/render_params.h"  // kMaxSampleIndex, shared with the shader
#include "format/geometry/vec3.h"

namespace cylacc {

// Straight (non-premultiplied) colour plus opacity for a sample; premultiplied for an accumulator.
template <class T>
struct Rgba {
    T r = 0, g = 0, b = 0, a = 0;
    friend constexpr bool operator==(const Rgba&, const Rgba&) = default;
};

inline constexpr std::uint32_t kDefaultMaxSamplesPerRay = 1u << 16;
inline constexpr double kDefaultTerminationAlpha = 0.99;
// Default step when none is given: the part's diagonal over this many samples.
inline constexpr double kDefaultSamplesPerDiagonal = 512.0;
// Sample indices stay below 2^24 so that T(k) is exact in float as in double.
using gpu::kMaxSampleIndex;

template <class T>
struct RayInterval {
    T t0 = 0;  // entry, ≥ 0
    T t1 = 0;  // exit, ≥ t0
};

// Slab test. An axis with a zero direction component (+0 or −0) is tested by position instead of
// dividing (which would give 0·∞ = NaN on a slab plane), so rays parallel to a face are exact: in
// the slab they are unconstrained by it, outside it they miss. The box is closed: a ray grazing
// a face hits with t0 == t1. The entry is clamped to the eye (t ≥ 0); returns false on a miss or
// when the box lies behind the eye.
// The part's double box rounded outward to float: the box the float path (the shader, the CPU
// renderer's float mode) clips rays to, so that it never clips a sample the double box contains.
inline AabbF outward_float_box(const AabbD& b) {
    AabbF f;
    for (int k = 0; k < 3; ++k) {
        float lo = static_cast<float>(b.lo[k]), hi = static_cast<float>(b.hi[k]);
        if (static_cast<double>(lo) > b.lo[k]) lo = std::nextafter(lo, -std::numeric_limits<float>::infinity());
        if (static_cast<double>(hi) < b.hi[k]) hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
        f.lo[k] = lo;
        f.hi[k] = hi;
    }
    return f;
}

template <class T>
bool intersect_ray_aabb(const Vec3<T>& origin, const Vec3<T>& direction, const Aabb<T>& box,
                        RayInterval<T>& out) {
    T t_near = T(0);
    T t_far = std::numeric_limits<T>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
        const T o = origin[axis], d = direction[axis], lo = box.lo[axis], hi = box.hi[axis];
        if (d == T(0)) {
            if (o < lo || o > hi) return false;
            continue;
        }
        const T ta = (lo - o) / d, tb = (hi - o) / d;
        t_near = std::max(t_near, std::min(ta, tb));
        t_far = std::min(t_far, std::max(ta, tb));
    }
    if (!(t_near <= t_far)) return false;
    out = {t_near, t_far};
    return true;
}

template <class T>
T sample_t(std::uint32_t k, T step) {
    return (static_cast<T>(k) + T(0.5)) * step;
}

// The first grid index whose sample lies at or after t0. The ceil is corrected by one step where
// rounding put the sample just before t0, so "samples inside [t0, t1)" holds in float too.
template <class T>
std::uint32_t first_sample_index(T t0, T step) {
    const T k = std::ceil(t0 / step - T(0.5));
    if (!(k < static_cast<T>(kMaxSampleIndex))) return kMaxSampleIndex;
    std::uint32_t first = k > T(0) ? static_cast<std::uint32_t>(k) : 0u;
    if (sample_t(first, step) < t0) ++first;
    return first;
}

template <class T>
T correct_opacity(T alpha, T step_over_reference) {
    const T a = std::min(std::max(alpha, T(0)), T(1));
    return T(1) - std::pow(T(1) - a, step_over_reference);
}

// Adds a sample with straight colour `c` and step-corrected opacity `alpha` behind `acc`.
template <class T>
void composite_front_to_back(Rgba<T>& acc, const Rgba<T>& c, T alpha) {
    const T w = (T(1) - acc.a) * alpha;
    acc.r += w * c.r;
    acc.g += w * c.g;
    acc.b += w * c.b;
    acc.a += w;
}

template <class T>
struct RayMarchParams {
    T step = 0;                        // sampling distance along the ray, > 0
    T step_over_reference = 1;         // step / the transfer function's reference step
    T termination_alpha = T(kDefaultTerminationAlpha);  // > 1 disables early termination
    std::uint32_t max_samples = kDefaultMaxSamplesPerRay;
};

template <class T>
struct RayMarchResult {
    Rgba<T> color;                 // premultiplied
    std::uint32_t samples = 0;     // positions visited (each one a point-location query)
    bool terminated = false;       // stopped early: accumulated alpha reached the threshold
    bool truncated = false;        // stopped by max_samples (or kMaxSampleIndex) before leaving the box
};

// Marches one ray over [iv.t0, iv.t1). `shade(t, color)` is called for each sample position in
// order; it returns false where the sample has no value (outside every cell), else fills the
// sample's straight colour and per-reference-step opacity.
template <class T, class Shade>
RayMarchResult<T> march_ray(const RayInterval<T>& iv, const RayMarchParams<T>& params, Shade&& shade) {
    RayMarchResult<T> result;
    const std::uint32_t first = first_sample_index(iv.t0, params.step);
    for (std::uint32_t i = 0;; ++i) {
        const std::uint32_t k = first + i;
        if (k >= kMaxSampleIndex) {
            // Past 2^24 steps from the eye t_k is no longer exact in float: stop, and say so.
            result.truncated = true;
            break;
        }
        const T t = sample_t(k, params.step);
        if (!(t < iv.t1)) break;
        if (i == params.max_samples) {
            result.truncated = true;
            break;
        }
        ++result.samples;
        Rgba<T> c;
        if (!shade(t, c)) continue;
        composite_front_to_back(result.color, c, correct_opacity(c.a, params.step_over_reference));
        if (result.color.a >= params.termination_alpha) {
            result.terminated = true;
            break;
        }
    }
    return result;
}

// Gradient shading with a headlight: the light comes from the eye along the ray, so the
// Phong half vector is the ray direction itself and one cosine serves diffuse and specular
// (format/geometry/render_params.h gives the terms). Two-sided, since a field's gradient points
// either way; a zero gradient (a constant cell) leaves the colour as it is.
template <class T>
Rgba<T> shade_headlight(const Rgba<T>& c, const Vec3<T>& gradient, const Vec3<T>& direction) {
    const T len2 = dot(gradient, gradient);
    if (!(len2 > T(0))) return c;
    const T cosine = std::min(std::abs(dot(gradient, direction)) / std::sqrt(len2), T(1));
    const T lit = T(gpu::kShadingAmbient) + T(gpu::kShadingDiffuse) * cosine;
    const T highlight = T(gpu::kShadingSpecular) * std::pow(cosine, T(gpu::kShadingShininess));
    return {std::min(c.r * lit + highlight, T(1)), std::min(c.g * lit + highlight, T(1)),
            std::min(c.b * lit + highlight, T(1)), c.a};
}

// The positions a ray samples, for counting and tests: the same loop without shading.
template <class T>
std::uint32_t count_samples(const RayInterval<T>& iv, T step, std::uint32_t max_samples) {
    RayMarchParams<T> p;
    p.step = step;
    p.max_samples = max_samples;
    return march_ray(iv, p, [](T, Rgba<T>&) { return false; }).samples;
}

}  // namespace cylacc
