// The cell_neighbours section and the hinted walk's constants, one definition for C++ and GLSL
// (format/geometry/gpu_shared.h gives the rules).
//
//   cell_neighbours  6 × u32 per cell: entry 6·c + f is the cell across face f of cell c, or
//                    kNoCell where no single cell shares that face (the boundary, a face split by
//                    hanging nodes, an interface between non-conforming blocks)
//
// Faces are numbered as kHexFaces of format/geometry/hex.h numbers them, by the parametric
// coordinate that leaves the cell through them:
//   0: w = 0   1: w = 1   2: v = 0   3: v = 1   4: u = 0   5: u = 1
// Two cells are neighbours across a face when the face's four vertex indices are the same set
// in both and in no third cell (preprocess/mesh/face_neighbours.h builds the section).
#ifndef CYLACC_FORMAT_CELL_NEIGHBOURS_H
#define CYLACC_FORMAT_CELL_NEIGHBOURS_H

#include "format/geometry/gpu_mesh.h"

CYLACC_GPU_NAMESPACE_BEGIN

CYLACC_GPU_CONST(uint, kHexFaceCount, 6u);
// The walk's answers besides a face number (format/geometry/hinted_walk.glsl).
CYLACC_GPU_CONST(uint, kWalkInside, 6u);  // the cell contains the point
CYLACC_GPU_CONST(uint, kWalkLost, 7u);    // no exit face is known: a bad index, or Newton gave up inside the cube
// Cells a walk tests before it gives up and the structure answers: consecutive samples of a
// ray lie in the same or an adjacent cell, so most walks end at the first or second cell; a
// few more steps catch a sample that crossed an edge or a corner.
CYLACC_GPU_CONST(uint, kWalkMaxCells, 4u);
// Cells a stride (format/geometry/hinted_walk.glsl's walk_stride) crosses at most along each
// parametric axis before the walk tests one: a step of the paper's sampling distance crosses up
// to two or three cells in the pump's boundary layers.
CYLACC_GPU_CONST(int, kWalkMaxStride, 3);
// Estimates (and strides) a walk makes before its first test.
CYLACC_GPU_CONST(uint, kWalkMaxEstimates, 3u);

// Whole cells a linear estimate e of one parametric coordinate lies beyond [0, 1]: e in [1, 2) is
// 1, [−1, 0) is −1, and so on, at most kWalkMaxStride either way; 0 for a NaN. Comparisons only,
// so that C++ and GLSL agree without a floor and a float-to-int conversion of a huge value.
CYLACC_GPU_FN int stride_cells(float e) {
    int n = 0;
    while (n < kWalkMaxStride && e >= float(n + 1)) ++n;
    while (n > -kWalkMaxStride && e < float(n)) --n;
    return n;
}

// The face a point lies beyond, from the predicate's iterate on an outside verdict: the one whose
// coordinate lies furthest outside [0, 1] (ties: the lower face number); kWalkLost when the
// iterate is inside the unit cube, where Newton gave up without a direction.
CYLACC_GPU_FN uint hex_exit_face(vec3 uvw) {
    float worst = 0.0f;
    uint face = kWalkLost;
    CYLACC_GPU_PRECISE float beyond[6] = {-uvw.z, uvw.z - 1.0f, -uvw.y, uvw.y - 1.0f, -uvw.x, uvw.x - 1.0f};
    for (uint f = 0u; f < kHexFaceCount; ++f) {
        if (beyond[f] > worst) {
            worst = beyond[f];
            face = f;
        }
    }
    return face;
}

CYLACC_GPU_NAMESPACE_END

#ifdef __cplusplus
#include <array>
#include <cstdint>
#include <span>

namespace cylacc {

using gpu::kHexFaceCount;
using gpu::kNoCell;
using gpu::kWalkInside;
using gpu::kWalkLost;
using gpu::kWalkMaxCells;
using gpu::kWalkMaxStride;
using gpu::kWalkMaxEstimates;
using gpu::stride_cells;

// One cell's row of the section (its element: stride 24).
using CellNeighbourRow = std::array<std::uint32_t, 6>;
static_assert(sizeof(CellNeighbourRow) == 24);

// The rows as the walk reads them: entry 6·c + f (rows are contiguous, without padding).
inline std::span<const std::uint32_t> flat_neighbours(std::span<const CellNeighbourRow> rows) {
    return {rows.empty() ? nullptr : rows.front().data(), rows.size() * kHexFaceCount};
}

}  // namespace cylacc
#endif

#endif  // CYLACC_FORMAT_CELL_NEIGHBOURS_H
