#pragma once
// Cells that float32 storage changes: the archive stores positions in the axis frame rounded to
// float32 (make_cell_mesh), whose spacing is 2⁻²⁴ of a coordinate (7.5·10⁻⁹ m at 0.1 m). A
// cell much thinner than that near a wall, far from the frame's origin, loses its geometry:
// its corners round onto each other (it collapses) or across each other (it folds). The bake
// compares each cell as stored with the same cell in double (the input's coordinates taken into
// the same frame without rounding) and reports those whose class got worse; `--strict` refuses
// to store them.
//
// Float arithmetic fails such cells before storage does: the float predicate's rounding floor
// is about 12u·S/t of a parametric coordinate (format/geometry/hex_predicate.h), so a cell much
// thinner (t) than it is long (S) has neighbours whose faces the predicate cannot tell apart.
// Cells whose aspect ratio S/t exceeds kFloat32AspectLimit are counted too. Either count makes
// `--positions auto` store two-float positions (format/geometry/cell_mesh.h), which keep both,
// for the cells counted (limit_two_float); the rest stay float32 cells.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/geometry/axis_frame.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

// S/t beyond which the bake stores two-float positions: 2^12, where the float predicate's floor
// is ≈ 3e-3 parametric. The pump's boundary-layer cells reach ≈ 150; wall cells of 10⁻⁶ m
// beside 5·10⁻³ m, 10⁴.
inline constexpr double kFloat32AspectLimit = 4096;

// S / t of a cell: S its largest extent, t its thickness across its largest mid-section, the
// volume at the centre |det J(½)| over the largest of the areas |J_u × J_v|, |J_v × J_w|,
// |J_w × J_u| (a plate's thin side; a needle is as thick as its second dimension); infinite for a
// cell whose centre Jacobian vanishes.
double cell_aspect_ratio(const std::array<Vec3d, 8>& corners);

struct StorageRounding {
    std::size_t cells = 0;          // cells with either change below (each counted once)
    std::size_t collapsed = 0;      // not degenerate in double, degenerate as stored
    std::size_t validity_lost = 0;  // certified valid in double, not as stored (invalid or undecided)
    std::vector<std::size_t> examples;  // a few such cells, ascending (each thread's first)
    static constexpr std::size_t kMaxExamples = 8;
    // Cells valid and not degenerate in double whose aspect ratio exceeds kFloat32AspectLimit,
    // and the largest aspect ratio of such a cell (0 when none).
    std::size_t beyond_float_aspect = 0;
    double largest_aspect = 0;
    // The cells of either count, as CellMesh::double_cells holds a set (cell_bit_set).
    std::vector<std::uint32_t> lost_cells;

    // Whether float32 positions and float arithmetic lose some cell: the bake's reason for two-float.
    bool needs_two_float() const { return cells != 0 || beyond_float_aspect != 0; }

    nlohmann::json to_json() const;
    // "N cells collapse (a) or lose validity (b) in float32 storage, e.g. cells i, j" or "".
    std::string summary() const;
    // Why float32 does not serve: summary(), or the cells of too large an aspect ratio.
    std::string two_float_reason() const;
};

// `stored_bounds` are compute_stored_bounds of `mesh`'s cells as stored in `frame` (float32, in
// order): their kCellInverted and kCellDegenerate flags are the stored cells' classes, so only
// the flagged cells are classed again, in double. Every cell's aspect ratio is measured in double.
StorageRounding check_storage_rounding(const HexMesh& mesh, const AxisFrame& frame,
                                       std::span<const CellBounds<float>> stored_bounds, unsigned threads = 0);

// Keeps `mesh`'s two-float positions where they are needed: residuals at the vertices of the
// cells in `lost_cells` (a cell_bit_set), zero elsewhere, and double_cells naming those cells and
// every cell that shares a vertex with them, so that each vertex has one geometry, hi + lo, that
// the cells around it read alike: a cell outside the set has only zero residuals, hi is its
// geometry and the float test its test. Returns the number of cells in double_cells.
std::size_t limit_two_float(CellMesh& mesh, std::span<const std::uint32_t> lost_cells);

}  // namespace cylacc
