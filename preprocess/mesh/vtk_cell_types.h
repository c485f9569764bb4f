#pragma once
// Names of the VTK cell type ids (vtkCellType.h), for error messages and reports.
#include <string>

namespace cylacc {

// "VTK_TETRA" for 10; an empty string for an id VTK does not define.
std::string vtk_cell_type_name(long long type);

// "2 VTK_TETRA (10)" style description of `count` cells of type `type`.
std::string describe_vtk_cells(long long type, unsigned long long count);

}  // namespace cylacc
