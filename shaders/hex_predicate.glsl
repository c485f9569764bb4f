// Point in hexahedron: the GLSL transcription of format/geometry/hex_predicate.h, step for step,
// in float and, in a module compiled with CYLACC_TWO_FLOAT, in double with the two-float traits
// (one text, shaders/hex_predicate_body.glsl, included once per type): quick reject, relative
// coordinates, damped Newton from the centre with the nodal residual, Cramer solve, step capped
// at kHexStepCapF, iterate clamped to [−½, 1½]³, backtracking by halving, one polishing step
// after convergence when it would move the iterate by more than the polishing step, the early
// "outside" exits A, B and C. Tolerances come from format/geometry/cyl_math.glsl, the single
// definition the C++ side also compiles. Keep the two in lockstep: the stored bounds
// (format/geometry/error_model.h) are only valid for exactly this arithmetic, and the GPU tests
// compare verdicts, (u, v, w) and counters bit for bit.
//
// Every intermediate is `precise` and every dot and cross product is spelled out in the C++
// order (hex_dot, hex_cross), so that no driver fuses a multiply and an add where the C++ rounds
// twice: C++ compiled as ISO C++ does not contract, and a GPU that fuses (most do, lavapipe
// does not) would otherwise give other bits than the CPU the bounds were proven for.
#ifndef CYLACC_HEX_PREDICATE_GLSL
#define CYLACC_HEX_PREDICATE_GLSL

#include "format/geometry/cyl_math.glsl"

// The predicate in float: HexPredicateTraits<float>.
#define HEX_T float
#define HEX_V3 vec3
#define HEX_FN(name) name
#define HEX_LOCATION HexLocation
#define HEX_TAU kHexTauF
#define HEX_CONVERGE kHexConvergeF
#define HEX_MAX_ITERATIONS kHexMaxIterationsF
#define HEX_REJECT_MARGIN kHexRejectMarginF
#define HEX_POLISH_STEP kHexPolishStepF
#define HEX_SINGULAR 1e30f
#include "shaders/hex_predicate_body.glsl"

#ifdef CYLACC_TWO_FLOAT
// The predicate of two-float positions: double, TwoFloatPredicateTraits (the float constants of
// format/geometry/cyl_math.glsl are powers of two, so they convert exactly; the reject margin and
// the polishing step are derived in double, as the C++ traits derive them). Only a module compiled
// with CYLACC_TWO_FLOAT holds it: double needs the Float64 capability, which a device without
// shaderFloat64 cannot run, so the float module stays free of it.
const double kHexTauTwoFloatD = double(kHexTauTwoFloat);
const double kHexConvergeTwoFloatD = double(kHexConvergeTwoFloat);
const double kHexRejectMarginTwoFloat = double(6.0f) * kHexTauTwoFloatD + double(2.0f) * kHexConvergeTwoFloatD;
const double kHexPolishStepTwoFloat = kHexTauTwoFloatD / double(4.0f);
#define HEX_T double
#define HEX_V3 dvec3
#define HEX_FN(name) name##_two_float
#define HEX_LOCATION HexLocationTwoFloat
#define HEX_TAU kHexTauTwoFloatD
#define HEX_CONVERGE kHexConvergeTwoFloatD
#define HEX_MAX_ITERATIONS kHexMaxIterationsTwoFloat
#define HEX_REJECT_MARGIN kHexRejectMarginTwoFloat
#define HEX_POLISH_STEP kHexPolishStepTwoFloat
#define HEX_SINGULAR 1e30lf
#include "shaders/hex_predicate_body.glsl"

// locate_in_hex<double, TwoFloatPredicateTraits> in HexMode::kBoxReject, and in kWalk.
HexLocationTwoFloat locate_in_hex_two_float(dvec3 c[8], dvec3 p) { return hex_locate_two_float(c, p, true, false); }
HexLocationTwoFloat locate_in_hex_walk_two_float(dvec3 c[8], dvec3 p) { return hex_locate_two_float(c, p, true, true); }

// narrowed of format/geometry/locate.h: the verdict as the float predicate's callers take it.
HexLocation hex_narrowed(HexLocationTwoFloat d) {
    return HexLocation(d.inside, d.converged, d.outcome, d.iterations, vec3(d.uvw));
}
#endif

HexLocation locate_in_hex(vec3 c[8], vec3 p) { return hex_locate(c, p, true, false); }

// No box reject: every outside verdict comes from Newton, so uvw names the face to walk across.
HexLocation locate_in_hex_newton_only(vec3 c[8], vec3 p) { return hex_locate(c, p, false, false); }

// HexMode::kWalk: the box reject, and there uvw from hex_direction_estimate.
HexLocation locate_in_hex_walk(vec3 c[8], vec3 p) { return hex_locate(c, p, true, true); }

float interpolate_trilinear(float values[8], vec3 uvw) {
    float n[8] = hex_trilinear_weights(uvw);
    precise float value = n[0] * values[0] + n[1] * values[1] + n[2] * values[2] + n[3] * values[3] +
                          n[4] * values[4] + n[5] * values[5] + n[6] * values[6] + n[7] * values[7];
    return value;
}

// trilinear_gradient of hex_predicate.h: ∇f = J⁻ᵀ ∂f/∂(u, v, w); zero for a singular Jacobian.
vec3 hex_trilinear_gradient(vec3 c[8], float f[8], vec3 uvw) {
    vec3 ju, jv, jw;
    hex_jacobian(c, uvw, ju, jv, jw);
    float u = uvw.x, v = uvw.y, w = uvw.z;
    precise float iu = 1.0f - u, iv = 1.0f - v, iw = 1.0f - w;
    precise float fu = (iv * iw) * (f[1] - f[0]) + (v * iw) * (f[2] - f[3]) + (iv * w) * (f[5] - f[4]) + (v * w) * (f[6] - f[7]);
    precise float fv = (iu * iw) * (f[3] - f[0]) + (u * iw) * (f[2] - f[1]) + (iu * w) * (f[7] - f[4]) + (u * w) * (f[6] - f[5]);
    precise float fw = (iu * iv) * (f[4] - f[0]) + (u * iv) * (f[5] - f[1]) + (u * v) * (f[6] - f[2]) + (iu * v) * (f[7] - f[3]);
    vec3 c_vw = hex_cross(jv, jw);
    float det = hex_dot(ju, c_vw);
    if (!(abs(det) > 0.0f)) return vec3(0.0f);
    precise float inv = 1.0f / det;
    precise vec3 gradient = (fu * inv) * c_vw + (fv * inv) * hex_cross(jw, ju) + (fw * inv) * hex_cross(ju, jv);
    return gradient;
}

#endif  // CYLACC_HEX_PREDICATE_GLSL
