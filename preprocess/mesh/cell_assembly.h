#pragma once
// Turning the cell arrays every VTK unstructured grid stores (types, offsets, connectivity)
// into hexahedra: VTK_HEXAHEDRON taken as is, VTK_VOXEL reordered, anything else rejected with
// a count per type or, with skip_non_hex, dropped and counted.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/mesh/mesh_reader.h"

namespace cylacc {

struct CellArrays {
    std::vector<std::int64_t> types;
    // Cell i uses connectivity[ends[i-1], ends[i]) with ends[-1] taken as 0: the VTU
    // `offsets` array, or a legacy OFFSETS array without its leading 0.
    std::vector<std::int64_t> ends;
    std::vector<std::int64_t> connectivity;
};

// Fills mesh.hexes, mesh.input_cell_types and mesh.skipped_cells. Throws InputError(subject, ...)
// on inconsistent arrays, out-of-range point indices, unknown types, or (without skip_non_hex)
// any cell that is not a hexahedron.
void assemble_cells(const CellArrays& cells, std::size_t point_count, const ReadOptions& options,
                    const std::string& subject, HexMesh& mesh);

}  // namespace cylacc
