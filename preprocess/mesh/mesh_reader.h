#pragma once
// Reading a hexahedral mesh from VTK files: legacy `.vtk` (unstructured grid, ASCII or binary,
// file versions 2.x-5.1), XML `.vtu` (ascii, inline base64, appended raw or base64, zlib
// compressed) and `.pvd` time series of such files, VTK's HDF5 format `.vtkhdf` (static or
// transient) and CGNS `.cgns` (structured and unstructured zones, time series). See docs in the
// readers' headers for what each accepts; every malformed or hostile file ends in one InputError
// naming the file.
//
// Point arrays of .vtk/.vtu/.pvd: a 1-component Float32/Float64 array becomes a field of the same name; a
// 3-component one (velocity, say) becomes the field "<name>_magnitude" when
// `vector_magnitudes` is set, or with `point_vectors` the 3-component field "<name>" (its parts
// are chosen at render time); others are skipped. Cell arrays of 1, 3, 6 or 9 float components
// become cell fields. Arrays not read are listed in HexMesh::skipped_arrays with the reason.
// The .vtkhdf and .cgns readers hand their point and cell arrays over as they are, with their
// centre (vertex or cell) and component count (1, 3, 6 or 9).
#include <filesystem>

#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct ReadOptions {
    // Drop cells that are not hexahedra or voxels (counted in HexMesh::skipped_cells) instead
    // of rejecting the file.
    bool skip_non_hex = false;
    // Turn 3-component point arrays into "<name>_magnitude" scalar fields.
    bool vector_magnitudes = true;
    // Keep 3-component point arrays as vectors, "<name>" with 3 components stored once, instead
    // of their magnitude.
    bool point_vectors = false;
    // For .pvd series, read a frame's values from its file when asked (Field::read) instead of
    // holding every frame of every field in memory; the frame files must then stay in place.
    bool lazy_frames = true;
};

// Dispatches on the extension (.vtk, .vtu, .pvd, .vtkhdf, .hdf, .cgns; case-insensitive) and runs check_mesh on the
// result. Throws InputError(path, problem) for anything it cannot read.
HexMesh read_mesh(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace cylacc
