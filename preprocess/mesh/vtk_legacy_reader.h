#pragma once
// Legacy VTK (.vtk) unstructured grids ("VTK User's Guide", simple legacy formats):
// ASCII or BINARY (big-endian), file versions 2.x-4.x with `CELLS n size` holding counts inline
// and 5.1 with `CELLS` followed by OFFSETS and CONNECTIVITY arrays. POINT_DATA SCALARS and FIELD
// arrays of float/double become fields (VECTORS and 3-component arrays their magnitude, see
// ReadOptions); every other attribute (NORMALS, TENSORS, CELL_DATA, LOOKUP_TABLE, METADATA ...)
// is skipped by its size. `long` is taken as 8 bytes, as VTK writes it on 64-bit Linux.
//
// The whole file is parsed when opened: legacy files have no index to seek a field by.
#include <filesystem>
#include <memory>

#include "preprocess/mesh/mesh_file.h"

namespace cylacc {

std::unique_ptr<MeshFile> open_vtk_legacy(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace cylacc
