#pragma once
// The cell_neighbours section (format/geometry/cell_neighbours.h): for each face of each cell, the
// one other cell whose face has the same four vertex indices. Faces are matched by vertex sets,
// not by positions, so a face split by hanging nodes (snappyHexMesh), an interface between
// blocks that do not share vertices, a degenerate face (a repeated vertex, as at an axis) and a
// face claimed by three or more cells get kNoCell: the walk then falls back to the structure,
// which costs time and never an answer.
#include <cstdint>
#include <span>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/cell_neighbours.h"

namespace cylacc {

// One row per cell, entry f the cell across face f, or kNoCell. Sorts the 6·N faces once:
// O(N log N) time, 24 bytes per face of scratch.
std::vector<CellNeighbourRow> compute_face_neighbours(const CellMeshView& mesh);

// Faces with a neighbour (each shared face counted once per side).
std::uint64_t count_linked_faces(std::span<const CellNeighbourRow> neighbours);

}  // namespace cylacc
