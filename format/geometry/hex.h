#pragma once
// The cell type of cylacc: a hexahedron given by eight vertex indices in VTK_HEXAHEDRON order,
// 0-3 the bottom quad and 4-7 the top quad, vertex i+4 above vertex i:
//
//        7-------6
//       /|      /|        w
//      4-------5 |        |  v
//      | 3-----|-2        | /
//      |/      |/         |/
//      0-------1          +---- u
//
// Corner i sits at parametric (u,v,w) = kHexCornerUvw[i] of the trilinear map.
#include <array>
#include <cstdint>

namespace cylacc {

using Hex = std::array<std::uint32_t, 8>;
static_assert(sizeof(Hex) == 32);

inline constexpr std::array<std::array<int, 3>, 8> kHexCornerUvw = {{
    {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
}};

// The 12 edges and the 6 faces (corners listed counter-clockwise seen from outside the cell).
inline constexpr std::array<std::array<int, 2>, 12> kHexEdges = {{
    {0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7},
}};
inline constexpr std::array<std::array<int, 4>, 6> kHexFaces = {{
    {0, 3, 2, 1},  // w = 0
    {4, 5, 6, 7},  // w = 1
    {0, 1, 5, 4},  // v = 0
    {2, 3, 7, 6},  // v = 1
    {0, 4, 7, 3},  // u = 0
    {1, 2, 6, 5},  // u = 1
}};

}  // namespace cylacc
