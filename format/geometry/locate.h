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
#include <cstdint>
#include <span>
#include <vector>

#include "format/geometry/bvh_layout.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/cylindrical.h"
#include "format/geometry/grid_layout.h"
#include "format/common/counters.h"
#include "format/geometry/hex_predicate.h"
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

    static constexpr auto fields() {
        using C = LocateCounters;
        return std::tuple{&C::queries, &C::found, &C::cells_tested, &C::internal_nodes_visited,
                          &C::leaf_nodes_visited, &C::not_converged, &C::invalid_references};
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

// One predicate call on mesh cell `cell`, counted.
inline bool locate_test_cell(const CellMeshView& mesh, std::uint32_t cell, Vec3f p, LocateCounters& c) {
    if (cell >= mesh.hexes.size()) {
        ++c.invalid_references;
        return false;
    }
    const Hex& hex = mesh.hexes[cell];
    std::array<Vec3f, 8> corners;
    for (int k = 0; k < 8; ++k) {
        const std::uint32_t v = hex[static_cast<std::size_t>(k)];
        if (v >= mesh.positions.size()) {
            ++c.invalid_references;
            return false;
        }
        corners[static_cast<std::size_t>(k)] = mesh.positions[v];
    }
    ++c.cells_tested;
    const HexLocation<float> loc = locate_in_hex(corners, p);
    if (!loc.converged) ++c.not_converged;
    return loc.inside;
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
// lowest-numbered containing cell, as brute force gives.
inline std::uint32_t locate(const GridView& grid, const CellMeshView& mesh, Vec3f p, LocateCounters& c) {
    ++c.queries;
    const std::uint32_t leaf = grid_find_leaf(grid, structure_coordinates(grid.header.space, p));
    if (leaf == kNoGridLeaf) return kNoCell;
    const GridLeaf range = grid.leaves[leaf];
    if (range.start > range.end || range.end > grid.refs.size()) {
        ++c.invalid_references;
        return kNoCell;
    }
    for (std::uint32_t i = range.start; i < range.end; ++i) {
        if (locate_test_cell(mesh, grid.refs[i], p, c)) {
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
    BvhTraversal(const BvhView& bvh, const CellMeshView& mesh, LocateCounters& counters)
        : bvh_(bvh), mesh_(mesh), counters_(counters) {}

#include "format/geometry/bvh_traversal.glsl"

  private:
    uint bvh_node_count() const {
        return bvh_.nodes.size() < 0xffffffffu ? static_cast<uint>(bvh_.nodes.size()) : 0xffffffffu;
    }
    BvhNode bvh_node(uint i) const { return bvh_.nodes[i]; }
    uint64_t bvh_ref_count() const { return bvh_.refs.size(); }
    uint bvh_ref(uint i) const { return bvh_.refs[i]; }
    bool mesh_test_cell(uint cell, vec3 p) { return locate_test_cell(mesh_, cell, p, counters_); }
    void count_step() {}  // the CPU has no per-pass loop budget
    void count_internal_node() { ++counters_.internal_nodes_visited; }
    void count_leaf_node() { ++counters_.leaf_nodes_visited; }
    void count_invalid_reference() { ++counters_.invalid_references; }

    const BvhView& bvh_;
    const CellMeshView& mesh_;
    LocateCounters& counters_;
};

}  // namespace locate_detail

// BVH: format/geometry/bvh_traversal.glsl, depth-first, left child first, stopping at the first cell
// that contains p.
inline std::uint32_t locate(const BvhView& bvh, const CellMeshView& mesh, Vec3f p, LocateCounters& c) {
    ++c.queries;
    const Vec3f q = structure_coordinates(bvh.header.space, p);
    const std::uint32_t cell = locate_detail::BvhTraversal(bvh, mesh, c).bvh_locate(p, q);
    if (cell != kNoCell) ++c.found;
    return cell;
}

// Locates points[i] into out[i] on `threads` threads (0: all hardware threads), adding the
// work to `counters`. View is a GridView or a BvhView.
//
// Threads take chunks of points in turn: the work per point varies by an order of magnitude
// (outside the mesh a query ends at the top level), so fixed shares leave threads idle. Each
// chunk counts into a copy on its thread's stack, added to the worker's total once per chunk:
// adjacent counters in one array share a cache line, which per-query writes would contend for.
template <class View>
void locate_batch(const View& view, const CellMeshView& mesh, std::span<const Vec3f> points,
                  std::span<std::uint32_t> out, LocateCounters& counters, unsigned threads = 0) {
    constexpr std::size_t kChunk = 1024;
    const std::size_t n = std::min(points.size(), out.size());
    const unsigned workers = resolve_thread_count(threads);
    std::vector<LocateCounters> per_worker(workers);
    parallel_chunks(n, workers, kChunk, [&](std::size_t begin, std::size_t end, unsigned worker) {
        LocateCounters local;
        for (std::size_t i = begin; i < end; ++i) out[i] = locate(view, mesh, points[i], local);
        per_worker[worker] += local;
    });
    for (const LocateCounters& c : per_worker) counters += c;
}

}  // namespace cylacc
