#pragma once
// The paper's rows (Table 2 for the grids, Table 3 for the BVHs) for one built structure, for
// `cylacc-bake --stats` and the build benchmark: resolution, references per grid cell,
// counts, memory, tree levels, surface area of the bounding volumes, build time.
#include <array>
#include <cstdint>
#include <ostream>
#include <span>

#include <nlohmann/json.hpp>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/grid_layout.h"
#include "format/archive/structure_kind.h"
#include "preprocess/structures/bvh.h"
#include "preprocess/structures/two_level_grid.h"

namespace cylacc {

struct StructureStats {
    StructureKind kind = StructureKind::cart_grid;
    std::uint64_t cells = 0;  // mesh cells
    double build_seconds = 0.0;
    std::uint64_t structure_bytes = 0;
    std::uint64_t mesh_bytes = 0;   // positions and hexahedra as the archive stores them
    double bounds_area = 0.0;       // total surface area of the cells' bounding volumes in this space
    double hex_area = 0.0;          // total surface area of the hexahedra themselves (0: not computed)

    // Grids (Table 2).
    std::array<std::uint32_t, 3> top_resolution{0, 0, 0};
    std::uint64_t top_cells = 0, nonempty_top_cells = 0;
    std::uint64_t grid_cells = 0;  // leaves of the second level
    std::uint32_t refs_per_cell_min = 0, refs_per_cell_max = 0;
    double refs_per_cell_mean = 0.0;
    std::uint64_t references = 0;  // "number of hexahedra in total"

    // BVHs (Table 3).
    std::uint32_t tree_levels = 0;
    std::uint64_t nodes = 0, leaves = 0;
    std::uint64_t bounding_volumes = 0;  // leaf references: cells plus seam duplicates

    // "cartesian_grid", "cylindrical_grid", "cartesian_bvh", "cylindrical_bvh": the paper's rows
    // are labelled by the kinds' keys.
    const char* name() const { return structure_key(kind); }
    bool is_grid() const { return cylacc::is_grid(kind); }
    double structure_mib() const { return static_cast<double>(structure_bytes) / (1024.0 * 1024.0); }
    double total_mib() const { return static_cast<double>(structure_bytes + mesh_bytes) / (1024.0 * 1024.0); }
    nlohmann::json to_json() const;
};

// The rows of a grid or BVH built over `bounds` of `mesh`; the kind follows from its space.
StructureStats grid_stats(const TwoLevelGrid& grid, const CellMeshView& mesh,
                          std::span<const CellBounds<float>> bounds);
StructureStats bvh_stats(const Bvh& bvh, const CellMeshView& mesh, std::span<const CellBounds<float>> bounds);

// Σ over cells of the surface area of their bounding volumes (both halves of a seam-split cell).
double bounds_surface_area(std::span<const CellBounds<float>> bounds, StructureSpace space);
// Σ over cells of their six faces' areas, each bilinear face as four triangles about its centre.
double hex_surface_area(const CellMeshView& mesh);

// The rows side by side, one column per structure, as in the paper's tables.
void print_stats_table(std::ostream& os, std::span<const StructureStats> stats);

}  // namespace cylacc
