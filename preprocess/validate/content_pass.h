#pragma once
// cylacc-validate's content checks beyond what SceneArchive::open checks (which runs first and
// whose findings share the K0xx codes): what needs more than one section at a time.
//   K022  stored bounds equal those recomputed from the stored float32 mesh
//         (compute_stored_bounds is deterministic, so equal means bit-equal);
//   K050  every cell is reachable through every structure: a grid references it from some
//         leaf, a BVH holds it in a leaf reachable from the root;
//   K051  a BVH node's box contains its children's boxes, a leaf's box one box of each of its
//         cells (in the structure's space);
//   K052  the BVH is a tree: every node is reached exactly once from the root;
//   K049  the BVH's real depth is at most its header's and below the traversal limit;
//   K053  a grid leaf's references are strictly ascending (the grids answer the lowest
//         containing cell by stopping at the first hit);
//   K063  the cell_neighbours section equals the one recomputed from the hexes.
#include <vector>

#include "format/archive/archive_report.h"
#include "format/geometry/cell_bounds.h"
#include "format/archive/scene_archive.h"

namespace cylacc {

// Returns the bounds recomputed from the mesh (empty if the mesh could not be used), which
// the exact pass reuses.
std::vector<CellBounds<float>> check_content_deep(const SceneArchive& scene, ValidationReport& report,
                                                  unsigned threads = 0);

// The stored per-cell bounds as CellBounds: stored AABBs and cylindrical boxes where the
// archive has them, `recomputed` for what it does not store.
std::vector<CellBounds<float>> stored_cell_bounds(const SceneArchive& scene,
                                                  const std::vector<CellBounds<float>>& recomputed);

}  // namespace cylacc
