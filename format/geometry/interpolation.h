#pragma once
// How a field's value at a point comes from the corners of the cell containing it, one choice
// for every consumer: the renderers (runtime/render/render_settings.h), the point probe
// (runtime/probe/point_probe.h) and their command lines. The values are the raycast kernel's
// specialization constants (format/geometry/render_params.h).
#include <cstdint>
#include <optional>
#include <string_view>

#include "format/geometry/render_params.h"

namespace cylacc {

enum class Interpolation : std::uint32_t {
    kTrilinear = gpu::kInterpolationTrilinear,              // with the predicate's (u, v, w)
    kInverseDistance = gpu::kInterpolationInverseDistance,  // the paper's weighting
    // A cell field's value in the located cell, piecewise constant as a finite-volume solver holds
    // it (format/archive/field_spec.h); the other two sample a cell field averaged to the vertices.
    kCellConstant = gpu::kInterpolationCellConstant,
};

inline constexpr Interpolation kInterpolations[] = {Interpolation::kTrilinear, Interpolation::kInverseDistance,
                                                    Interpolation::kCellConstant};

// "trilinear", "idw", "constant": the names the command lines and the reports use.
constexpr const char* interpolation_name(Interpolation interpolation) {
    switch (interpolation) {
    case Interpolation::kInverseDistance: return "idw";
    case Interpolation::kCellConstant: return "constant";
    case Interpolation::kTrilinear: break;
    }
    return "trilinear";
}

inline std::optional<Interpolation> parse_interpolation_name(std::string_view text) {
    for (Interpolation i : kInterpolations)
        if (text == interpolation_name(i)) return i;
    return std::nullopt;
}

}  // namespace cylacc
