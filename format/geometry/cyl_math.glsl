// Cylindrical coordinates and hexahedron tolerances, one definition for C++ and GLSL.
//
// This file is valid GLSL (450) and valid C++: format/geometry/cyl_atan2.h includes it inside
// namespace cylacc::glsl after defining CYL_INLINE as `inline`, CYL_CONST as `inline constexpr`
// and float versions of abs, min, max and sqrt, so the bake computes exactly the arithmetic the
// shaders run (shaders/hex_predicate.glsl includes it as "format/geometry/cyl_math.glsl"). Keep it to the
// common subset: float scalars, functional casts, ?:, if, no vectors, no overloading.
#ifndef CYLACC_CYL_MATH_GLSL
#define CYLACC_CYL_MATH_GLSL

#ifndef CYL_INLINE
#define CYL_INLINE
#endif
#ifndef CYL_CONST
#define CYL_CONST const
#endif
// GLSL's `precise` on every intermediate the C++ rounds once per operation: a driver may not fuse
// them into multiply-adds (C++ compiled as ISO C++ does not contract). Empty in C++.
#ifndef CYL_PRECISE
#ifdef __cplusplus
#define CYL_PRECISE
#else
#define CYL_PRECISE precise
#endif
#endif

// float(π), float(π/2), float(2π): each rounds up, by at most 1.75e-7; the error bound below
// includes that, and cyl_atan2 never returns kCylTwoPiF itself.
CYL_CONST float kCylPiF = 3.14159265358979f;
CYL_CONST float kCylHalfPiF = 1.57079632679490f;
CYL_CONST float kCylTwoPiF = 6.28318530717959f;

// |cyl_atan2(y, x) − θ(x, y)| ≤ kCylAtan2MaxError, measured circularly, for all finite x, y
// with x² + y² > 0 and no denormal operands, where θ is the exact angle in [0, 2π). The
// polynomial alone is within 5.8e-9 of atan on [0, 1] (fitted by cylacc's Lawson iteration,
// minimax in absolute error, 9 odd terms); float evaluation adds ≲ 1.5e-7 on [0, π/4], the
// octant reflections (π/2 − a, π − a, 2π − a) add one rounding each of a value ≤ 2π
// (≤ 2.4e-7 each) plus the constants' own error, and a division of 2.5 ULP (the Vulkan
// bound) moves atan by ≤ 1.5e-7. Sum ≈ 8.5e-7; the bound is set with margin above that and
// tests/bounds checks it against a double reference.
CYL_CONST float kCylAtan2MaxError = 1.5e-6f;

// Relative and absolute error of cyl_radius against the exact radius of (x, y): three
// correctly rounded operations and a square root of at most 3 ULP (Vulkan inherits it from
// inversesqrt), 2^-20 is ten times that; 2^-62 covers x², y² flushed to zero below 2^-126.
CYL_CONST float kCylRadiusRelError = 9.5367431640625e-7f;  // 2^-20
CYL_CONST float kCylRadiusAbsError = 2.168404344971009e-19f;  // 2^-62

// Float point-in-hexahedron tolerances (format/geometry/hex_predicate.h explains the choice).
CYL_CONST float kHexTauF = 6.103515625e-5f;         // 2^-14, parametric
CYL_CONST float kHexConvergeF = 1.9073486328125e-6f;  // 2^-19, physical, relative to the cell's extent
CYL_CONST int kHexMaxIterationsF = 24;
CYL_CONST int kHexMaxHalvingsF = 4;
CYL_CONST float kHexStepCapF = 0.5f;
CYL_CONST float kHexClampMarginF = 0.5f;
CYL_CONST float kHexRejectMarginF = 6.0f * kHexTauF + 2.0f * kHexConvergeF;  // of the cell's extent
CYL_CONST float kHexPolishStepF = 0.25f * kHexTauF;
// Early "outside" (format/geometry/hex_predicate.h, exits A, B and C): Newton steps in a row
// that push a coordinate pinned on the clamp bound further out; the ratio of one step's length
// to the one before below which Newton counts as contracting; the iteration at which a point
// not yet decided is tested against the corners' hull.
CYL_CONST int kHexPinnedStepsF = 2;
CYL_CONST float kHexContractionF = 0.5f;
CYL_CONST int kHexHullIterationF = 6;
// Two-float positions (hi + lo, format/geometry/cell_mesh.h): the predicate runs in double with
// these tolerances, powers of two that float holds exactly (hex_predicate.h says why they are
// wider than the double oracle's). The other parameters are the float predicate's.
CYL_CONST float kHexTauTwoFloat = 9.5367431640625e-7f;          // 2^-20, parametric
CYL_CONST float kHexConvergeTwoFloat = 5.9604644775390625e-8f;  // 2^-24, relative to the cell's extent
CYL_CONST int kHexMaxIterationsTwoFloat = 32;

// How a predicate call ended (HexOutcome in hex_predicate.h; the shaders' HexLocation.outcome).
CYL_CONST int kHexOutcomeInside = 0;
CYL_CONST int kHexOutcomeOutsideBox = 1;        // outside the grown corner box, no iteration
CYL_CONST int kHexOutcomeOutsideConverged = 2;  // Newton converged outside [−τ, 1+τ]³
CYL_CONST int kHexOutcomeOutsideEarly = 3;      // Newton stopped early, outside for certain
CYL_CONST int kHexOutcomeNotConverged = 4;      // singular step or iteration limit: "not inside"

// atan on [0, 1]: t · P(t²).
CYL_INLINE float cyl_atan_unit(float t) {
    CYL_PRECISE float s = t * t;
    CYL_PRECISE float p = 0.0024567243563588964f;
    p = p * s - 0.01440135750543383f;
    p = p * s + 0.03978122390631768f;
    p = p * s - 0.0723485750754515f;
    p = p * s + 0.1049894621536727f;
    p = p * s - 0.14161229257840766f;
    p = p * s + 0.19985906780929244f;
    p = p * s - 0.3333259702963237f;
    p = p * s + 0.9999998863834926f;
    CYL_PRECISE float a = t * p;
    return a;
}

// θ = atan2(y, x) in [0, 2π) by octant reduction: t = min/max ∈ [0, 1], then reflections.
// atan2(0, 0) = 0. A result that rounds to 2π (y a hair below zero) is returned as 0, the
// same direction, so every θ is strictly below kCylTwoPiF.
CYL_INLINE float cyl_atan2(float y, float x) {
    float ax = abs(x);
    float ay = abs(y);
    float mx = max(ax, ay);
    float mn = min(ax, ay);
    CYL_PRECISE float t = mx > 0.0f ? mn / mx : 0.0f;
    CYL_PRECISE float a = cyl_atan_unit(t);
    if (ay > ax) a = kCylHalfPiF - a;
    if (x < 0.0f) a = kCylPiF - a;
    if (y < 0.0f) a = kCylTwoPiF - a;
    if (a >= kCylTwoPiF) a = 0.0f;
    return a;
}

CYL_INLINE float cyl_radius(float x, float y) {
    CYL_PRECISE float r2 = x * x + y * y;
    return sqrt(r2);
}

#endif  // CYLACC_CYL_MATH_GLSL
