#pragma once
// What a part builder hands back: the mesh, and per vertex a wall factor (0 on a wall, rising
// to 1 a boundary-layer thickness away) that the fields use to slow the flow near walls.
#include <functional>
#include <vector>

#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct PartGeometry {
    HexMesh mesh;
    std::vector<float> wall;
};

// A slice [begin, begin + length] of the caller's progress range.
struct ProgressSlice {
    const std::function<void(double)>* callback = nullptr;
    double begin = 0;
    double length = 1;

    void report(double fraction) const {
        if (callback && *callback) (*callback)(begin + length * fraction);
    }
};

}  // namespace cylacc
