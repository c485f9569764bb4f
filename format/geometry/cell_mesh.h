#pragma once
// The geometry as the archive stores it and every point query reads it: float32 positions in
// the axis frame and hexahedra in VTK order. Point location, bounds and the shaders all work
// on these positions, so the cell a query tests is exactly the cell the GPU tests.
#include <span>
#include <vector>

#include "format/geometry/axis_frame.h"
#include "format/geometry/gpu_mesh.h"  // the layouts the shaders read
#include "format/geometry/hex.h"
#include "format/geometry/vec3.h"

namespace cylacc {

// A non-owning view; it may point into a memory-mapped archive.
struct CellMeshView {
    AxisFrame frame;
    std::span<const Vec3f> positions;
    std::span<const Hex> hexes;
};

struct CellMesh {
    AxisFrame frame;
    std::vector<Vec3f> positions;
    std::vector<Hex> hexes;

    CellMeshView view() const { return {frame, positions, hexes}; }
    friend bool operator==(const CellMesh&, const CellMesh&) = default;
};

}  // namespace cylacc
