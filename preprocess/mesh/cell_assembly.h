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

// The input index of every cell assemble_cells keeps (a hexahedron or a voxel), in order.
std::vector<std::size_t> kept_cell_indices(const std::vector<std::int64_t>& types);

// `values` (`components` per input cell, adjacent) reduced to the cells in `kept`; throws
// InputError(subject, ...) naming `name` unless it holds one tuple per input cell.
std::vector<float> gather_cell_values(const std::vector<float>& values, const std::vector<std::size_t>& kept,
                                      std::size_t input_cells, std::uint32_t components, const std::string& name,
                                      const std::string& subject);

// Why a reader does not read a cell array as a field, or empty when it does: integer arrays
// (cell ids, region numbers) and component counts other than 1, 3, 6 and 9.
std::string unreadable_array_reason(bool integer, std::uint64_t components);

// Why a reader does not read a point array as a field, or empty when it does: point arrays are
// read as scalars, and 3-component ones as their magnitude when `vector_magnitudes` is set.
std::string unreadable_point_array_reason(bool integer, std::uint64_t components, bool vector_magnitudes);

// The field name of cell array `name`: the name itself, or "<name>_cell" when a point field
// already has it (foamToVTK writes p and U both at the points and at the cells).
std::string cell_field_name(const std::string& name, const std::vector<std::string>& taken);

}  // namespace cylacc
