#pragma once
// Point in hexahedron: invert the trilinear map X(u,v,w) of a cell by damped Newton and accept
// iff the iteration converged and (u,v,w) ∈ [−τ, 1+τ]³ (docs/DESIGN.md §1.2). Header-only and
// templated so that T = float is the arithmetic of shaders/hex_predicate.glsl, line for line,
// and T = double is the CPU reference. No recursion, no allocation, bounded loops.
//
// The algorithm, in the order both versions run it:
//   1. Quick reject: p outside the corners' AABB grown by kRejectMargin · S, where S is the
//      AABB's largest extent. Every point within τ (parametric) of the cell lies inside it.
//   2. Work relative to corner 0 (q_i = c_i − c_0, d = p − c_0) so that a cell far from the
//      origin keeps its relative precision.
//   3. From (½,½,½): evaluate X by the nodal form Σ N_i q_i (the accurate form: its rounding
//      error is ≲ 12 ULP of S, which format/geometry/error_model.h relies on), stop when
//      ‖d − X‖∞ ≤ kConverge · S, else solve J δ = d − X by Cramer's rule, cap ‖δ‖∞ at
//      kStepCap = ½ (a trust region of half a cell), step, clamp to [−½, 1½]³ (beyond that
//      the trilinear extension folds over and Newton finds spurious roots or stalls: the 190°
//      C-shaped corpus cells did, with a cap of 1 and a clamp of [−1, 2]³). Damping: when a step did not
//      reduce ‖d − X‖₂, it is halved from the previous iterate instead (at most kMaxHalvings
//      times in a row; each halving counts as an iteration). Strongly curved cells (the
//      C-shaped corpus cells) need this; plain Newton cycles there.
//      Polishing: once the residual passes, the Newton step there is computed; if it would move
//      the iterate by more than kPolishStep = τ/4, it is taken (one iteration) and the verdict
//      is that iterate's if its residual still passes, else the previous one's. The residual
//      test bounds the error of u only by ε·S/t (t the cell's thickness in u): ≈ 2.5e-4 in the
//      boundary-layer cells of the inlet (S/t ≈ 90–150), four times τ, so points inside by 2τ
//      were rejected; the polished iterate is within the float floor (≈ 1e-6 there) instead.
//      The verdict is always taken at an iterate whose residual passed, so error_model.h holds.
//   4. Early "outside" (not in HexMode::kFullIterations). A point outside the cell but inside
//      its grown box has its preimage beyond the clamp box, or none: Newton then runs to the
//      limit (11–22% of the calls a point-location workload makes on the pump did). Three exits
//      end such calls with kOutsideEarly:
//      A. Pinned: kPinnedSteps = 2 full Newton steps in a row each push a coordinate that sits
//         on the clamp bound further out. The linearisation at two different iterates puts the
//         preimage beyond a face by more than the clamp's ½; the returned uvw (on the bound)
//         names that face. One step was not enough on the C-shaped cells.
//      B. Contracting: a full step δ at most kContraction = ½ as long (∞-norm) as the full step
//         before it leads to an iterate outside the unit cube by more than 2‖δ‖∞ + τ. While
//         Newton contracts by ½ or better, the steps still to come sum to at most ‖δ‖∞, so the
//         limit, and the iterate the residual test would take, lies outside [−τ, 1+τ]³ with
//         room to spare; uvw is that iterate.
//      C. Outside the corner hull: once, at iteration kHullIteration = 6 (later than valid cells
//         converge), d is tested against the 6 slabs of the corners' convex hull normal to the
//         cell's mean face directions, grown by the box reject's margin. The cell lies in its
//         corners' hull (its points are convex combinations of them), and a point the residual
//         test accepts at ψ ∈ [−τ, 1+τ]³ lies within (5.2τ + √3(ε + 32u))·S of it
//         (error_model.h, steps 1 and 2): under kRejectMargin·S = (6τ + 2ε)·S, with room for
//         the rounding of the slabs' dot products (≈ 6u of their size). uvw is where Newton
//         stood, a direction rather than a certain face.
//      C is a bound; A and B rest on how Newton behaves. None of them can accept: acceptance
//      comes only from the residual test, at the very iterate the iteration without exits
//      reaches, so the stored bounds stand; an exit could only reject what the full iteration
//      would accept, and tests/bounds (hex_early_exit_test) finds no such call on the corpus
//      and the pump, nor a changed (u, v, w). A walk to a neighbour reads the exit face from
//      uvw (hex_exit_face, format/geometry/cell_neighbours.h); kNewtonOnly skips step 1 so that every outside verdict carries it.
//   5. A singular or non-finite step, or kMaxIterations steps without convergence, returns
//      kNotConverged: "not inside", and the caller can count it. With the exits it is rare:
//      collapsed cells, and points inside the corner hull that Newton cannot settle.
//
// Tolerances. τ must exceed the parametric error with which the arithmetic locates a point on
// a shared face, or the point would fall into a crack between neighbours; ε (kConverge) must
// sit above the residual floor of the evaluation, or good points would not converge; and both
// widen the bounds (error_model.h pads by ≈ τ·(L_u+L_v+L_w) + √3·ε·S), so neither is larger
// than it needs to be.
//   float:  the residual floor is ≈ 12·2^-24 ≈ 7e-7 of S, so ε = 2^-19 ≈ 1.9e-6 (2.7× above).
//           A converged u is then off by ≤ ε·S/|∂X/∂u| plus the rounding of the solve, ≈ 1e-5
//           for cells of aspect ratio up to ~5 (beyond, the polishing step takes over);
//           τ = 2^-14 ≈ 6.1e-5 leaves a factor 6 and costs bounds of ≈ 2e-4 of the cell size.
//           The rounding floor itself grows as 12u·S/t: ≲ 1e-4 at aspect 150.
//   double: the same reasoning at 2^-53: ε = 2^-40 ≈ 9e-13, τ = 2^-30 ≈ 9.3e-10.
//   two-float: cells with two-float positions (format/geometry/cell_mesh.h) run the algorithm
//           in double on corners and point taken as hi + lo, with TwoFloatPredicateTraits. They
//           are there for wall cells, 10⁻⁹ m thick beside extents of 10⁻³–10⁻² m: aspect ratios
//           S/t up to ~10⁷, where float's floor 12u·S/t exceeds 1 and even the double oracle's
//           τ = 2^-30 is below the double floor (≈ 1e-8 at S/t = 2^23). τ = 2^-20 ≈ 9.5e-7
//           leaves a factor 85 there and costs bounds of ≈ 3e-6 of the cell size. ε = 2^-24, far
//           above the floor (≈ 1e-15 of S) and a tenth of τ's share of the bounds: a thin cell's
//           u is then settled by the polishing step (one Newton step on a map that is nearly
//           affine across the cell's thickness), and a call takes two Newton steps fewer than at
//           the oracle's 2^-40.
// 24 (float) and 32 (double) iterations: from the centre, Newton on valid cells converges in
// 2–5 (tests/bounds prints the histogram); the rest is room for curved cells and halvings.
#include <array>
#include <cmath>

#include "format/geometry/cyl_atan2.h"
#include "format/geometry/vec3.h"

namespace cylacc {

template <class T>
struct HexPredicateTraits;

template <>
struct HexPredicateTraits<float> {
    static constexpr float kTau = glsl::kHexTauF;
    static constexpr float kConverge = glsl::kHexConvergeF;
    static constexpr int kMaxIterations = glsl::kHexMaxIterationsF;
    static constexpr int kMaxHalvings = glsl::kHexMaxHalvingsF;
    static constexpr float kStepCap = glsl::kHexStepCapF;
    static constexpr float kClampMargin = glsl::kHexClampMarginF;
    static constexpr float kRejectMargin = glsl::kHexRejectMarginF;
    static constexpr float kPolishStep = glsl::kHexPolishStepF;
    static constexpr int kPinnedSteps = glsl::kHexPinnedStepsF;
    static constexpr float kContraction = glsl::kHexContractionF;
    static constexpr int kHullIteration = glsl::kHexHullIterationF;
    static constexpr float kUnitRoundoff = 5.9604644775390625e-8f;  // 2^-24
};

template <>
struct HexPredicateTraits<double> {
    static constexpr double kTau = 9.313225746154785e-10;       // 2^-30
    static constexpr double kConverge = 9.094947017729282e-13;  // 2^-40
    static constexpr int kMaxIterations = 32;
    static constexpr int kMaxHalvings = 4;
    static constexpr double kStepCap = glsl::kHexStepCapF;
    static constexpr double kClampMargin = glsl::kHexClampMarginF;
    static constexpr double kRejectMargin = 6 * kTau + 2 * kConverge;
    static constexpr double kPolishStep = kTau / 4;
    static constexpr int kPinnedSteps = glsl::kHexPinnedStepsF;
    static constexpr double kContraction = glsl::kHexContractionF;
    static constexpr int kHullIteration = glsl::kHexHullIterationF;
    static constexpr double kUnitRoundoff = 1.1102230246251565e-16;  // 2^-53
};

// The predicate of cells with two-float positions: double arithmetic, the tolerances of the
// header's "two-float" paragraph (shaders/hex_predicate.glsl runs the same in double).
struct TwoFloatPredicateTraits : HexPredicateTraits<double> {
    static constexpr double kTau = glsl::kHexTauTwoFloat;
    static constexpr double kConverge = glsl::kHexConvergeTwoFloat;
    static constexpr int kMaxIterations = glsl::kHexMaxIterationsTwoFloat;
    static constexpr double kRejectMargin = 6 * kTau + 2 * kConverge;
    static constexpr double kPolishStep = kTau / 4;
};
static_assert(TwoFloatPredicateTraits::kClampMargin == HexPredicateTraits<double>::kClampMargin);

// How a call ended. Values shared with the shaders (format/geometry/cyl_math.glsl).
enum class HexOutcome : int {
    kInside = glsl::kHexOutcomeInside,
    kOutsideBox = glsl::kHexOutcomeOutsideBox,              // grown corner box, no iteration
    kOutsideConverged = glsl::kHexOutcomeOutsideConverged,  // converged outside [−τ, 1+τ]³
    kOutsideEarly = glsl::kHexOutcomeOutsideEarly,          // exit A, B or C: outside for certain
    kNotConverged = glsl::kHexOutcomeNotConverged,          // singular step or iteration limit
};

// What a caller asks of the predicate.
enum class HexMode {
    kBoxReject,   // the quick box reject, then Newton with its early exits
    kNewtonOnly,  // no box reject: every outside verdict comes from Newton, so uvw names its face
    // The hinted walk's test: the box reject, and on it uvw estimated by one Newton step from the
    // centre (hex_detail::direction_estimate), so every outside verdict names a face to walk
    // across at the cost of one linear solve where the box decided. The verdict is kBoxReject's.
    kWalk,
    // Box reject, then Newton without early exits: the algorithm before them, which the tests
    // and bench/geometry_bench hold the early exits against.
    kFullIterations,
};

// inside: the verdict (outcome kInside). converged: the verdict is decided (any outcome but
// kNotConverged, which the caller reports as not inside). iterations: Newton steps taken, 0
// for kOutsideBox. uvw: the last iterate; on an outside verdict from Newton it lies beyond the
// face the point lies past (hex_exit_face of format/geometry/cell_neighbours.h; after exit C only roughly), on kOutsideBox it is 0.
template <class T>
struct HexLocation {
    bool inside = false;
    bool converged = false;
    HexOutcome outcome = HexOutcome::kNotConverged;
    int iterations = 0;
    Vec3<T> uvw{};
};

namespace hex_detail {

template <class T>
constexpr std::array<T, 8> trilinear_weights(Vec3<T> uvw) {
    const T u = uvw.x, v = uvw.y, w = uvw.z;
    const T iu = T(1) - u, iv = T(1) - v, iw = T(1) - w;
    return {iu * iv * iw, u * iv * iw, u * v * iw, iu * v * iw,
            iu * iv * w,  u * iv * w,  u * v * w,  iu * v * w};
}

template <class T>
T max_abs(Vec3<T> a) {
    return std::fmax(std::fabs(a.x), std::fmax(std::fabs(a.y), std::fabs(a.z)));
}

template <class T>
T clamp_unit(T v) {
    constexpr T lo = -HexPredicateTraits<T>::kClampMargin, hi = T(1) + HexPredicateTraits<T>::kClampMargin;
    return v < lo ? lo : (v > hi ? hi : v);
}

template <class T>
Vec3<T> clamp_uvw(Vec3<T> a) {
    return {clamp_unit(a.x), clamp_unit(a.y), clamp_unit(a.z)};
}

// How far a lies outside the unit cube, on its worst coordinate (negative inside).
template <class T>
T cube_excess(Vec3<T> a) {
    return max_abs(a - Vec3<T>{T(0.5), T(0.5), T(0.5)}) - T(0.5);
}

// Exit A's test: some coordinate of uvw sits on the clamp bound and the step pushes it further
// out, so that the clamp leaves it there.
template <class T>
bool pushes_past_clamp(Vec3<T> uvw, Vec3<T> step) {
    constexpr T lo = -HexPredicateTraits<T>::kClampMargin, hi = T(1) + HexPredicateTraits<T>::kClampMargin;
    return (uvw.x == lo && step.x < T(0)) || (uvw.x == hi && step.x > T(0)) || (uvw.y == lo && step.y < T(0)) ||
           (uvw.y == hi && step.y > T(0)) || (uvw.z == lo && step.z < T(0)) || (uvw.z == hi && step.z > T(0));
}

// Exit C's test: d beyond one of the 6 slabs of the corners' convex hull normal to the cell's
// mean face directions (n_u = ā_v × ā_w, ā_u the mean of the four u edges, ...), grown by
// `margin` in the ∞-norm's dual (‖n‖₁ ≥ ‖n‖₂). A non-finite value makes every comparison false.
template <class T>
bool outside_corner_hull(const std::array<Vec3<T>, 8>& q, Vec3<T> d, T margin) {
    const Vec3<T> au = T(0.25) * ((q[1] - q[0]) + (q[2] - q[3]) + (q[5] - q[4]) + (q[6] - q[7]));
    const Vec3<T> av = T(0.25) * ((q[3] - q[0]) + (q[2] - q[1]) + (q[7] - q[4]) + (q[6] - q[5]));
    const Vec3<T> aw = T(0.25) * ((q[4] - q[0]) + (q[5] - q[1]) + (q[6] - q[2]) + (q[7] - q[3]));
    const std::array<Vec3<T>, 3> normals = {cross(av, aw), cross(aw, au), cross(au, av)};
    for (int k = 0; k < 3; ++k) {
        const Vec3<T> n = normals[k];
        T lo = T(0), hi = T(0);  // n · q[0], q[0] = 0
        for (int i = 1; i < 8; ++i) {
            lo = std::fmin(lo, dot(n, q[i]));
            hi = std::fmax(hi, dot(n, q[i]));
        }
        const T grow = margin * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
        const T t = dot(n, d);
        if (t > hi + grow || t < lo - grow) return true;
    }
    return false;
}

// The Newton step J⁻¹·res at uvw, by Cramer's rule (q: corners relative to corner 0).
// The trilinear map's derivative along u, v and w at uvw, for corner positions or corner values
// alike (only differences of the corners enter): the columns of the Jacobian, or the gradient of
// the interpolant in (u, v, w).
template <class V, class T>
std::array<V, 3> trilinear_derivatives(const std::array<V, 8>& q, Vec3<T> uvw) {
    const T u = uvw.x, v = uvw.y, w = uvw.z;
    const T iu = T(1) - u, iv = T(1) - v, iw = T(1) - w;
    return {(iv * iw) * (q[1] - q[0]) + (v * iw) * (q[2] - q[3]) + (iv * w) * (q[5] - q[4]) + (v * w) * (q[6] - q[7]),
            (iu * iw) * (q[3] - q[0]) + (u * iw) * (q[2] - q[1]) + (iu * w) * (q[7] - q[4]) + (u * w) * (q[6] - q[5]),
            (iu * iv) * (q[4] - q[0]) + (u * iv) * (q[5] - q[1]) + (u * v) * (q[6] - q[2]) + (iu * v) * (q[7] - q[3])};
}

template <class T>
Vec3<T> newton_step(const std::array<Vec3<T>, 8>& q, Vec3<T> uvw, Vec3<T> res) {
    const auto [ju, jv, jw] = trilinear_derivatives(q, uvw);
    const Vec3<T> c_vw = cross(jv, jw);
    const T det = dot(ju, c_vw);
    const T inv = T(1) / det;
    return {dot(res, c_vw) * inv, dot(ju, cross(res, jw)) * inv, dot(ju, cross(jv, res)) * inv};
}

// Where p lies relative to the cell without iterating: ½ + J(½)⁻¹ (p − X(½)), one Newton step
// from the centre in corner-0-relative coordinates. At the centre X is the corners' mean and each
// column of J the mean of the four edges along its coordinate, so the step costs a fraction of
// newton_step's general form. Exact for a parallelepiped; for other cells a direction, which only
// the walk reads (its stride and its face choice), never a verdict.
template <class T>
Vec3<T> direction_estimate(const std::array<Vec3<T>, 8>& c, Vec3<T> p) {
    std::array<Vec3<T>, 8> q;
    for (int i = 0; i < 8; ++i) q[i] = c[i] - c[0];
    const Vec3<T> x = T(0.125) * (q[1] + q[2] + q[3] + q[4] + q[5] + q[6] + q[7]);
    // Four times the columns of J(½): corners 0-7 at (0,0,0) (1,0,0) (1,1,0) (0,1,0) (0,0,1) (1,0,1) (1,1,1) (0,1,1).
    const Vec3<T> eu = q[1] + (q[2] - q[3]) + (q[5] - q[4]) + (q[6] - q[7]);
    const Vec3<T> ev = q[3] + (q[2] - q[1]) + (q[7] - q[4]) + (q[6] - q[5]);
    const Vec3<T> ew = q[4] + (q[5] - q[1]) + (q[6] - q[2]) + (q[7] - q[3]);
    const Vec3<T> res = (p - c[0]) - x;
    const Vec3<T> c_vw = cross(ev, ew);
    const T scale = T(4) / dot(eu, c_vw);
    const Vec3<T> half{T(0.5), T(0.5), T(0.5)};
    return half + scale * Vec3<T>{dot(res, c_vw), dot(eu, cross(res, ew)), dot(eu, cross(ev, res))};
}

}  // namespace hex_detail

// Traits: HexPredicateTraits<T>, or for T = double TwoFloatPredicateTraits (two-float positions).
template <class T, class Traits = HexPredicateTraits<T>>
HexLocation<T> locate_in_hex(const std::array<Vec3<T>, 8>& corners, Vec3<T> p, HexMode mode = HexMode::kBoxReject) {
    HexLocation<T> out;

    // 1. Quick reject against the grown corner box.
    Vec3<T> lo = corners[0], hi = corners[0];
    for (int i = 1; i < 8; ++i) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::fmin(lo[k], corners[i][k]);
            hi[k] = std::fmax(hi[k], corners[i][k]);
        }
    }
    const Vec3<T> extent = hi - lo;
    const T size = std::fmax(extent.x, std::fmax(extent.y, extent.z));
    const T margin = Traits::kRejectMargin * size;
    for (int k = 0; k < 3 && mode != HexMode::kNewtonOnly; ++k) {
        if (!(p[k] >= lo[k] - margin && p[k] <= hi[k] + margin)) {
            out.converged = true;  // decided: outside (also catches a NaN p)
            out.outcome = HexOutcome::kOutsideBox;
            if (mode == HexMode::kWalk) out.uvw = hex_detail::direction_estimate(corners, p);
            return out;
        }
    }

    // 2. Relative coordinates.
    std::array<Vec3<T>, 8> q;
    for (int i = 0; i < 8; ++i) q[i] = corners[i] - corners[0];
    const Vec3<T> d = p - corners[0];
    const T threshold = Traits::kConverge * size;

    // 3. Damped Newton from the centre.
    Vec3<T> uvw{T(0.5), T(0.5), T(0.5)};
    Vec3<T> base_uvw = uvw, step{}, converged_uvw{};
    T base_norm = T(-1);  // squared residual at base_uvw; negative before the first step
    T last_len = T(-1);   // ‖δ‖∞ of the last full Newton step; negative before the first
    int halvings = 0, pinned = 0;
    bool polished = false;
    const bool early_exit = mode != HexMode::kFullIterations;
    const auto decide = [&](Vec3<T> at, int it) {
        out.converged = true;
        out.iterations = it;
        out.uvw = at;
        const T lo_t = -Traits::kTau, hi_t = T(1) + Traits::kTau;
        out.inside = at.x >= lo_t && at.x <= hi_t && at.y >= lo_t && at.y <= hi_t && at.z >= lo_t && at.z <= hi_t;
        out.outcome = out.inside ? HexOutcome::kInside : HexOutcome::kOutsideConverged;
        return out;
    };
    const auto outside_early = [&](Vec3<T> at) {
        out.converged = true;
        out.outcome = HexOutcome::kOutsideEarly;
        out.uvw = at;
        return out;
    };
    for (int it = 0; it <= Traits::kMaxIterations; ++it) {
        // Exit C: not decided yet, and outside the corners' hull.
        if (early_exit && it == Traits::kHullIteration && hex_detail::outside_corner_hull(q, d, margin))
            return outside_early(uvw);
        const std::array<T, 8> n = hex_detail::trilinear_weights(uvw);
        Vec3<T> x{};
        for (int i = 0; i < 8; ++i) x += n[i] * q[i];
        const Vec3<T> res = d - x;
        const bool small = hex_detail::max_abs(res) <= threshold;
        // After the polishing step: its iterate if its residual still passes, else the one before.
        if (polished || (small && it == Traits::kMaxIterations)) return decide(small ? uvw : converged_uvw, it);
        if (it == Traits::kMaxIterations) break;
        out.iterations = it + 1;

        // Converged by the residual. In a thin cell that still leaves u off by up to ε·S/t (t the
        // thickness), beyond τ once S/t > τ/ε = 32; one more Newton step removes it (quadratic
        // convergence) when it would move the iterate by more than kPolishStep.
        if (small) {
            const Vec3<T> polish = hex_detail::newton_step(q, uvw, res);
            if (!(hex_detail::max_abs(polish) > Traits::kPolishStep)) return decide(uvw, it);
            polished = true;
            converged_uvw = uvw;
            uvw = hex_detail::clamp_uvw(uvw + polish);
            continue;
        }

        // Backtracking: a step that did not reduce the residual is halved (up to
        // kMaxHalvings times in a row) instead of taken.
        const T norm = dot(res, res);
        if (base_norm >= T(0) && !(norm < base_norm) && halvings < Traits::kMaxHalvings) {
            ++halvings;
            step = T(0.5) * step;
            uvw = hex_detail::clamp_uvw(base_uvw + step);
            continue;
        }
        halvings = 0;
        base_norm = norm;
        base_uvw = uvw;

        step = hex_detail::newton_step(q, uvw, res);
        const T len = hex_detail::max_abs(step);
        if (!(len <= T(1e30))) {  // singular Jacobian or a non-finite value
            out.uvw = uvw;
            return out;
        }
        if (len > Traits::kStepCap) step = (Traits::kStepCap / len) * step;
        const Vec3<T> next = hex_detail::clamp_uvw(uvw + step);
        // Early exits (the header's step 4 says why each is safe). A: pinned on the clamp bound.
        pinned = hex_detail::pushes_past_clamp(uvw, step) ? pinned + 1 : 0;
        if (early_exit && pinned >= Traits::kPinnedSteps) return outside_early(uvw);
        // B: contracting, and outside the cube by more than the remaining steps can cover.
        if (early_exit && len <= Traits::kContraction * last_len &&
            hex_detail::cube_excess(next) > T(2) * len + Traits::kTau)
            return outside_early(next);
        last_len = len;
        uvw = next;
    }
    // 5. No convergence: reported, never silent.
    out.uvw = uvw;
    return out;
}

template <class T>
T interpolate_trilinear(const std::array<T, 8>& values, Vec3<T> uvw) {
    const std::array<T, 8> n = hex_detail::trilinear_weights(uvw);
    T sum = 0;
    for (int i = 0; i < 8; ++i) sum += n[i] * values[i];
    return sum;
}

// The gradient of the trilinear interpolant in space at the cell's parametric point uvw: its
// derivatives along u, v and w taken through the inverse transpose of the cell's Jacobian,
// ∇f = J⁻ᵀ ∂f/∂(u, v, w), written with the Jacobian's columns as (f_u (j_v × j_w) + f_v (j_w × j_u)
// + f_w (j_u × j_v)) / det J. Zero for a singular Jacobian (a degenerate cell).
template <class T>
Vec3<T> trilinear_gradient(const std::array<Vec3<T>, 8>& corners, const std::array<T, 8>& values, Vec3<T> uvw) {
    const auto [ju, jv, jw] = hex_detail::trilinear_derivatives(corners, uvw);
    const auto [fu, fv, fw] = hex_detail::trilinear_derivatives(values, uvw);
    const Vec3<T> c_vw = cross(jv, jw), c_wu = cross(jw, ju), c_uv = cross(ju, jv);
    const T det = dot(ju, c_vw);
    if (!(std::abs(det) > T(0))) return {};
    const T inv = T(1) / det;
    return (fu * inv) * c_vw + (fv * inv) * c_wu + (fw * inv) * c_uv;
}

// The paper's interpolation: the corners' values weighted by the inverse of their distance to
// p (Shepard weights of power one). A point on a corner takes that corner's value.
template <class T>
T interpolate_inverse_distance(const std::array<Vec3<T>, 8>& corners, const std::array<T, 8>& values, Vec3<T> p) {
    T weight_sum = 0, sum = 0;
    for (int i = 0; i < 8; ++i) {
        const T dist = length(corners[i] - p);
        if (dist == T(0)) return values[i];
        const T wgt = T(1) / dist;
        weight_sum += wgt;
        sum += wgt * values[i];
    }
    return sum / weight_sum;
}

}  // namespace cylacc
