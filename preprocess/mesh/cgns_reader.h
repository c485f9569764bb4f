#pragma once
// CGNS files (.cgns, HDF5 or ADF storage) through the CGNS library: the zones of the file's one
// base, merged into one mesh with their points kept apart.
//   Structured zones: each block of ni x nj x nk vertices becomes (ni-1)(nj-1)(nk-1) hexahedra,
//     i fastest, corners in VTK_HEXAHEDRON order, as vtkCGNSReader makes them.
//   Unstructured zones: the volume elements of every Elements_t section in element-number order
//     (HEXA_8 taken; other volume elements, MIXED sections included, rejected or with
//     skip_non_hex dropped, as the VTK readers do); face, edge and node sections (boundaries)
//     are not cells and are left out.
// FlowSolution_t at Vertex and CellCenter: RealSingle/RealDouble arrays become fields (cell
// solutions cell-centred), X/Y/Z triples of one name (VelocityX, VelocityY, VelocityZ) one
// 3-component field named without the letter, as vtkCGNSReader names them; integer arrays are
// skipped. Every zone must provide the same fields.
// Time series: BaseIterativeData's TimeValues with each zone's ZoneIterativeData
// FlowSolutionPointers naming the solution of each step; without them every solution is read
// as one frame. The periodic connections zones declare (Periodic_t) go to HexMesh::periodicity.
// One file per time step: a path whose file name has one '*' (rotor_*.cgns) reads the files
// it matches, ordered by the number the '*' stands for, as frames of one series over the mesh of
// the first. Solutions with rind planes or point lists are refused. Every frame is read at once.
#include <filesystem>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/mesh/mesh_reader.h"

namespace cylacc {

// Does not run check_mesh (read_mesh does). Throws InputError(path, ...).
HexMesh read_cgns(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace cylacc
