#pragma once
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
// Builder and query therefore call the same functions, in float32, in the same order; the
// shaders must do the same (no fused multiply-add in grid_top_coordinate).
#include <cstddef>
#include <cstdint>
#include <span>

#include "format/vec3.h"

namespace cylacc {

enum class StructureSpace : std::uint32_t {
    kCartesian = 0,    // grid coordinates are the axis-frame position (x, y, z)
    kCylindrical = 1,  // grid coordinates are (r, θ, h) from to_cylindrical
};

struct GridHeader {
    Vec3f lo;
    std::uint32_t space = 0;  // StructureSpace
    Vec3f hi;
    std::uint32_t top_cell_count = 0;
    Vec3f scale;
    std::uint32_t leaf_count = 0;
    std::uint32_t res[3] = {0, 0, 0};
    std::uint32_t ref_count = 0;
};
static_assert(sizeof(GridHeader) == 64);
static_assert(offsetof(GridHeader, space) == 12);
static_assert(offsetof(GridHeader, hi) == 16);
static_assert(offsetof(GridHeader, scale) == 32);
static_assert(offsetof(GridHeader, res) == 48);
static_assert(offsetof(GridHeader, ref_count) == 60);

struct GridTopCell {
    std::uint32_t leaf_offset = 0;
    std::uint32_t res[3] = {0, 0, 0};  // all zero: the top cell references nothing
};
static_assert(sizeof(GridTopCell) == 16);

struct GridLeaf {
    std::uint32_t start = 0, end = 0;
};
static_assert(sizeof(GridLeaf) == 8);

// A non-owning view; it may point into a memory-mapped archive.
struct GridView {
    GridHeader header;
    std::span<const GridTopCell> top;
    std::span<const GridLeaf> leaves;
    std::span<const std::uint32_t> refs;
};

// Continuous top-grid coordinate of grid coordinate `c` along `axis`: cell i covers [i, i+1).
inline float grid_top_coordinate(const GridHeader& h, int axis, float c) {
    return (c - h.lo[axis]) * h.scale[axis];
}

// The cell a continuous coordinate falls in, clamped to [0, res-1]; NaN gives 0.
inline std::uint32_t grid_cell_coord(float t, std::uint32_t res) {
    if (!(t > 0.0f)) return 0;
    if (t >= static_cast<float>(res)) return res - 1;
    const auto i = static_cast<std::uint32_t>(t);
    return i < res ? i : res - 1;
}

// The second-level cell inside top cell `top_coord` (whose resolution along this axis is
// `sub_res`) of continuous top coordinate t; t outside the top cell clamps to its border.
inline std::uint32_t grid_sub_cell_coord(float t, std::uint32_t top_coord, std::uint32_t sub_res) {
    return grid_cell_coord((t - static_cast<float>(top_coord)) * static_cast<float>(sub_res), sub_res);
}

inline std::uint32_t grid_top_index(const GridHeader& h, const std::uint32_t i[3]) {
    return (i[2] * h.res[1] + i[1]) * h.res[0] + i[0];
}
inline std::uint32_t grid_leaf_index(const GridTopCell& t, const std::uint32_t j[3]) {
    return t.leaf_offset + (j[2] * t.res[1] + j[1]) * t.res[0] + j[0];
}

inline constexpr std::uint32_t kNoGridLeaf = 0xffffffffu;

// The leaf holding grid coordinate `c`, or kNoGridLeaf when c is outside the domain (or NaN),
// its top cell is empty, or the view is inconsistent (hostile input: indices out of range).
inline std::uint32_t grid_find_leaf(const GridView& g, Vec3f c) {
    const GridHeader& h = g.header;
    std::uint32_t i[3];
    float t[3];
    for (int a = 0; a < 3; ++a) {
        if (!(c[a] >= h.lo[a] && c[a] <= h.hi[a]) || h.res[a] == 0) return kNoGridLeaf;
        t[a] = grid_top_coordinate(h, a, c[a]);
        i[a] = grid_cell_coord(t[a], h.res[a]);
    }
    const std::uint32_t ti = grid_top_index(h, i);
    if (ti >= g.top.size()) return kNoGridLeaf;
    const GridTopCell& top = g.top[ti];
    if (top.res[0] == 0 || top.res[1] == 0 || top.res[2] == 0) return kNoGridLeaf;
    std::uint32_t j[3];
    for (int a = 0; a < 3; ++a) j[a] = grid_sub_cell_coord(t[a], i[a], top.res[a]);
    const std::uint64_t leaf = top.leaf_offset +
        (static_cast<std::uint64_t>(j[2]) * top.res[1] + j[1]) * top.res[0] + j[0];
    return leaf < g.leaves.size() ? static_cast<std::uint32_t>(leaf) : kNoGridLeaf;
}

}  // namespace cylacc
