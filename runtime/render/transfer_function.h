#pragma once
// Transfer functions: a colour map and an opacity ramp over a value range [lo, hi]. Control
// points sit at normalised positions x = (value − lo)/(hi − lo) ∈ [0, 1] and are interpolated
// linearly in linear RGB; values outside the range take the end points' colour and opacity.
// Opacity is per reference step (runtime/render/ray_sampling.h rescales it to the sampling step).
//
// The GPU reads a TfTable: kTfTableSize entries sampled from the function at evenly spaced values
// over [lo, hi], looked up with linear interpolation between entries (tf_table_lookup, which the
// shader repeats). The double-precision CPU renderer evaluates the control points directly.
//
// File format (JSON; every key optional except the colour):
//   {
//     "range":    [lo, hi],                  value range; default the field's range over the frame
//     "space":    "normalized" | "value",    what x means in the point lists (default normalized);
//                                            with "value" the points are data values and the
//                                            range defaults to [first x, last x]
//     "colormap": "viridis",                 a built-in colour map, or
//     "color":    [[x, r, g, b], ...],       colour control points, or
//     "points":   [[x, r, g, b, a], ...],    colour and opacity at once
//     "opacity":  [[x, a], ...]              opacity ramp (not with "points"); default the built-in ramp
//   }
// Positions are non-decreasing (a repeated x is a step), components are in [0, 1], at least two
// points; unknown keys are rejected, so a misspelt key is an error, not a silent default.
// A ParaView colour map export (a JSON array of presets, or an object with "RGBPoints") is read
// as runtime/render/paraview_colormap.h describes.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "format/geometry/render_params.h"  // kTfTableSize and TfTableEntries, shared with the shader
#include "runtime/render/ray_sampling.h"

namespace cylacc {

struct TfColorPoint {
    double x = 0;
    double r = 0, g = 0, b = 0;
    friend bool operator==(const TfColorPoint&, const TfColorPoint&) = default;
};

struct TfOpacityPoint {
    double x = 0;
    double a = 0;
    friend bool operator==(const TfOpacityPoint&, const TfOpacityPoint&) = default;
};

// The built-in opacity ramp: linear from 0 at lo to this at hi, per reference step. With the
// default reference step (a 512th of the part's diagonal) a ray through ~100 samples at the top
// of the range saturates, so the inside of a part stays visible.
inline constexpr double kDefaultMaxOpacity = 0.05;

// Opacity presets, over normalised positions (--opacity): "ramp" (the built-in ramp above),
// "flat" (half its top everywhere), "bands" (five isosurface-like peaks), "high" and "low"
// (only the top or bottom 40% of the range, steeply). Throws InputError("--opacity", ...)
// listing the names for an unknown one.
inline constexpr const char* kDefaultOpacityPreset = "ramp";
std::vector<std::string_view> opacity_preset_names();  // names of static storage
std::vector<TfOpacityPoint> opacity_preset(std::string_view name);

struct TransferFunction {
    std::vector<TfColorPoint> color;      // x non-decreasing in [0, 1]
    std::vector<TfOpacityPoint> opacity;  // x non-decreasing in [0, 1]
    double lo = 0, hi = 1;
    bool has_range = false;  // false: the caller sets the field's range with set_range()

    // Sets [lo, hi]. A degenerate range (a constant field) is widened symmetrically so the
    // constant maps to x = 0.5 instead of dividing by zero.
    void set_range(double range_lo, double range_hi);
    double normalized(double value) const;
    // Straight colour and per-reference-step opacity.
    Rgba<double> evaluate(double value) const;
    friend bool operator==(const TransferFunction&, const TransferFunction&) = default;
};

// Throws InputError("--tf", ...) unless a renderer can use `tf`: it has a range and colour and
// opacity points.
void check_transfer_function(const TransferFunction& tf);

// "coolwarm", "grayscale", "inferno", "viridis".
std::vector<std::string> builtin_transfer_function_names();

// A built-in colour map with the default opacity ramp and no range. Throws InputError("--tf", ...)
// listing the names for an unknown one.
TransferFunction builtin_transfer_function(std::string_view name);

// Parses the JSON format above; `subject` (a path) names the file in every error.
TransferFunction parse_transfer_function(std::string_view text, const std::string& subject);
TransferFunction load_transfer_function(const std::filesystem::path& path);

// The --tf option: a built-in name, else a file path (write ./viridis to read a file of that name).
TransferFunction transfer_function_from_option(const std::string& text);

using gpu::kTfTableSize;

struct TfTable {
    std::array<std::array<float, 4>, kTfTableSize> rgba{};  // entry i: value lo + i/(N−1)·(hi − lo)
    float lo = 0;
    float inv_span = 1;  // 1 / (hi − lo)
};
static_assert(sizeof(TfTable::rgba) == sizeof(gpu::TfTableEntries), "the GPU reads rgba as one TfTableEntries");

TfTable sample_table(const TransferFunction& tf);

template <class T>
Rgba<T> tf_table_lookup(const TfTable& table, T value) {
    constexpr T last = static_cast<T>(kTfTableSize - 1);
    T x = (value - static_cast<T>(table.lo)) * static_cast<T>(table.inv_span);
    // Written so that a NaN value (a corrupt field) maps to x = 0 instead of an invalid index.
    x = x > T(0) ? std::min(x, T(1)) * last : T(0);
    const std::uint32_t i = std::min(static_cast<std::uint32_t>(std::floor(x)), kTfTableSize - 2);
    const T f = x - static_cast<T>(i);
    const auto& e0 = table.rgba[i];
    const auto& e1 = table.rgba[i + 1];
    const auto lerp = [f](float a, float b) { return static_cast<T>(a) + f * (static_cast<T>(b) - static_cast<T>(a)); };
    return {lerp(e0[0], e1[0]), lerp(e0[1], e1[1]), lerp(e0[2], e1[2]), lerp(e0[3], e1[3])};
}

}  // namespace cylacc
