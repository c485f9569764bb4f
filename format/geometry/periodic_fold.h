// Rotational periodicity: a mesh that is one of N copies of a sector turned by α = 2π/N about the
// axis e3 answers for the whole wheel by folding θ. One definition for C++ and GLSL
// (format/geometry/gpu_shared.h gives the rules).
//
//   periodic_turns  PeriodicTurn (16 B) per copy, N ≥ 2 records: record k is copy k's turn by
//                   k·α, (cos kα, sin kα) computed in double and rounded to f32, so that the CPU
//                   and every shader turn points by the same two floats (record 0 is (1, 0)), and
//                   the fold's reach R, the same in every record, then a reserved zero.
//
// The stored sector is centred on θ = π of the axis frame (the bake puts θ = 0 in the middle of
// the empty arc the sector leaves, docs/DESIGN.md §3.8). Copy k's folding window is the arc of
// width α centred on π + k·α; a point in it is turned back by −k·α into the sector and located
// there. A periodic boundary that follows a blade is not a plane of constant θ, so the sector
// reaches past its window on either side (a rotor passage whose blades wrap 130° spans about
// 3.8α); a point the structure does not find in copy k is tried in copies k + 1, k − 1, ...,
// k + R, k − R, which covers a sector up to (2R + 1)α wide. The bake sets R, at least 1 (a
// point at a window's edge may round into the copy beside), from the arc the sector spans.
#ifndef CYLACC_FORMAT_PERIODIC_FOLD_H
#define CYLACC_FORMAT_PERIODIC_FOLD_H

#include "format/geometry/gpu_mesh.h"

CYLACC_GPU_NAMESPACE_BEGIN

CYLACC_GPU_RECORD(PeriodicTurn) {
    float cos_turn;
    float sin_turn;
    uint reach;     // R: copies tried on either side of the window's
    uint reserved;  // zero
}
CYLACC_GPU_RECORD_END(PeriodicTurn, 16);

// The copies a periodic archive may declare: 2 to 4096 (a wheel of more blade passages than that
// is not a turbomachine; the bound keeps the window arithmetic exact in float).
CYLACC_GPU_CONST(uint, kPeriodicMinCopies, 2u);
CYLACC_GPU_CONST(uint, kPeriodicMaxCopies, 4096u);
// The largest reach: a sector at most 17 periods wide, at most 17 structure queries for a point
// no copy holds.
CYLACC_GPU_CONST(uint, kPeriodicMaxReach, 8u);
// 1 / (2π) rounded to float, the one constant the window arithmetic needs.
CYLACC_GPU_CONST(float, kPeriodicInvTwoPi, 0.159154943091895f);

// The copy whose folding window holds θ (in [0, 2π), as to_cylindrical gives it): the k with
// θ in [π + (k − ½)α, π + (k + ½)α) mod 2π. In float on both sides, with one rounding per
// operation; at a window's edge it may answer the copy beside, which the neighbouring tries cover.
// A θ that is not finite gives copy 0.
CYLACC_GPU_FN uint periodic_window_copy(float theta, uint copies) {
    // θ/α − N/2 + ½, shifted by N so that it is positive and truncation is floor.
    CYLACC_GPU_PRECISE float x = theta * (float(copies) * kPeriodicInvTwoPi) + (0.5f * float(copies) + 0.5f);
    if (!(x >= 0.0f && x < float(2u * copies))) return 0u;
    uint k = uint(x);
    return k % copies;
}

// Tries of one point with reach R: 2R + 1 (R clamped to 1 .. kPeriodicMaxReach).
CYLACC_GPU_FN uint periodic_tries(uint reach) {
    uint r = reach < 1u ? 1u : (reach > kPeriodicMaxReach ? kPeriodicMaxReach : reach);
    return 2u * r + 1u;
}

// Try `attempt` (0 to periodic_tries − 1) of a point whose window is copy `first`: first, then
// first + 1, first − 1, first + 2, first − 2, ..., mod N. A try that would repeat an earlier
// copy (offsets beyond ±N/2) gives kNoCell: skip it.
CYLACC_GPU_FN uint periodic_try_copy(uint first, uint attempt, uint copies) {
    if (attempt == 0u) return first;
    uint i = (attempt + 1u) / 2u;
    bool plus = (attempt & 1u) == 1u;
    if (plus ? 2u * i > copies : 2u * i >= copies) return kNoCell;
    uint offset = plus ? i : copies - i;
    return (first + offset) % copies;
}

// p turned by −kα about e3: a point of copy k carried into the stored sector.
CYLACC_GPU_FN vec3 periodic_unturn(vec3 p, PeriodicTurn t) {
    CYLACC_GPU_PRECISE float x = t.cos_turn * p.x + t.sin_turn * p.y;
    CYLACC_GPU_PRECISE float y = t.cos_turn * p.y - t.sin_turn * p.x;
    vec3 turned = p;  // set by member, which GLSL and C++ both read alike (no parenthesized aggregate)
    turned.x = x;
    turned.y = y;
    return turned;
}

// v turned by +kα about e3: a vector (a field's, a gradient) of the stored sector carried into
// copy k. Radial, tangential and axial components are unchanged by it.
CYLACC_GPU_FN vec3 periodic_turn(vec3 v, PeriodicTurn t) {
    CYLACC_GPU_PRECISE float x = t.cos_turn * v.x - t.sin_turn * v.y;
    CYLACC_GPU_PRECISE float y = t.sin_turn * v.x + t.cos_turn * v.y;
    vec3 turned = v;
    turned.x = x;
    turned.y = y;
    return turned;
}

CYLACC_GPU_NAMESPACE_END

#ifdef __cplusplus
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace cylacc {

using gpu::kPeriodicMaxCopies;
using gpu::kPeriodicMinCopies;
using gpu::kPeriodicMaxReach;
using gpu::periodic_tries;
using gpu::PeriodicTurn;
using gpu::periodic_try_copy;
using gpu::periodic_turn;
using gpu::periodic_unturn;
using gpu::periodic_window_copy;

// Copy k's turn angle k·2π/N in double.
inline double periodic_turn_angle(std::uint32_t k, std::uint32_t copies) {
    return 2.0 * std::numbers::pi * double(k) / double(copies);
}

// The periodic_turns section of an N-fold archive with reach R: what the bake writes and the
// validator expects bit for bit.
inline std::vector<PeriodicTurn> make_periodic_turns(std::uint32_t copies, std::uint32_t reach) {
    std::vector<PeriodicTurn> turns(copies);
    for (std::uint32_t k = 0; k < copies; ++k) {
        const double a = periodic_turn_angle(k, copies);
        turns[k] = {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), reach, 0};
    }
    turns[0].cos_turn = 1.0f;
    turns[0].sin_turn = 0.0f;
    return turns;
}

// The reach a sector spanning `extent` radians about θ = π needs: every point of it lies within
// (R + ½)·α of π, with room for rounding; at least 1.
inline std::uint32_t periodic_reach(double extent, std::uint32_t copies) {
    const double alpha = 2.0 * std::numbers::pi / double(copies);
    const double beyond = (0.5 * extent + 1e-6) / alpha - 0.5;
    return beyond <= 1.0 ? 1u : static_cast<std::uint32_t>(std::ceil(beyond));
}

// Copy k's turn in double, (cos kα, sin kα): what the CPU reference turns its sample point back
// and its gradient forward by, where the float turn above decides only the cell. Computed once
// per archive (make_exact_turns), not per sample.
struct ExactTurn {
    double cos_turn = 1, sin_turn = 0;
};
inline std::vector<ExactTurn> make_exact_turns(std::uint32_t copies) {
    std::vector<ExactTurn> turns(copies);
    for (std::uint32_t k = 0; k < copies; ++k) {
        const double a = periodic_turn_angle(k, copies);
        turns[k] = {std::cos(a), std::sin(a)};
    }
    return turns;
}
// p turned by −kα (into the sector), v turned by +kα (into copy k).
inline Vec3d periodic_unturn(Vec3d p, ExactTurn t) {
    return {t.cos_turn * p.x + t.sin_turn * p.y, t.cos_turn * p.y - t.sin_turn * p.x, p.z};
}
inline Vec3d periodic_turn(Vec3d v, ExactTurn t) {
    return {t.cos_turn * v.x - t.sin_turn * v.y, t.sin_turn * v.x + t.cos_turn * v.y, v.z};
}

}  // namespace cylacc
#endif

#endif  // CYLACC_FORMAT_PERIODIC_FOLD_H
