#pragma once
// The atan2 of cylacc: θ = atan2(y, x) in [0, 2π), the same polynomial on the CPU and in the
// shaders. The float version is format/geometry/cyl_math.glsl compiled as C++, so the bake and the
// error model see the arithmetic the GPU performs rather than GLSL's atan, whose precision
// the Vulkan specification leaves loose. Its error bound is kCylAtan2MaxError.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cylacc {

namespace glsl {
// The GLSL built-ins the shared file uses, for float only, so that no integer or double
// overload of the C library can be picked by accident.
inline float abs(float v) { return std::fabs(v); }
inline float min(float a, float b) { return b < a ? b : a; }
inline float max(float a, float b) { return a < b ? b : a; }
inline float sqrt(float v) { return std::sqrt(v); }
#define CYL_INLINE inline
#define CYL_CONST inline constexpr
#include "format/geometry/cyl_math.glsl"
#undef CYL_INLINE
#undef CYL_CONST
}  // namespace glsl

using glsl::kCylAtan2MaxError;
using glsl::kCylRadiusAbsError;
using glsl::kCylRadiusRelError;
using glsl::kCylTwoPiF;

// Float: exactly the shader's arithmetic.
inline float cyl_atan2(float y, float x) { return glsl::cyl_atan2(y, x); }

// Double: the reference, std::atan2 mapped to [0, 2π). Its error is a few 1e-16.
inline double cyl_atan2(double y, double x) {
    double a = std::atan2(y, x);
    if (a < 0) a += 2 * std::numbers::pi;
    if (a >= 2 * std::numbers::pi) a = 0;
    return a;
}

}  // namespace cylacc
