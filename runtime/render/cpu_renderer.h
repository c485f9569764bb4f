#pragma once
// The CPU reference renderer: the paper's ray casting (runtime/render/ray_sampling.h) over a part's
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

#include "format/geometry/cell_bounds.h"
#include "format/geometry/locate.h"
#include "format/geometry/vec3.h"
#include "runtime/render/camera.h"
#include "runtime/image/image.h"
#include "runtime/render/ray_sampling.h"
#include "runtime/render/render_result.h"
#include "runtime/render/render_settings.h"
#include "runtime/render/transfer_function.h"

namespace cylacc {

// Work one ray's samples cost, added up by the sample function: the point-location counters of
// format/geometry/locate.h (the paper's indicators, section 7, and coherent location's), and the
// ray's coherence hint, the cell its last sample was found in, which a coherent sample function
// starts from and updates (locate_hinted).
struct SampleCounters : LocateCounters {
    std::uint32_t hint = kNoCell;
    std::uint32_t hint_copy = 0;  // a periodic archive's copy the hint cell was found in
    // With shading the renderer sets `gradient_wanted`, and the sample function stores in
    // `gradient` the field's gradient at the point it returned a value for (the trilinear
    // interpolant's in the located cell, trilinear_gradient of format/geometry/hex_predicate.h).
    bool gradient_wanted = false;
    Vec3d gradient{};

    // Adds the work of one point location.
    void add(const LocateCounters& work) { *this += work; }
};

// Returns the field's value at an axis-frame point, or nullopt outside every cell, and adds the
// work it did to `counters`.
using SampleFunction = std::function<std::optional<double>(const Vec3d& point, SampleCounters& counters)>;

enum class RenderPrecision : std::uint8_t { kDouble, kFloat };

struct CpuRenderConfig {
    // Size, steps, termination, sample cap; `counters` adds the four kChannel* channels (the
    // frame totals are counted either way). The sample function does the interpolation.
    RenderSettings settings;
    unsigned threads = 0;  // 0: one per hardware thread
    RenderPrecision precision = RenderPrecision::kDouble;
};

// Throws InputError for unusable settings (check_render_settings), InputError("--tf", ...) for
// a transfer function without a range, and InputError("bounds", ...) for an empty part box.
// Exceptions thrown by the sample function are rethrown after all threads have stopped.
Image render_cpu(const Camera& camera, const AabbD& part_bounds, const TransferFunction& tf,
                 const SampleFunction& sample, const CpuRenderConfig& config, RenderStats* stats = nullptr);

}  // namespace cylacc
