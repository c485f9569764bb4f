#pragma once
// What `cylacc-bake INPUT --dry-run` reports about a mesh before anything is built: sizes,
// extent, the cell types the file held, and the cells that make cylindrical bounds hard
// (on the axis, across the θ seam, inverted or degenerate).
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/geometry/axis_frame.h"
#include "format/geometry/cell_bounds.h"
#include "preprocess/bounds/storage_rounding.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct MeshStatistics {
    std::string name;
    std::size_t vertices = 0;
    std::size_t unused_vertices = 0;  // referenced by no cell; the bake drops them
    std::size_t hexahedra = 0;
    AabbD world_bounds;               // world coordinates
    CylBoxD cylindrical_extent;       // over all cells, in the axis frame
    std::map<int, std::size_t> input_cell_types;
    std::size_t skipped_cells = 0;
    std::size_t inverted_cells = 0;   // not certified valid (kCellInverted): invalid + undecided
    std::size_t valid_cells = 0;      // the three validity classes (preprocess/bounds/cell_validity.h)
    std::size_t invalid_cells = 0;
    std::size_t undecided_cells = 0;
    std::size_t nine_point_only = 0;  // valid by the corners-and-centre test, not certified valid
    StorageRounding storage_rounding;  // cells that float32 storage collapses or folds
    std::size_t degenerate_cells = 0;
    std::size_t axis_cells = 0;       // kCellOnAxis
    std::size_t seam_cells = 0;       // kCellCrossesSeam, once θ = 0 is placed as the bake places it
    double seam_turn = 0;             // radians the bake turns θ = 0 by (preprocess/bounds/seam_placement.h)
    struct FieldInfo {
        std::string name;
        std::size_t frames = 0;
        bool per_cell = false;
        std::uint32_t components = 1;
    };
    std::vector<FieldInfo> fields;
    std::vector<DeclaredPeriodicity> periodicity;  // as the input declares it (CGNS Periodic_t)
    std::vector<SkippedArray> skipped_arrays;  // input arrays not read as fields, and why
    double seconds = 0;               // time to compute these statistics (bounds included)
};

MeshStatistics compute_mesh_statistics(const HexMesh& mesh, const AxisFrame& frame);

nlohmann::json to_json(const MeshStatistics& stats);
std::string to_text(const MeshStatistics& stats);

}  // namespace cylacc
