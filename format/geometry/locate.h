#pragma once
// CPU point location through each acceleration structure: the reference the shaders are
// checked against, header-only so that the runtime's CPU renderer needs no preprocess code.
// Every function takes a point in the axis frame, converts it the way the shader does
// (float32, to_cylindrical for the cylindrical structures) and tests cells with the float32
// predicate, so CPU and GPU test the same cells in the same order.
//
// Work is counted as the paper counts it (section 7): cells tested per sample for the grids,
// internal and leaf nodes visited (and cells tested) for the BVHs. A node is visited when the
// point lies in its box: that is when the shader reads its children, or its cells.
//
// Hostile input (a corrupt or malicious archive) never hangs or reads out of bounds: every
// index is range-checked, the BVH stack is fixed-size, and the traversal loop is bounded by
// the node count. Such a query reports "no cell" and counts invalid_references.
#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "format/geometry/bvh_layout.h"
#include "format/geometry/cell_neighbours.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/cylindrical.h"
#include "format/geometry/grid_layout.h"
#include "format/common/counters.h"
#include "format/geometry/hex_predicate.h"
#include "format/geometry/periodic_fold.h"
#include "format/common/parallel.h"
#include "format/geometry/vec3.h"

namespace cylacc {

using gpu::kNoCell;  // what a query returns when no cell contains the point (format/geometry/gpu_mesh.h)

struct LocateCounters {
    std::uint64_t queries = 0;
    std::uint64_t found = 0;
    std::uint64_t cells_tested = 0;
    std::uint64_t internal_nodes_visited = 0;
    std::uint64_t leaf_nodes_visited = 0;
    std::uint64_t not_converged = 0;       // predicate gave up: counted as "not inside"
    std::uint64_t invalid_references = 0;  // hostile input: index out of range, stack or loop bound hit
    // The other outcomes of the cells tested (with not_converged they sum to cells_tested).
    std::uint64_t cells_inside = 0;
    std::uint64_t cells_outside_box = 0;     // the predicate's quick box reject, no iteration
    std::uint64_t cells_outside_newton = 0;  // Newton converged outside the cell, or stopped early
    // Coherent location (locate_hinted): queries that began at a hint cell, those the hint cell
    // itself contained, steps to a neighbour, and walks that gave up so that the structure answered.
    std::uint64_t walks = 0;
    std::uint64_t hint_hits = 0;
    std::uint64_t walk_steps = 0;
    std::uint64_t fallbacks = 0;
    std::uint64_t walk_estimates = 0;  // linear estimates in a cell (not containment tests: no cell tested)
    // Rotational periodicity (locate_periodic): structure queries of a point in a copy beside its
    // window's, after the window's copy did not hold it (counted once in `queries` all the same).
    std::uint64_t fold_retries = 0;

    static constexpr auto fields() {
        using C = LocateCounters;
        return std::tuple{&C::queries,      &C::found,          &C::cells_tested,         &C::internal_nodes_visited,
                          &C::leaf_nodes_visited, &C::not_converged, &C::invalid_references,
                          &C::cells_inside, &C::cells_outside_box, &C::cells_outside_newton,
                          &C::walks,        &C::hint_hits,      &C::walk_steps,           &C::fallbacks,
                          &C::walk_estimates, &C::fold_retries};
    }
    LocateCounters& operator+=(const LocateCounters& o) { return add_counters(*this, o); }
    friend bool operator==(const LocateCounters&, const LocateCounters&) = default;
};

// A point's coordinates in a structure's space: the axis-frame position, or (r, θ, h).
inline Vec3f structure_coordinates(StructureSpace space, Vec3f p) {
    if (space == StructureSpace::kCylindrical) {
        const Cyl<float> c = to_cylindrical(p);
        return {c.r, c.theta, c.h};
    }
    return p;
}
inline Vec3f structure_coordinates(std::uint32_t space, Vec3f p) {
    return structure_coordinates(static_cast<StructureSpace>(space), p);
}

// The entries of a per-vertex table (positions or residuals) at mesh cell `cell`'s corners;
// false (counted) for a cell or vertex index out of range.
inline bool load_cell_vertices(const CellMeshView& mesh, std::span<const Vec3f> table, std::uint32_t cell,
                               std::array<Vec3f, 8>& out, LocateCounters& c) {
    if (cell >= mesh.hexes.size()) {
        ++c.invalid_references;
        return false;
    }
    const Hex& hex = mesh.hexes[cell];
    for (int k = 0; k < 8; ++k) {
        const std::uint32_t v = hex[static_cast<std::size_t>(k)];
        if (v >= table.size()) {
            ++c.invalid_references;
            return false;
        }
        out[static_cast<std::size_t>(k)] = table[v];
    }
    return true;
}

// The corners of mesh cell `cell`; false (counted) for an index out of range.
inline bool load_cell_corners(const CellMeshView& mesh, std::uint32_t cell, std::array<Vec3f, 8>& corners,
                              LocateCounters& c) {
    return load_cell_vertices(mesh, mesh.positions, cell, corners, c);
}

// The residuals of mesh cell `cell`'s corners (two-float positions); false (counted) for an
// index out of range.
inline bool load_cell_residuals(const CellMeshView& mesh, std::uint32_t cell, std::array<Vec3f, 8>& residuals,
                                LocateCounters& c) {
    return load_cell_vertices(mesh, mesh.residuals, cell, residuals, c);
}

// Mesh cell `cell`'s corners as hi + lo in double (exact), two-float positions; false (counted)
// for an index out of range.
inline bool load_two_float_corners(const CellMeshView& mesh, std::uint32_t cell, std::array<Vec3d, 8>& corners,
                                   LocateCounters& c) {
    std::array<Vec3f, 8> hi, lo;
    if (!load_cell_corners(mesh, cell, hi, c) || !load_cell_residuals(mesh, cell, lo, c)) return false;
    for (std::size_t k = 0; k < 8; ++k) corners[k] = joined(hi[k], lo[k]);
    return true;
}

// A verdict of the two-float predicate (double) as the float predicate's callers take it.
inline HexLocation<float> narrowed(const HexLocation<double>& d) {
    return {d.inside, d.converged, d.outcome, d.iterations,
            {static_cast<float>(d.uvw.x), static_cast<float>(d.uvw.y), static_cast<float>(d.uvw.z)}};
}

// One predicate call on mesh cell `cell`, counted; nullopt for an index out of range. For a cell
// located in double (CellMeshView::cell_in_double: two-float positions) the call runs in double on
// the corners' hi + lo and the point p + p_residual (TwoFloatPredicateTraits); otherwise in float
// on p, and p_residual is not read.
inline std::optional<HexLocation<float>> locate_test_cell_at(const CellMeshView& mesh, std::uint32_t cell, Vec3f p,
                                                             LocateCounters& c, HexMode mode = HexMode::kBoxReject,
                                                             Vec3f p_residual = {}) {
    HexLocation<float> loc;
    if (mesh.cell_in_double(cell)) {
        std::array<Vec3d, 8> corners;
        if (!load_two_float_corners(mesh, cell, corners, c)) return std::nullopt;
        ++c.cells_tested;
        loc = narrowed(locate_in_hex<double, TwoFloatPredicateTraits>(corners, joined(p, p_residual), mode));
    } else {
        std::array<Vec3f, 8> corners;
        if (!load_cell_corners(mesh, cell, corners, c)) return std::nullopt;
        ++c.cells_tested;
        loc = locate_in_hex(corners, p, mode);
    }
    switch (loc.outcome) {
        case HexOutcome::kInside: ++c.cells_inside; break;
        case HexOutcome::kOutsideBox: ++c.cells_outside_box; break;
        case HexOutcome::kOutsideConverged:
        case HexOutcome::kOutsideEarly: ++c.cells_outside_newton; break;
        case HexOutcome::kNotConverged: ++c.not_converged; break;
    }
    return loc;
}

// The walk's estimate of p + p_residual in mesh cell `cell` (hex_detail::direction_estimate, in
// double for a cell located in double); the centre for an index out of range.
inline Vec3f locate_estimate_at(const CellMeshView& mesh, std::uint32_t cell, Vec3f p, LocateCounters& c,
                                Vec3f p_residual = {}) {
    if (mesh.cell_in_double(cell)) {
        std::array<Vec3d, 8> corners;
        if (!load_two_float_corners(mesh, cell, corners, c)) return {0.5f, 0.5f, 0.5f};
        const Vec3d e = hex_detail::direction_estimate(corners, joined(p, p_residual));
        return {static_cast<float>(e.x), static_cast<float>(e.y), static_cast<float>(e.z)};
    }
    std::array<Vec3f, 8> corners;
    if (!load_cell_corners(mesh, cell, corners, c)) return {0.5f, 0.5f, 0.5f};
    return hex_detail::direction_estimate(corners, p);
}

// With `uvw`, a cell that contains p leaves the predicate's parametric coordinates there.
inline bool locate_test_cell(const CellMeshView& mesh, std::uint32_t cell, Vec3f p, LocateCounters& c,
                             Vec3f* uvw = nullptr, Vec3f p_residual = {}) {
    const std::optional<HexLocation<float>> loc = locate_test_cell_at(mesh, cell, p, c, HexMode::kBoxReject, p_residual);
    if (!loc || !loc->inside) return false;
    if (uvw) *uvw = loc->uvw;
    return true;
}

// The reference answer: the lowest-numbered cell containing p, testing every cell.
inline std::uint32_t locate_brute_force(const CellMeshView& mesh, Vec3f p, LocateCounters& c) {
    ++c.queries;
    for (std::size_t i = 0; i < mesh.hexes.size(); ++i) {
        if (locate_test_cell(mesh, static_cast<std::uint32_t>(i), p, c)) {
            ++c.found;
            return static_cast<std::uint32_t>(i);
        }
    }
    return kNoCell;
}

// Grid: the one leaf holding p, its cells in ascending order, so the answer is the
// lowest-numbered containing cell, as brute force gives. With `uvw`, the found cell's parametric
// coordinates of p (those the predicate accepted p at) go there, as for every locate below.
// p_residual: the rest of a point given in double (split_point), read with two-float positions only.
inline std::uint32_t locate(const GridView& grid, const CellMeshView& mesh, Vec3f p, LocateCounters& c,
                            Vec3f* uvw = nullptr, Vec3f p_residual = {}) {
    ++c.queries;
    const std::uint32_t leaf = grid_find_leaf(grid, structure_coordinates(grid.header.space, p));
    if (leaf == kNoGridLeaf) return kNoCell;
    const GridLeaf range = grid.leaves[leaf];
    if (range.start > range.end || range.end > grid.refs.size()) {
        ++c.invalid_references;
        return kNoCell;
    }
    for (std::uint32_t i = range.start; i < range.end; ++i) {
        if (locate_test_cell(mesh, grid.refs[i], p, c, uvw, p_residual)) {
            ++c.found;
            return grid.refs[i];
        }
    }
    return kNoCell;
}

namespace locate_detail {

// The CPU context of format/geometry/bvh_traversal.glsl: the BVH's and the mesh's spans, and the
// counters it adds to. The shaders run the same text over section bindings.
class BvhTraversal {
    using uint = std::uint32_t;
    using uint64_t = std::uint64_t;
    using vec3 = Vec3f;

  public:
    BvhTraversal(const BvhView& bvh, const CellMeshView& mesh, LocateCounters& counters, Vec3f* uvw,
                 Vec3f p_residual)
        : bvh_(bvh), mesh_(mesh), counters_(counters), uvw_(uvw), p_residual_(p_residual) {}

#include "format/geometry/bvh_traversal.glsl"

  private:
    uint bvh_node_count() const {
        return bvh_.nodes.size() < 0xffffffffu ? static_cast<uint>(bvh_.nodes.size()) : 0xffffffffu;
    }
    BvhNode bvh_node(uint i) const { return bvh_.nodes[i]; }
    uint64_t bvh_ref_count() const { return bvh_.refs.size(); }
    uint bvh_ref(uint i) const { return bvh_.refs[i]; }
    bool mesh_test_cell(uint cell, vec3 p) { return locate_test_cell(mesh_, cell, p, counters_, uvw_, p_residual_); }
    void count_step() {}  // the CPU has no per-pass loop budget
    void count_internal_node() { ++counters_.internal_nodes_visited; }
    void count_leaf_node() { ++counters_.leaf_nodes_visited; }
    void count_invalid_reference() { ++counters_.invalid_references; }

    const BvhView& bvh_;
    const CellMeshView& mesh_;
    LocateCounters& counters_;
    Vec3f* uvw_;
    Vec3f p_residual_;
};

}  // namespace locate_detail

// BVH: format/geometry/bvh_traversal.glsl, depth-first, left child first, stopping at the first cell
// that contains p.
inline std::uint32_t locate(const BvhView& bvh, const CellMeshView& mesh, Vec3f p, LocateCounters& c,
                            Vec3f* uvw = nullptr, Vec3f p_residual = {}) {
    ++c.queries;
    const Vec3f q = structure_coordinates(bvh.header.space, p);
    const std::uint32_t cell = locate_detail::BvhTraversal(bvh, mesh, c, uvw, p_residual).bvh_locate(p, q);
    if (cell != kNoCell) ++c.found;
    return cell;
}

namespace locate_detail {

// The CPU context of format/geometry/hinted_walk.glsl: the mesh, its cell_neighbours section and
// the counters it adds to. The shaders run the same text over section bindings.
class HintedWalk {
    using uint = std::uint32_t;
    using vec3 = Vec3f;

  public:
    HintedWalk(const CellMeshView& mesh, std::span<const std::uint32_t> neighbours, LocateCounters& counters,
               Vec3f* uvw, Vec3f p_residual = {})
        : mesh_(mesh), neighbours_(neighbours), counters_(counters), uvw_(uvw), p_residual_(p_residual) {}

#include "format/geometry/hinted_walk.glsl"

  private:
    uint walk_test_cell(uint cell, vec3 p) {
        const std::optional<HexLocation<float>> loc =
            locate_test_cell_at(mesh_, cell, p, counters_, HexMode::kWalk, p_residual_);
        if (!loc) return gpu::kWalkLost;
        if (!loc->inside) return gpu::hex_exit_face(loc->uvw);
        if (uvw_) *uvw_ = loc->uvw;
        return gpu::kWalkInside;
    }
    vec3 walk_estimate(uint cell, vec3 p) { return locate_estimate_at(mesh_, cell, p, counters_, p_residual_); }
    uint cell_neighbour(uint cell, uint face) {
        const std::uint64_t entry = std::uint64_t{cell} * kHexFaceCount + face;
        if (entry >= neighbours_.size()) {
            ++counters_.invalid_references;
            return kNoCell;
        }
        return neighbours_[entry];
    }
    void count_step() {}  // the CPU has no per-pass loop budget
    void count_hint_hit() { ++counters_.hint_hits; }
    void count_walk_step() { ++counters_.walk_steps; }
    void count_estimate() { ++counters_.walk_estimates; }

    const CellMeshView& mesh_;
    std::span<const std::uint32_t> neighbours_;
    LocateCounters& counters_;
    Vec3f* uvw_;
    Vec3f p_residual_;
};

}  // namespace locate_detail

// Coherent location (format/geometry/hinted_walk.glsl): from `hint` (kNoCell: none) across the
// faces of `neighbours` (a cell_neighbours section, format/geometry/cell_neighbours.h) towards p;
// when the walk gives up, the structure answers. Counted as one query, its cells tested and
// nodes visited included. View is a GridView or a BvhView.
template <class View>
std::uint32_t locate_hinted(const View& view, const CellMeshView& mesh, std::span<const std::uint32_t> neighbours,
                            Vec3f p, std::uint32_t hint, LocateCounters& c, Vec3f* uvw = nullptr,
                            Vec3f p_residual = {}) {
    if (hint != kNoCell && !neighbours.empty()) {
        ++c.walks;
        const std::uint32_t cell = locate_detail::HintedWalk(mesh, neighbours, c, uvw, p_residual).walk_locate(p, hint);
        if (cell != kNoCell) {
            ++c.queries;
            ++c.found;
            return cell;
        }
        ++c.fallbacks;
    }
    return locate(view, mesh, p, c, uvw, p_residual);
}

// A point's cell in a periodic archive: the cell of the stored sector and the copy k whose cell
// holds the point (the sector's cell turned by k·2π/N).
struct PeriodicCell {
    std::uint32_t cell = kNoCell;
    std::uint32_t copy = 0;
    friend bool operator==(const PeriodicCell&, const PeriodicCell&) = default;
};

// Location through the stored sector of an N-fold periodic archive (format/geometry/periodic_fold.h,
// `turns` its periodic_turns section; empty: the archive is the whole mesh and this is
// locate_hinted, copy 0). With a hint and `neighbours`, the walk starts at the hint's cell with p
// turned into the hint's copy; when it gives up (or without a hint), the structure is asked for p
// turned by its window's copy, then by the next and the previous copy's, out to the reach. The shaders run the same
// steps (shaders/raycast.comp, locate_cell). Counted as one query.
template <class View>
PeriodicCell locate_periodic(const View& view, const CellMeshView& mesh, std::span<const PeriodicTurn> turns,
                             std::span<const std::uint32_t> neighbours, Vec3f p, PeriodicCell hint, LocateCounters& c,
                             Vec3f* uvw = nullptr) {
    if (turns.empty()) return {locate_hinted(view, mesh, neighbours, p, hint.cell, c, uvw), 0};
    const auto copies = static_cast<std::uint32_t>(turns.size());
    if (hint.cell != kNoCell && hint.copy < copies && !neighbours.empty()) {
        ++c.walks;
        const Vec3f q = periodic_unturn(p, turns[hint.copy]);
        const std::uint32_t cell = locate_detail::HintedWalk(mesh, neighbours, c, uvw).walk_locate(q, hint.cell);
        if (cell != kNoCell) {
            ++c.queries;
            ++c.found;
            return {cell, hint.copy};
        }
        ++c.fallbacks;
    }
    const std::uint32_t first = periodic_window_copy(to_cylindrical(p).theta, copies);
    const std::uint32_t tries = periodic_tries(turns[0].reach);
    for (std::uint32_t attempt = 0; attempt < tries; ++attempt) {
        const std::uint32_t k = periodic_try_copy(first, attempt, copies);
        if (k == kNoCell) continue;
        if (attempt != 0) {
            ++c.fold_retries;
            --c.queries;  // locate counts one query per call; a sample is one query
        }
        const std::uint32_t cell = locate(view, mesh, periodic_unturn(p, turns[k]), c, uvw);
        if (cell != kNoCell) return {cell, k};
    }
    return {};
}

namespace locate_detail {
// A batch's point as the structure's float32 point and the rest for the predicate.
inline std::pair<Vec3f, Vec3f> point_parts(Vec3f p) { return {p, {}}; }
inline std::pair<Vec3f, Vec3f> point_parts(const SplitPoint& p) { return {p.hi, p.lo}; }
}  // namespace locate_detail

// Batch location's guard against points that are not coherent (uniform in a box, shuffled): after a
// walk gives up, the next points go straight to the structure, one after the first failure and
// twice as many after each further one in a row (at most kMaxSkipped), so that incoherent input
// costs little more than the structure alone while rays and lines, whose walks rarely fail, keep
// walking. Renders do not need it: a ray's samples are coherent by construction.
class CoherenceBackoff {
  public:
    static constexpr std::uint32_t kMaxSkipped = 64;
    bool walk_next() {
        if (skip_ == 0) return true;
        --skip_;
        return false;
    }
    void walked(bool found) {
        span_ = found ? 0 : std::min(kMaxSkipped, 2 * span_ + 1);
        skip_ = span_;
    }

  private:
    std::uint32_t span_ = 0, skip_ = 0;
};

// Locates points[i] into out[i] on `threads` threads (0: all hardware threads), adding the
// work to `counters`. View is a GridView or a BvhView.
//
// Threads take chunks of points in turn: the work per point varies by an order of magnitude
// (outside the mesh a query ends at the top level), so fixed shares leave threads idle. Each
// chunk counts into a copy on its thread's stack, added to the worker's total once per chunk:
// adjacent counters in one array share a cache line, which per-query writes would contend for.
//
// With `neighbours` (a cell_neighbours section) consecutive points are located coherently: each
// point's hint is the cell the point before it in the same chunk was found in (CoherenceBackoff
// says when a point skips the walk). Chunks start at fixed multiples of kChunk and each starts
// without a hint, so the answers do not depend on the thread count.
//
// With `uvw` (one slot per point), a found point's parametric coordinates in its cell go there,
// NaN for a point found in no cell.
//
// With `turns` (a periodic archive's periodic_turns section) every point is located through
// locate_periodic, the hint carrying its copy, and `copies` (one slot per point, or empty) gets the
// copy each found point lies in (0 for a point found in no cell).
//
// Points is a span or vector of Vec3f, or any sized sequence whose operator[] gives one (a view
// that converts points as they are read, say), or a SplitPoint: a point given in double, whose lo
// part the predicate reads with two-float positions (a periodic archive never has them).
template <class View, class Points>
void locate_batch(const View& view, const CellMeshView& mesh, const Points& points,
                  std::span<std::uint32_t> out, LocateCounters& counters, unsigned threads = 0,
                  std::span<const std::uint32_t> neighbours = {}, std::span<Vec3f> uvw = {},
                  std::span<const PeriodicTurn> turns = {}, std::span<std::uint32_t> copies = {}) {
    constexpr std::size_t kChunk = 1024;
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    const std::size_t n = std::min(points.size(), out.size());
    const unsigned workers = resolve_thread_count(threads);
    std::vector<LocateCounters> per_worker(workers);
    parallel_chunks(n, workers, kChunk, [&](std::size_t begin, std::size_t end, unsigned worker) {
        LocateCounters local;
        std::uint32_t hint = kNoCell;
        PeriodicCell periodic_hint;
        CoherenceBackoff backoff;
        for (std::size_t i = begin; i < end; ++i) {
            Vec3f* const uvw_slot = uvw.empty() ? nullptr : &uvw[i];
            const auto [p, p_residual] = locate_detail::point_parts(points[i]);
            if (!turns.empty()) {
                const bool walk = !neighbours.empty() && backoff.walk_next();
                const std::uint64_t fallbacks = local.fallbacks;
                periodic_hint = locate_periodic(view, mesh, turns, walk ? neighbours : std::span<const std::uint32_t>{}, p,
                                                walk ? periodic_hint : PeriodicCell{}, local, uvw_slot);
                if (walk) backoff.walked(local.fallbacks == fallbacks);
                out[i] = periodic_hint.cell;
                if (i < copies.size()) copies[i] = periodic_hint.copy;
                if (uvw_slot && out[i] == kNoCell) *uvw_slot = Vec3f{kNaN, kNaN, kNaN};
                continue;
            } else if (neighbours.empty() || !backoff.walk_next()) {
                out[i] = locate(view, mesh, p, local, uvw_slot, p_residual);
            } else {
                const std::uint64_t fallbacks = local.fallbacks;
                out[i] = locate_hinted(view, mesh, neighbours, p, hint, local, uvw_slot, p_residual);
                backoff.walked(local.fallbacks == fallbacks);
            }
            if (uvw_slot && out[i] == kNoCell) *uvw_slot = Vec3f{kNaN, kNaN, kNaN};
            hint = out[i];
        }
        per_worker[worker] += local;
    });
    for (const LocateCounters& c : per_worker) counters += c;
}

}  // namespace cylacc
