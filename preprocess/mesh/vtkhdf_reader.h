#pragma once
// VTK's HDF5 format (.vtkhdf, .hdf; "VTKHDF File Format" in VTK's documentation), version 1
// and 2, of type UnstructuredGrid: the group /VTKHDF with Points, Connectivity, Offsets,
// Types, NumberOfPoints/Cells/ConnectivityIds (one per partition; partitions are merged, their
// points kept apart), PointData and CellData. A transient file (/VTKHDF/Steps: NSteps or
// NumberOfSteps, Values, PartOffsets, NumberOfParts, PointOffsets, CellOffsets,
// ConnectivityIdOffsets, PointDataOffsets, CellDataOffsets) becomes a series whose frames are
// read from the file when asked (ReadOptions::lazy_frames). Every step must have the geometry
// of the first: steps that share it by their offsets (the mesh written once, as vtkHDFWriter
// does for a static mesh) are taken as they are, others are read and compared, as .pvd frames
// are; a mesh that moves or changes is refused.
//
// Floating-point arrays of 1, 3, 6 or 9 components become fields of that many components
// (cell arrays cell-centred); integer arrays (ids) and other component counts are skipped.
// A cell array whose name a point array already has is called "<name>_cell".
#include <filesystem>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/mesh/mesh_reader.h"

namespace cylacc {

// Does not run check_mesh (read_mesh does). Throws InputError(path, ...).
HexMesh read_vtkhdf(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace cylacc
