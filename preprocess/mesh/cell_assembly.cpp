#include "preprocess/mesh/cell_assembly.h"

#include <algorithm>
#include <array>
#include <limits>

#include "format/common/error.h"
#include "preprocess/mesh/vtk_cell_types.h"

namespace cylacc {
namespace {

// VTK_VOXEL numbers its corners in x-fastest lattice order, so the top and bottom quads are
// not cycles; hexahedron corner i is voxel corner kVoxelToHex[i].
constexpr int kVoxelToHex[8] = {0, 1, 3, 2, 4, 5, 7, 6};

}  // namespace

void assemble_cells(const CellArrays& cells, std::size_t point_count, const ReadOptions& options,
                    const std::string& subject, HexMesh& mesh) {
    const std::size_t n = cells.types.size();
    if (cells.ends.size() != n)
        throw InputError(subject, "the file has " + std::to_string(n) + " cell types but " +
                                      std::to_string(cells.ends.size()) + " cell offsets");
    if (point_count > std::numeric_limits<std::uint32_t>::max())
        throw InputError(subject, "the mesh has " + std::to_string(point_count) +
                                      " points, more than 32-bit vertex indices can address");
    const auto conn_size = static_cast<std::int64_t>(cells.connectivity.size());
    const auto points = static_cast<std::int64_t>(point_count);

    // Every VTK cell type id is below 128; counting in an array keeps the per-cell loop cheap.
    constexpr std::size_t kTypeIds = 128;
    std::array<bool, kTypeIds> known{};
    for (std::size_t t = 0; t < kTypeIds; ++t) known[t] = !vtk_cell_type_name(static_cast<long long>(t)).empty();
    std::array<std::size_t, kTypeIds> type_counts{};
    std::size_t hex_count = 0;
    std::int64_t begin = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t end = cells.ends[i];
        if (end < begin || end > conn_size)
            throw InputError(subject, "cell " + std::to_string(i) + " has offset " + std::to_string(end) +
                                          ", outside [" + std::to_string(begin) + ", " +
                                          std::to_string(conn_size) + "] (the connectivity has " +
                                          std::to_string(conn_size) + " entries)");
        const std::int64_t type = cells.types[i];
        if (type < 0 || type >= static_cast<std::int64_t>(kTypeIds) || !known[static_cast<std::size_t>(type)])
            throw InputError(subject, "cell " + std::to_string(i) + " has unknown VTK cell type " +
                                          std::to_string(type));
        ++type_counts[static_cast<std::size_t>(type)];
        if (type == kVtkHexahedron || type == kVtkVoxel) {
            if (end - begin != 8)
                throw InputError(subject, "cell " + std::to_string(i) + " is a " + vtk_cell_type_name(type) +
                                              " with " + std::to_string(end - begin) + " points, not 8");
            ++hex_count;
        }
        for (std::int64_t k = begin; k < end; ++k) {
            const std::int64_t v = cells.connectivity[static_cast<std::size_t>(k)];
            if (v < 0 || v >= points)
                throw InputError(subject, "cell " + std::to_string(i) + " refers to point " + std::to_string(v) +
                                              ", but the file has " + std::to_string(point_count) + " points");
        }
        begin = end;
    }
    if (begin != conn_size)
        throw InputError(subject, "the cells use " + std::to_string(begin) + " connectivity entries but the file has " +
                                      std::to_string(conn_size));

    std::map<int, std::size_t> counts;
    for (std::size_t t = 0; t < kTypeIds; ++t)
        if (type_counts[t] != 0) counts[static_cast<int>(t)] = type_counts[t];
    const std::size_t others = n - hex_count;
    if (others > 0 && !options.skip_non_hex) {
        std::string list;
        for (const auto& [type, count] : counts) {
            if (type == kVtkHexahedron || type == kVtkVoxel) continue;
            if (!list.empty()) list += ", ";
            list += describe_vtk_cells(type, count);
        }
        throw InputError(subject, std::to_string(others) + (others == 1 ? " cell is" : " cells are") +
                                      " not hexahedra: " + list + "; use --skip-non-hex to drop them");
    }

    mesh.hexes.clear();
    mesh.hexes.reserve(hex_count);
    begin = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t end = cells.ends[i];
        const std::int64_t type = cells.types[i];
        if (type == kVtkHexahedron || type == kVtkVoxel) {
            const std::int64_t* c = cells.connectivity.data() + begin;
            Hex h;
            for (int k = 0; k < 8; ++k)
                h[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(c[type == kVtkVoxel ? kVoxelToHex[k] : k]);
            mesh.hexes.push_back(h);
        }
        begin = end;
    }
    for (const auto& [type, count] : counts) mesh.input_cell_types[type] += count;
    mesh.skipped_cells = others;
}

std::vector<std::size_t> kept_cell_indices(const std::vector<std::int64_t>& types) {
    std::vector<std::size_t> kept;
    for (std::size_t i = 0; i < types.size(); ++i)
        if (types[i] == kVtkHexahedron || types[i] == kVtkVoxel) kept.push_back(i);
    return kept;
}

std::vector<float> gather_cell_values(const std::vector<float>& values, const std::vector<std::size_t>& kept,
                                      std::size_t input_cells, std::uint32_t components, const std::string& name,
                                      const std::string& subject) {
    if (values.size() != input_cells * components)
        throw InputError(subject, "cell array '" + name + "' has " + std::to_string(values.size() / components) +
                                      " values but the file has " + std::to_string(input_cells) + " cells");
    if (kept.size() == input_cells) return values;
    std::vector<float> out;
    out.reserve(kept.size() * components);
    for (std::size_t c : kept)
        out.insert(out.end(), values.begin() + static_cast<std::ptrdiff_t>(c * components),
                   values.begin() + static_cast<std::ptrdiff_t>((c + 1) * components));
    return out;
}

std::string unreadable_array_reason(bool integer, std::uint64_t components) {
    if (integer) return "integer values (ids or labels, not a field)";
    for (std::uint64_t n : {1, 3, 6, 9})
        if (components == n) return {};
    return std::to_string(components) + " components (a cell field has 1, 3, 6 or 9)";
}

std::string unreadable_point_array_reason(bool integer, std::uint64_t components, bool vector_magnitudes) {
    if (integer) return "integer values (ids or labels, not a field)";
    if (components == 1 || (components == 3 && vector_magnitudes)) return {};
    if (components == 3) return "a point vector, and vector magnitudes are off";
    return std::to_string(components) + " components (a point field has 1, or 3 read as its magnitude)";
}

std::string cell_field_name(const std::string& name, const std::vector<std::string>& taken) {
    std::string out = name;
    while (std::find(taken.begin(), taken.end(), out) != taken.end()) out += "_cell";
    return out;
}

}  // namespace cylacc
