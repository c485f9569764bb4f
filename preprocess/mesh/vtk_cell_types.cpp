#include "preprocess/mesh/vtk_cell_types.h"

#include <utility>

namespace cylacc {
namespace {

// vtkCellType.h of VTK 9; the gaps (17-20, 38-40, 43-50, 52-59, 61-67) are unused there.
constexpr std::pair<int, const char*> kNames[] = {
    {0, "VTK_EMPTY_CELL"}, {1, "VTK_VERTEX"}, {2, "VTK_POLY_VERTEX"}, {3, "VTK_LINE"},
    {4, "VTK_POLY_LINE"}, {5, "VTK_TRIANGLE"}, {6, "VTK_TRIANGLE_STRIP"}, {7, "VTK_POLYGON"},
    {8, "VTK_PIXEL"}, {9, "VTK_QUAD"}, {10, "VTK_TETRA"}, {11, "VTK_VOXEL"},
    {12, "VTK_HEXAHEDRON"}, {13, "VTK_WEDGE"}, {14, "VTK_PYRAMID"}, {15, "VTK_PENTAGONAL_PRISM"},
    {16, "VTK_HEXAGONAL_PRISM"}, {21, "VTK_QUADRATIC_EDGE"}, {22, "VTK_QUADRATIC_TRIANGLE"},
    {23, "VTK_QUADRATIC_QUAD"}, {24, "VTK_QUADRATIC_TETRA"}, {25, "VTK_QUADRATIC_HEXAHEDRON"},
    {26, "VTK_QUADRATIC_WEDGE"}, {27, "VTK_QUADRATIC_PYRAMID"}, {28, "VTK_BIQUADRATIC_QUAD"},
    {29, "VTK_TRIQUADRATIC_HEXAHEDRON"}, {30, "VTK_QUADRATIC_LINEAR_QUAD"},
    {31, "VTK_QUADRATIC_LINEAR_WEDGE"}, {32, "VTK_BIQUADRATIC_QUADRATIC_WEDGE"},
    {33, "VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON"}, {34, "VTK_BIQUADRATIC_TRIANGLE"},
    {35, "VTK_CUBIC_LINE"}, {36, "VTK_QUADRATIC_POLYGON"}, {37, "VTK_TRIQUADRATIC_PYRAMID"},
    {41, "VTK_CONVEX_POINT_SET"}, {42, "VTK_POLYHEDRON"}, {51, "VTK_PARAMETRIC_CURVE"},
    {60, "VTK_HIGHER_ORDER_EDGE"}, {68, "VTK_LAGRANGE_CURVE"}, {69, "VTK_LAGRANGE_TRIANGLE"},
    {70, "VTK_LAGRANGE_QUADRILATERAL"}, {71, "VTK_LAGRANGE_TETRAHEDRON"},
    {72, "VTK_LAGRANGE_HEXAHEDRON"}, {73, "VTK_LAGRANGE_WEDGE"}, {74, "VTK_LAGRANGE_PYRAMID"},
    {75, "VTK_BEZIER_CURVE"}, {76, "VTK_BEZIER_TRIANGLE"}, {77, "VTK_BEZIER_QUADRILATERAL"},
    {78, "VTK_BEZIER_TETRAHEDRON"}, {79, "VTK_BEZIER_HEXAHEDRON"}, {80, "VTK_BEZIER_WEDGE"},
    {81, "VTK_BEZIER_PYRAMID"},
};

}  // namespace

std::string vtk_cell_type_name(long long type) {
    for (const auto& [id, name] : kNames)
        if (id == type) return name;
    return {};
}

std::string describe_vtk_cells(long long type, unsigned long long count) {
    std::string name = vtk_cell_type_name(type);
    if (name.empty()) name = "unknown cell type";
    return std::to_string(count) + " " + name + " (" + std::to_string(type) + ")";
}

}  // namespace cylacc
