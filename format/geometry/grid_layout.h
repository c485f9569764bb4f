// The two-level grid as the archive stores it and the shaders read it (Kalojanov et al. 2011;
// the paper's Figure 5). One layout serves the Cartesian grid over (x, y, z) and the cylindrical
// grid over (r, θ, h); `space` says which coordinates a query point is converted to first.
//
//   GridHeader (64 B, one per grid)
//     row 0  lo.xyz  (f32×3)  domain minimum in grid coordinates       space (u32)
//     row 1  hi.xyz  (f32×3)  domain maximum                           top_cell_count (u32)
//     row 2  scale.xyz (f32×3) top resolution / extent, 0 if extent 0  leaf_count (u32)
//     row 3  res.xyz (u32×3)  top-grid resolution                      ref_count (u32)
//   GridTopCell[top_cell_count] (16 B): leaf_offset, second-level resolution (0,0,0 = empty)
//   GridLeaf[leaf_count] (8 B): [start, end) into the reference array
//   u32 refs[ref_count]: mesh cell indices, ascending within each leaf
//
// Top cells are numbered x fastest, then y, then z (r fastest, then θ, then h); the leaves of
// one top cell likewise, starting at its leaf_offset.
//
// Conservativeness rests on one fact: every function below is monotone in its input, so a
// point whose grid coordinates lie inside a stored box gets a leaf inside the box's leaf range.
// Builder and query therefore call the same functions, in float32, in the same order, and the
// shaders call them too: the records, the constant and the index arithmetic here compile as C++
// and as GLSL (format/geometry/gpu_shared.h gives the rules; CYLACC_GPU_PRECISE keeps the shaders from
// fusing a multiply-add the builder did not). The views and grid_find_leaf over them are C++;
// shaders/raycast_grid.glsl is the same lookup over section bindings.
#ifndef CYLACC_FORMAT_GRID_LAYOUT_H
#define CYLACC_FORMAT_GRID_LAYOUT_H

#include "format/geometry/gpu_shared.h"

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <span>

namespace cylacc {

enum class StructureSpace : std::uint32_t {
    kCartesian = 0,    // grid coordinates are the axis-frame position (x, y, z)
    kCylindrical = 1,  // grid coordinates are (r, θ, h) from to_cylindrical
};

}  // namespace cylacc
#endif

CYLACC_GPU_NAMESPACE_BEGIN

CYLACC_GPU_RECORD(GridHeader) {
    vec3 lo;
    uint space CYLACC_GPU_ZERO;  // StructureSpace
    vec3 hi;
    uint top_cell_count CYLACC_GPU_ZERO;
    vec3 scale;
    uint leaf_count CYLACC_GPU_ZERO;
    uint res[3] CYLACC_GPU_ZERO;
    uint ref_count CYLACC_GPU_ZERO;
}
CYLACC_GPU_RECORD_END(GridHeader, 64);

CYLACC_GPU_RECORD(GridTopCell) {
    uint leaf_offset CYLACC_GPU_ZERO;
    uint res[3] CYLACC_GPU_ZERO;  // all zero: the top cell references nothing
}
CYLACC_GPU_RECORD_END(GridTopCell, 16);

CYLACC_GPU_RECORD(GridLeaf) {
    uint start CYLACC_GPU_ZERO;
    uint end CYLACC_GPU_ZERO;
}
CYLACC_GPU_RECORD_END(GridLeaf, 8);

CYLACC_GPU_CONST(uint, kNoGridLeaf, 0xffffffffu);

// Continuous top-grid coordinate of grid coordinate `c` along `axis`: cell i covers [i, i+1).
CYLACC_GPU_FN float grid_top_coordinate(GridHeader h, int axis, float c) {
    CYLACC_GPU_PRECISE float t = (c - h.lo[axis]) * h.scale[axis];
    return t;
}

// The cell a continuous coordinate falls in, clamped to [0, res-1]; NaN gives 0.
CYLACC_GPU_FN uint grid_cell_coord(float t, uint res) {
    if (!(t > 0.0f)) return 0u;
    if (t >= float(res)) return res - 1u;
    uint i = uint(t);
    return i < res ? i : res - 1u;
}

// The second-level cell inside top cell `top_coord` (whose resolution along this axis is
// `sub_res`) of continuous top coordinate t; t outside the top cell clamps to its border.
CYLACC_GPU_FN uint grid_sub_cell_coord(float t, uint top_coord, uint sub_res) {
    CYLACC_GPU_PRECISE float s = (t - float(top_coord)) * float(sub_res);
    return grid_cell_coord(s, sub_res);
}

// Wraps as u32 arithmetic does; the caller checks the result against the top cell count.
CYLACC_GPU_FN uint grid_top_index(GridHeader h, const uint i[3]) {
    return (i[2] * h.res[1] + i[1]) * h.res[0] + i[0];
}

// In 64 bits, so that a hostile leaf_offset or resolution cannot wrap back into range.
CYLACC_GPU_FN uint64_t grid_leaf_index(GridTopCell t, const uint j[3]) {
    return uint64_t(t.leaf_offset) + (uint64_t(j[2]) * uint64_t(t.res[1]) + uint64_t(j[1])) * uint64_t(t.res[0]) +
           uint64_t(j[0]);
}

// Where a grid coordinate lies in the top grid: the index of its top cell (kNoGridLeaf when it is
// outside the domain, or NaN, or the grid has no cells along an axis), that cell's coordinates
// and the continuous top coordinates the second level is found from.
struct GridTopPoint {
    uint index;
    uint i[3];
    float t[3];
};

CYLACC_GPU_FN GridTopPoint grid_top_point(GridHeader h, vec3 c) {
    GridTopPoint p CYLACC_GPU_ZERO;
    p.index = kNoGridLeaf;
    for (int a = 0; a < 3; ++a) {
        if (!(c[a] >= h.lo[a] && c[a] <= h.hi[a]) || h.res[a] == 0u) return p;
        p.t[a] = grid_top_coordinate(h, a, c[a]);
        p.i[a] = grid_cell_coord(p.t[a], h.res[a]);
    }
    p.index = grid_top_index(h, p.i);
    return p;
}

// The leaf holding the point inside its top cell `top`, or 2^64 − 1, past every leaf, when the
// top cell is empty.
CYLACC_GPU_FN uint64_t grid_leaf_in_top_cell(GridTopPoint p, GridTopCell top) {
    if (top.res[0] == 0u || top.res[1] == 0u || top.res[2] == 0u) return ~uint64_t(0);
    uint j[3];
    for (int a = 0; a < 3; ++a) j[a] = grid_sub_cell_coord(p.t[a], p.i[a], top.res[a]);
    return grid_leaf_index(top, j);
}

CYLACC_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(offsetof(cylacc::gpu::GridHeader, space) == 12 && offsetof(cylacc::gpu::GridHeader, hi) == 16 &&
              offsetof(cylacc::gpu::GridHeader, scale) == 32 && offsetof(cylacc::gpu::GridHeader, res) == 48 &&
              offsetof(cylacc::gpu::GridHeader, ref_count) == 60 && offsetof(cylacc::gpu::GridTopCell, res) == 4,
              "the row maps above");

namespace cylacc {

using gpu::grid_cell_coord;
using gpu::grid_leaf_in_top_cell;
using gpu::grid_leaf_index;
using gpu::grid_sub_cell_coord;
using gpu::grid_top_point;
using gpu::GridTopPoint;
using gpu::grid_top_coordinate;
using gpu::grid_top_index;
using gpu::GridHeader;
using gpu::GridLeaf;
using gpu::GridTopCell;
using gpu::kNoGridLeaf;

// A non-owning view; it may point into a memory-mapped archive.
struct GridView {
    GridHeader header;
    std::span<const GridTopCell> top;
    std::span<const GridLeaf> leaves;
    std::span<const std::uint32_t> refs;
};

// The leaf holding grid coordinate `c`, or kNoGridLeaf when c is outside the domain (or NaN),
// its top cell is empty, or the view is inconsistent (hostile input: indices out of range).
inline std::uint32_t grid_find_leaf(const GridView& g, Vec3f c) {
    const GridTopPoint p = grid_top_point(g.header, c);
    if (p.index >= g.top.size()) return kNoGridLeaf;
    const std::uint64_t leaf = grid_leaf_in_top_cell(p, g.top[p.index]);
    return leaf < g.leaves.size() ? static_cast<std::uint32_t>(leaf) : kNoGridLeaf;
}

}  // namespace cylacc
#endif

#endif  // CYLACC_FORMAT_GRID_LAYOUT_H
