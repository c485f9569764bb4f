// The body of shaders/hex_predicate.glsl, written once over the scalar type: hex_predicate.glsl
// includes it for float (HexPredicateTraits<float>) and, in a module compiled for two-float
// archives (CYLACC_TWO_FLOAT), again for double (TwoFloatPredicateTraits), so that both are the
// same text as format/geometry/hex_predicate.h and neither can drift from the other.
//
// Defined by the includer, undefined after:
//   HEX_T, HEX_V3          the scalar and vector type (float, vec3 / double, dvec3)
//   HEX_FN(name)           a function's name for this type (float: name; double: name_two_float)
//   HEX_LOCATION           the result struct (HexLocation / HexLocationTwoFloat)
//   HEX_TAU, HEX_CONVERGE, HEX_MAX_ITERATIONS, HEX_REJECT_MARGIN, HEX_POLISH_STEP
//                          the traits whose values differ (format/geometry/cyl_math.glsl); the
//                          others are the float predicate's, converted exactly
//   HEX_SINGULAR           the step length beyond which a step counts as singular, 1e30 in the type
// No include guard: included once per type.

// outcome: a kHexOutcome* of format/geometry/cyl_math.glsl (HexOutcome); uvw: the last iterate,
// beyond the face the point lies past on an outside verdict from Newton (hex_exit_face, format/geometry/cell_neighbours.h).
struct HEX_LOCATION {
    bool inside;
    bool converged;  // decided: any outcome but kHexOutcomeNotConverged
    int outcome;
    int iterations;
    HEX_V3 uvw;
};

HEX_T HEX_FN(hex_max_abs)(HEX_V3 a) { return max(abs(a.x), max(abs(a.y), abs(a.z))); }

// dot and cross of format/geometry/vec3.h: (a.x b.x + a.y b.y) + a.z b.z, and each component a
// difference of two products, rounded as the C++ rounds them.
HEX_T HEX_FN(hex_dot)(HEX_V3 a, HEX_V3 b) {
    precise HEX_T r = (a.x * b.x + a.y * b.y) + a.z * b.z;
    return r;
}
HEX_V3 HEX_FN(hex_cross)(HEX_V3 a, HEX_V3 b) {
    precise HEX_V3 r = HEX_V3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
    return r;
}

// The trilinear shape functions N_i(u, v, w), hex_detail::trilinear_weights.
HEX_T[8] HEX_FN(hex_trilinear_weights)(HEX_V3 uvw) {
    HEX_T u = uvw.x, v = uvw.y, w = uvw.z;
    precise HEX_T iu = HEX_T(1.0f) - u, iv = HEX_T(1.0f) - v, iw = HEX_T(1.0f) - w;
    precise HEX_T n[8] = HEX_T[8](iu * iv * iw, u * iv * iw, u * v * iw, iu * v * iw, iu * iv * w, u * iv * w, u * v * w,
                                  iu * v * w);
    return n;
}

// How far a lies outside the unit cube, on its worst coordinate (negative inside).
HEX_T HEX_FN(hex_cube_excess)(HEX_V3 a) {
    precise HEX_V3 centred = a - HEX_V3(0.5f);
    precise HEX_T excess = HEX_FN(hex_max_abs)(centred) - HEX_T(0.5f);
    return excess;
}

// Exit A's test: a coordinate on the clamp bound that the step pushes further out.
bool HEX_FN(hex_pushes_past_clamp)(HEX_V3 uvw, HEX_V3 step) {
    HEX_T lo = -HEX_T(kHexClampMarginF), hi = HEX_T(1.0f) + HEX_T(kHexClampMarginF);
    HEX_T zero = HEX_T(0.0f);
    return (uvw.x == lo && step.x < zero) || (uvw.x == hi && step.x > zero) || (uvw.y == lo && step.y < zero) ||
           (uvw.y == hi && step.y > zero) || (uvw.z == lo && step.z < zero) || (uvw.z == hi && step.z > zero);
}

// Exit C's test: d beyond a slab of the corners' hull, grown by margin (hex_detail::outside_corner_hull).
bool HEX_FN(hex_outside_corner_hull)(HEX_V3 q[8], HEX_V3 d, HEX_T margin) {
    precise HEX_V3 au = HEX_T(0.25f) * ((q[1] - q[0]) + (q[2] - q[3]) + (q[5] - q[4]) + (q[6] - q[7]));
    precise HEX_V3 av = HEX_T(0.25f) * ((q[3] - q[0]) + (q[2] - q[1]) + (q[7] - q[4]) + (q[6] - q[5]));
    precise HEX_V3 aw = HEX_T(0.25f) * ((q[4] - q[0]) + (q[5] - q[1]) + (q[6] - q[2]) + (q[7] - q[3]));
    HEX_V3 normals[3] = HEX_V3[3](HEX_FN(hex_cross)(av, aw), HEX_FN(hex_cross)(aw, au), HEX_FN(hex_cross)(au, av));
    for (int k = 0; k < 3; ++k) {
        HEX_V3 n = normals[k];
        HEX_T lo = HEX_T(0.0f);  // n · q[0], q[0] = 0
        HEX_T hi = HEX_T(0.0f);
        for (int i = 1; i < 8; ++i) {
            lo = min(lo, HEX_FN(hex_dot)(n, q[i]));
            hi = max(hi, HEX_FN(hex_dot)(n, q[i]));
        }
        precise HEX_T grow = margin * (abs(n.x) + abs(n.y) + abs(n.z));
        HEX_T t = HEX_FN(hex_dot)(n, d);
        precise HEX_T hi_grown = hi + grow;
        precise HEX_T lo_grown = lo - grow;
        if (t > hi_grown || t < lo_grown) return true;
    }
    return false;
}

// The Newton step J⁻¹·res at uvw, by Cramer's rule (q: corners relative to corner 0).
// hex_detail::trilinear_derivatives on corner positions: the Jacobian's columns at uvw.
void HEX_FN(hex_jacobian)(HEX_V3 q[8], HEX_V3 uvw, out HEX_V3 ju, out HEX_V3 jv, out HEX_V3 jw) {
    HEX_T u = uvw.x, v = uvw.y, w = uvw.z;
    precise HEX_T iu = HEX_T(1.0f) - u, iv = HEX_T(1.0f) - v, iw = HEX_T(1.0f) - w;
    precise HEX_V3 a = (iv * iw) * (q[1] - q[0]) + (v * iw) * (q[2] - q[3]) + (iv * w) * (q[5] - q[4]) + (v * w) * (q[6] - q[7]);
    precise HEX_V3 b = (iu * iw) * (q[3] - q[0]) + (u * iw) * (q[2] - q[1]) + (iu * w) * (q[7] - q[4]) + (u * w) * (q[6] - q[5]);
    precise HEX_V3 c = (iu * iv) * (q[4] - q[0]) + (u * iv) * (q[5] - q[1]) + (u * v) * (q[6] - q[2]) + (iu * v) * (q[7] - q[3]);
    ju = a;
    jv = b;
    jw = c;
}

HEX_V3 HEX_FN(hex_newton_step)(HEX_V3 q[8], HEX_V3 uvw, HEX_V3 res) {
    HEX_V3 ju, jv, jw;
    HEX_FN(hex_jacobian)(q, uvw, ju, jv, jw);
    HEX_V3 c_vw = HEX_FN(hex_cross)(jv, jw);
    HEX_T det = HEX_FN(hex_dot)(ju, c_vw);
    precise HEX_T inv = HEX_T(1.0f) / det;
    precise HEX_V3 step = HEX_V3(HEX_FN(hex_dot)(res, c_vw) * inv, HEX_FN(hex_dot)(ju, HEX_FN(hex_cross)(res, jw)) * inv,
                                 HEX_FN(hex_dot)(ju, HEX_FN(hex_cross)(jv, res)) * inv);
    return step;
}

HEX_LOCATION HEX_FN(hex_decide)(HEX_V3 at, int it) {
    bool inside = all(greaterThanEqual(at, HEX_V3(-HEX_TAU))) && all(lessThanEqual(at, HEX_V3(HEX_T(1.0f) + HEX_TAU)));
    return HEX_LOCATION(inside, true, inside ? kHexOutcomeInside : kHexOutcomeOutsideConverged, it, at);
}

// hex_detail::direction_estimate: ½ + J(½)⁻¹ (p − X(½)) from the corners' mean and mean edges, the
// walk's stride and face choice.
HEX_V3 HEX_FN(hex_direction_estimate)(HEX_V3 c[8], HEX_V3 p) {
    precise HEX_V3 q[8];
    for (int i = 0; i < 8; ++i) q[i] = c[i] - c[0];
    precise HEX_V3 x = HEX_T(0.125f) * (q[1] + q[2] + q[3] + q[4] + q[5] + q[6] + q[7]);
    precise HEX_V3 eu = q[1] + (q[2] - q[3]) + (q[5] - q[4]) + (q[6] - q[7]);
    precise HEX_V3 ev = q[3] + (q[2] - q[1]) + (q[7] - q[4]) + (q[6] - q[5]);
    precise HEX_V3 ew = q[4] + (q[5] - q[1]) + (q[6] - q[2]) + (q[7] - q[3]);
    precise HEX_V3 res = (p - c[0]) - x;
    HEX_V3 c_vw = HEX_FN(hex_cross)(ev, ew);
    precise HEX_T scale = HEX_T(4.0f) / HEX_FN(hex_dot)(eu, c_vw);
    precise HEX_V3 estimate = HEX_V3(0.5f) + scale * HEX_V3(HEX_FN(hex_dot)(res, c_vw), HEX_FN(hex_dot)(eu, HEX_FN(hex_cross)(res, ew)),
                                                           HEX_FN(hex_dot)(eu, HEX_FN(hex_cross)(ev, res)));
    return estimate;
}

// locate_in_hex of hex_predicate.h in HexMode::kBoxReject (box_reject) or kNewtonOnly, and with
// estimate_direction (only with box_reject) kWalk; the C++ side's kFullIterations, a yardstick for
// the early exits, has no GLSL counterpart.
HEX_LOCATION HEX_FN(hex_locate)(HEX_V3 c[8], HEX_V3 p, bool box_reject, bool estimate_direction) {
    HEX_LOCATION loc = HEX_LOCATION(false, false, kHexOutcomeNotConverged, 0, HEX_V3(0.0f));

    // 1. Quick reject against the grown corner box.
    HEX_V3 lo = c[0];
    HEX_V3 hi = c[0];
    for (int i = 1; i < 8; ++i) {
        lo = min(lo, c[i]);
        hi = max(hi, c[i]);
    }
    precise HEX_V3 extent = hi - lo;
    HEX_T size = max(extent.x, max(extent.y, extent.z));
    precise HEX_T margin = HEX_REJECT_MARGIN * size;
    precise HEX_V3 lo_grown = lo - HEX_V3(margin);
    precise HEX_V3 hi_grown = hi + HEX_V3(margin);
    if (box_reject && !(all(greaterThanEqual(p, lo_grown)) && all(lessThanEqual(p, hi_grown)))) {
        loc.converged = true;
        loc.outcome = kHexOutcomeOutsideBox;
        if (estimate_direction) loc.uvw = HEX_FN(hex_direction_estimate)(c, p);
        return loc;
    }

    // 2. Relative coordinates.
    precise HEX_V3 q[8];
    for (int i = 0; i < 8; ++i) q[i] = c[i] - c[0];
    precise HEX_V3 d = p - c[0];
    precise HEX_T threshold = HEX_CONVERGE * size;

    // 3. Damped Newton from the centre.
    precise HEX_V3 uvw = HEX_V3(0.5f);
    HEX_V3 base_uvw = uvw;
    precise HEX_V3 step = HEX_V3(0.0f);
    HEX_V3 converged_uvw = HEX_V3(0.0f);
    HEX_T base_norm = HEX_T(-1.0f);  // squared residual at base_uvw; negative before the first step
    HEX_T last_len = HEX_T(-1.0f);   // ‖δ‖∞ of the last full Newton step; negative before the first
    int halvings = 0;
    int pinned = 0;
    bool polished = false;
    HEX_V3 clamp_lo = HEX_V3(-HEX_T(kHexClampMarginF));
    HEX_V3 clamp_hi = HEX_V3(HEX_T(1.0f) + HEX_T(kHexClampMarginF));
    for (int it = 0; it <= HEX_MAX_ITERATIONS; ++it) {
        // Exit C: not decided yet, and outside the corners' hull.
        if (it == kHexHullIterationF && HEX_FN(hex_outside_corner_hull)(q, d, margin))
            return HEX_LOCATION(false, true, kHexOutcomeOutsideEarly, loc.iterations, uvw);
        HEX_T n[8] = HEX_FN(hex_trilinear_weights)(uvw);
        precise HEX_V3 x = HEX_V3(0.0f);
        for (int i = 0; i < 8; ++i) x += n[i] * q[i];
        precise HEX_V3 res = d - x;
        bool small = HEX_FN(hex_max_abs)(res) <= threshold;
        // After the polishing step: its iterate if its residual still passes, else the one before.
        if (polished || (small && it == HEX_MAX_ITERATIONS)) return HEX_FN(hex_decide)(small ? uvw : converged_uvw, it);
        if (it == HEX_MAX_ITERATIONS) break;
        loc.iterations = it + 1;

        // Converged by the residual; in a thin cell one more step removes the error ε·S/t of u.
        if (small) {
            HEX_V3 polish = HEX_FN(hex_newton_step)(q, uvw, res);
            if (!(HEX_FN(hex_max_abs)(polish) > HEX_POLISH_STEP)) return HEX_FN(hex_decide)(uvw, it);
            polished = true;
            converged_uvw = uvw;
            uvw = clamp(uvw + polish, clamp_lo, clamp_hi);
            continue;
        }

        // Backtracking: a step that did not reduce the residual is halved instead of taken.
        HEX_T norm = HEX_FN(hex_dot)(res, res);
        if (base_norm >= HEX_T(0.0f) && !(norm < base_norm) && halvings < kHexMaxHalvingsF) {
            ++halvings;
            step = HEX_T(0.5f) * step;
            uvw = clamp(base_uvw + step, clamp_lo, clamp_hi);
            continue;
        }
        halvings = 0;
        base_norm = norm;
        base_uvw = uvw;

        step = HEX_FN(hex_newton_step)(q, uvw, res);
        HEX_T len = HEX_FN(hex_max_abs)(step);
        if (!(len <= HEX_SINGULAR)) {  // singular Jacobian or a non-finite value
            loc.uvw = uvw;
            return loc;
        }
        if (len > HEX_T(kHexStepCapF)) step = (HEX_T(kHexStepCapF) / len) * step;
        precise HEX_V3 next = clamp(uvw + step, clamp_lo, clamp_hi);
        // Early exits (hex_predicate.h says why each is safe). A: pinned on the clamp bound.
        pinned = HEX_FN(hex_pushes_past_clamp)(uvw, step) ? pinned + 1 : 0;
        if (pinned >= kHexPinnedStepsF) return HEX_LOCATION(false, true, kHexOutcomeOutsideEarly, loc.iterations, uvw);
        // B: contracting, and outside the cube by more than the remaining steps can cover.
        precise HEX_T contracted = HEX_T(kHexContractionF) * last_len;
        precise HEX_T reach = HEX_T(2.0f) * len + HEX_TAU;
        if (len <= contracted && HEX_FN(hex_cube_excess)(next) > reach)
            return HEX_LOCATION(false, true, kHexOutcomeOutsideEarly, loc.iterations, next);
        last_len = len;
        uvw = next;
    }
    // 5. No convergence: reported, never silent.
    loc.uvw = uvw;
    return loc;
}

#undef HEX_T
#undef HEX_V3
#undef HEX_FN
#undef HEX_LOCATION
#undef HEX_TAU
#undef HEX_CONVERGE
#undef HEX_MAX_ITERATIONS
#undef HEX_REJECT_MARGIN
#undef HEX_POLISH_STEP
#undef HEX_SINGULAR
