#pragma once
// Cells that float32 storage changes: the archive stores positions in the axis frame rounded to
// float32 (make_cell_mesh), whose spacing is 2⁻²⁴ of a coordinate (7.5·10⁻⁹ m at 0.1 m). A
// cell much thinner than that near a wall, far from the frame's origin, loses its geometry:
// its corners round onto each other (it collapses) or across each other (it folds). The bake
// compares each cell as stored with the same cell in double (the input's coordinates taken into
// the same frame without rounding) and reports those whose class got worse; `--strict` refuses
// to store them.
#include <cstddef>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/geometry/axis_frame.h"
#include "format/geometry/cell_bounds.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct StorageRounding {
    std::size_t cells = 0;          // cells with either change below (each counted once)
    std::size_t collapsed = 0;      // not degenerate in double, degenerate as stored
    std::size_t validity_lost = 0;  // certified valid in double, not as stored (invalid or undecided)
    std::vector<std::size_t> examples;  // a few such cells, ascending (each thread's first)
    static constexpr std::size_t kMaxExamples = 8;

    nlohmann::json to_json() const;
    // "N cells collapse (a) or lose validity (b) in float32 storage, e.g. cells i, j" or "".
    std::string summary() const;
};

// `stored_bounds` are compute_stored_bounds of `mesh`'s cells as stored in `frame` (float32, in
// order): their kCellInverted and kCellDegenerate flags are the stored cells' classes, so only
// the flagged cells are classed again, in double.
StorageRounding check_storage_rounding(const HexMesh& mesh, const AxisFrame& frame,
                                       std::span<const CellBounds<float>> stored_bounds, unsigned threads = 0);

}  // namespace cylacc
