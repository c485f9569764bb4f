// Point in hexahedron, float: the GLSL transcription of format/geometry/hex_predicate.h, step
// for step (quick reject, relative coordinates, damped Newton from the centre with the nodal
// residual, Cramer solve, step capped at kHexStepCapF, iterate clamped to [−½, 1½]³,
// backtracking by halving, one polishing step after convergence when it would move the iterate
// by more than kHexPolishStepF, the early "outside" exits A, B and C). Tolerances come from
// format/geometry/cyl_math.glsl, the single definition the C++ side also compiles. Keep the two
// in lockstep: the stored bounds (format/geometry/error_model.h) are only valid for exactly this
// arithmetic, and the GPU tests compare verdicts, (u, v, w) and counters bit for bit.
//
// Every intermediate is `precise` and every dot and cross product is spelled out in the C++
// order (hex_dot, hex_cross), so that no driver fuses a multiply and an add where the C++ rounds
// twice: C++ compiled as ISO C++ does not contract, and a GPU that fuses (most do, lavapipe
// does not) would otherwise give other bits than the CPU the bounds were proven for.
#ifndef CYLACC_HEX_PREDICATE_GLSL
#define CYLACC_HEX_PREDICATE_GLSL

#include "format/geometry/cyl_math.glsl"

// outcome: a kHexOutcome* of format/geometry/cyl_math.glsl (HexOutcome); uvw: the last iterate,
// beyond the face the point lies past on an outside verdict from Newton (hex_exit_face, format/geometry/cell_neighbours.h).
struct HexLocation {
    bool inside;
    bool converged;  // decided: any outcome but kHexOutcomeNotConverged
    int outcome;
    int iterations;
    vec3 uvw;
};

float hex_max_abs(vec3 a) { return max(abs(a.x), max(abs(a.y), abs(a.z))); }

// dot and cross of format/geometry/vec3.h: (a.x b.x + a.y b.y) + a.z b.z, and each component a
// difference of two products, rounded as the C++ rounds them.
float hex_dot(vec3 a, vec3 b) {
    precise float r = (a.x * b.x + a.y * b.y) + a.z * b.z;
    return r;
}
vec3 hex_cross(vec3 a, vec3 b) {
    precise vec3 r = vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
    return r;
}

// The trilinear shape functions N_i(u, v, w), hex_detail::trilinear_weights.
float[8] hex_trilinear_weights(vec3 uvw) {
    float u = uvw.x, v = uvw.y, w = uvw.z;
    precise float iu = 1.0f - u, iv = 1.0f - v, iw = 1.0f - w;
    precise float n[8] = float[8](iu * iv * iw, u * iv * iw, u * v * iw, iu * v * iw, iu * iv * w, u * iv * w, u * v * w,
                                  iu * v * w);
    return n;
}

// How far a lies outside the unit cube, on its worst coordinate (negative inside).
float hex_cube_excess(vec3 a) {
    precise vec3 centred = a - vec3(0.5f);
    precise float excess = hex_max_abs(centred) - 0.5f;
    return excess;
}

// Exit A's test: a coordinate on the clamp bound that the step pushes further out.
bool hex_pushes_past_clamp(vec3 uvw, vec3 step) {
    float lo = -kHexClampMarginF, hi = 1.0f + kHexClampMarginF;
    return (uvw.x == lo && step.x < 0.0f) || (uvw.x == hi && step.x > 0.0f) || (uvw.y == lo && step.y < 0.0f) ||
           (uvw.y == hi && step.y > 0.0f) || (uvw.z == lo && step.z < 0.0f) || (uvw.z == hi && step.z > 0.0f);
}

// Exit C's test: d beyond a slab of the corners' hull, grown by margin (hex_detail::outside_corner_hull).
bool hex_outside_corner_hull(vec3 q[8], vec3 d, float margin) {
    precise vec3 au = 0.25f * ((q[1] - q[0]) + (q[2] - q[3]) + (q[5] - q[4]) + (q[6] - q[7]));
    precise vec3 av = 0.25f * ((q[3] - q[0]) + (q[2] - q[1]) + (q[7] - q[4]) + (q[6] - q[5]));
    precise vec3 aw = 0.25f * ((q[4] - q[0]) + (q[5] - q[1]) + (q[6] - q[2]) + (q[7] - q[3]));
    vec3 normals[3] = vec3[3](hex_cross(av, aw), hex_cross(aw, au), hex_cross(au, av));
    for (int k = 0; k < 3; ++k) {
        vec3 n = normals[k];
        float lo = 0.0f;  // n · q[0], q[0] = 0
        float hi = 0.0f;
        for (int i = 1; i < 8; ++i) {
            lo = min(lo, hex_dot(n, q[i]));
            hi = max(hi, hex_dot(n, q[i]));
        }
        precise float grow = margin * (abs(n.x) + abs(n.y) + abs(n.z));
        float t = hex_dot(n, d);
        precise float hi_grown = hi + grow;
        precise float lo_grown = lo - grow;
        if (t > hi_grown || t < lo_grown) return true;
    }
    return false;
}

// The Newton step J⁻¹·res at uvw, by Cramer's rule (q: corners relative to corner 0).
// hex_detail::trilinear_derivatives on corner positions: the Jacobian's columns at uvw.
void hex_jacobian(vec3 q[8], vec3 uvw, out vec3 ju, out vec3 jv, out vec3 jw) {
    float u = uvw.x, v = uvw.y, w = uvw.z;
    precise float iu = 1.0f - u, iv = 1.0f - v, iw = 1.0f - w;
    precise vec3 a = (iv * iw) * (q[1] - q[0]) + (v * iw) * (q[2] - q[3]) + (iv * w) * (q[5] - q[4]) + (v * w) * (q[6] - q[7]);
    precise vec3 b = (iu * iw) * (q[3] - q[0]) + (u * iw) * (q[2] - q[1]) + (iu * w) * (q[7] - q[4]) + (u * w) * (q[6] - q[5]);
    precise vec3 c = (iu * iv) * (q[4] - q[0]) + (u * iv) * (q[5] - q[1]) + (u * v) * (q[6] - q[2]) + (iu * v) * (q[7] - q[3]);
    ju = a;
    jv = b;
    jw = c;
}

vec3 hex_newton_step(vec3 q[8], vec3 uvw, vec3 res) {
    vec3 ju, jv, jw;
    hex_jacobian(q, uvw, ju, jv, jw);
    vec3 c_vw = hex_cross(jv, jw);
    float det = hex_dot(ju, c_vw);
    precise float inv = 1.0f / det;
    precise vec3 step = vec3(hex_dot(res, c_vw) * inv, hex_dot(ju, hex_cross(res, jw)) * inv,
                             hex_dot(ju, hex_cross(jv, res)) * inv);
    return step;
}

HexLocation hex_decide(vec3 at, int it) {
    bool inside = all(greaterThanEqual(at, vec3(-kHexTauF))) && all(lessThanEqual(at, vec3(1.0f + kHexTauF)));
    return HexLocation(inside, true, inside ? kHexOutcomeInside : kHexOutcomeOutsideConverged, it, at);
}

// locate_in_hex of hex_predicate.h in HexMode::kBoxReject (box_reject) or kNewtonOnly; the C++
// side's kFullIterations, a yardstick for the early exits, has no GLSL counterpart.
// hex_detail::direction_estimate: ½ + J(½)⁻¹ (p − X(½)) from the corners' mean and mean edges, the
// walk's stride and face choice.
vec3 hex_direction_estimate(vec3 c[8], vec3 p) {
    precise vec3 q[8];
    for (int i = 0; i < 8; ++i) q[i] = c[i] - c[0];
    precise vec3 x = 0.125f * (q[1] + q[2] + q[3] + q[4] + q[5] + q[6] + q[7]);
    precise vec3 eu = q[1] + (q[2] - q[3]) + (q[5] - q[4]) + (q[6] - q[7]);
    precise vec3 ev = q[3] + (q[2] - q[1]) + (q[7] - q[4]) + (q[6] - q[5]);
    precise vec3 ew = q[4] + (q[5] - q[1]) + (q[6] - q[2]) + (q[7] - q[3]);
    precise vec3 res = (p - c[0]) - x;
    vec3 c_vw = hex_cross(ev, ew);
    precise float scale = 4.0f / hex_dot(eu, c_vw);
    precise vec3 estimate =
        vec3(0.5f) + scale * vec3(hex_dot(res, c_vw), hex_dot(eu, hex_cross(res, ew)), hex_dot(eu, hex_cross(ev, res)));
    return estimate;
}

// estimate_direction: HexMode::kWalk (only with box_reject).
HexLocation hex_locate(vec3 c[8], vec3 p, bool box_reject, bool estimate_direction) {
    HexLocation loc = HexLocation(false, false, kHexOutcomeNotConverged, 0, vec3(0.0f));

    // 1. Quick reject against the grown corner box.
    vec3 lo = c[0];
    vec3 hi = c[0];
    for (int i = 1; i < 8; ++i) {
        lo = min(lo, c[i]);
        hi = max(hi, c[i]);
    }
    precise vec3 extent = hi - lo;
    float size = max(extent.x, max(extent.y, extent.z));
    precise float margin = kHexRejectMarginF * size;
    precise vec3 lo_grown = lo - vec3(margin);
    precise vec3 hi_grown = hi + vec3(margin);
    if (box_reject && !(all(greaterThanEqual(p, lo_grown)) && all(lessThanEqual(p, hi_grown)))) {
        loc.converged = true;
        loc.outcome = kHexOutcomeOutsideBox;
        if (estimate_direction) loc.uvw = hex_direction_estimate(c, p);
        return loc;
    }

    // 2. Relative coordinates.
    precise vec3 q[8];
    for (int i = 0; i < 8; ++i) q[i] = c[i] - c[0];
    precise vec3 d = p - c[0];
    precise float threshold = kHexConvergeF * size;

    // 3. Damped Newton from the centre.
    precise vec3 uvw = vec3(0.5f);
    vec3 base_uvw = uvw;
    precise vec3 step = vec3(0.0f);
    vec3 converged_uvw = vec3(0.0f);
    float base_norm = -1.0f;  // squared residual at base_uvw; negative before the first step
    float last_len = -1.0f;   // ‖δ‖∞ of the last full Newton step; negative before the first
    int halvings = 0;
    int pinned = 0;
    bool polished = false;
    for (int it = 0; it <= kHexMaxIterationsF; ++it) {
        // Exit C: not decided yet, and outside the corners' hull.
        if (it == kHexHullIterationF && hex_outside_corner_hull(q, d, margin))
            return HexLocation(false, true, kHexOutcomeOutsideEarly, loc.iterations, uvw);
        float n[8] = hex_trilinear_weights(uvw);
        precise vec3 x = vec3(0.0f);
        for (int i = 0; i < 8; ++i) x += n[i] * q[i];
        precise vec3 res = d - x;
        bool small = hex_max_abs(res) <= threshold;
        // After the polishing step: its iterate if its residual still passes, else the one before.
        if (polished || (small && it == kHexMaxIterationsF)) return hex_decide(small ? uvw : converged_uvw, it);
        if (it == kHexMaxIterationsF) break;
        loc.iterations = it + 1;

        // Converged by the residual; in a thin cell one more step removes the error ε·S/t of u.
        if (small) {
            vec3 polish = hex_newton_step(q, uvw, res);
            if (!(hex_max_abs(polish) > kHexPolishStepF)) return hex_decide(uvw, it);
            polished = true;
            converged_uvw = uvw;
            uvw = clamp(uvw + polish, vec3(-kHexClampMarginF), vec3(1.0f + kHexClampMarginF));
            continue;
        }

        // Backtracking: a step that did not reduce the residual is halved instead of taken.
        float norm = hex_dot(res, res);
        if (base_norm >= 0.0f && !(norm < base_norm) && halvings < kHexMaxHalvingsF) {
            ++halvings;
            step = 0.5f * step;
            uvw = clamp(base_uvw + step, vec3(-kHexClampMarginF), vec3(1.0f + kHexClampMarginF));
            continue;
        }
        halvings = 0;
        base_norm = norm;
        base_uvw = uvw;

        step = hex_newton_step(q, uvw, res);
        float len = hex_max_abs(step);
        if (!(len <= 1e30f)) {  // singular Jacobian or a non-finite value
            loc.uvw = uvw;
            return loc;
        }
        if (len > kHexStepCapF) step = (kHexStepCapF / len) * step;
        precise vec3 next = clamp(uvw + step, vec3(-kHexClampMarginF), vec3(1.0f + kHexClampMarginF));
        // Early exits (hex_predicate.h says why each is safe). A: pinned on the clamp bound.
        pinned = hex_pushes_past_clamp(uvw, step) ? pinned + 1 : 0;
        if (pinned >= kHexPinnedStepsF) return HexLocation(false, true, kHexOutcomeOutsideEarly, loc.iterations, uvw);
        // B: contracting, and outside the cube by more than the remaining steps can cover.
        precise float contracted = kHexContractionF * last_len;
        precise float reach = 2.0f * len + kHexTauF;
        if (len <= contracted && hex_cube_excess(next) > reach)
            return HexLocation(false, true, kHexOutcomeOutsideEarly, loc.iterations, next);
        last_len = len;
        uvw = next;
    }
    // 5. No convergence: reported, never silent.
    loc.uvw = uvw;
    return loc;
}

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
