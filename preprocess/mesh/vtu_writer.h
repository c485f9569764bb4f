#pragma once
// Writing a HexMesh as a VTK XML UnstructuredGrid (.vtu) that ParaView and VTK open: one
// piece, every array in the appended section as raw binary (little-endian, UInt64 headers),
// optionally vtkZLibDataCompressor blocks. Points are Float64, connectivity and offsets Int32
// when they fit (Int64 otherwise), types UInt8 (all VTK_HEXAHEDRON), one Float32 point array
// per field holding the chosen frame, and the frame's time as FieldData "TimeValue" (the name
// ParaView reads) when the mesh has frame times.
//
// The file appears atomically (format/common/atomic_file.h): a reader sees the old file or the new.
#include <cstddef>
#include <filesystem>

#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct VtuWriteOptions {
    bool compress = false;          // zlib blocks; smaller, but ~5x slower to write
    int compression_level = 1;      // zlib level; above 1 gains little on float data
    std::size_t frame = 0;          // which frame of every field to write
    // Uncompressed size of a zlib block. VTK writes 32 KiB; larger blocks cost readers nothing
    // and compress slightly better.
    std::size_t block_size = std::size_t{1} << 20;
};

// Throws InputError(path, ...) if the file cannot be written or `frame` is past a field's end.
void write_vtu(const HexMesh& mesh, const std::filesystem::path& path, const VtuWriteOptions& options = {});

}  // namespace cylacc
