#pragma once
// The exact cross-check of stored cell bounds (cylacc-validate --exact): CGAL's exact kernel
// recomputes, for every cell or an evenly spread sample, the axis decision, r_min² (squared
// distance to the projected segments), r_max², the h range and the corner directions, and
// counts the cells whose stored float32 bounds fail to contain them. Angles are never
// compared through a floating atan2: a corner direction is tested against a stored θ bound
// by exact orientation against the rational direction (cos, sin) of that bound moved by
// ±1e-12 rad, which certifies "inside" or "outside"; a corner within 1e-12 rad of a bound is
// counted as undecided.
#include <cstddef>
#include <span>
#include <vector>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"

namespace cylacc {

struct ExactCheckConfig {
    std::size_t max_cells = 0;  // 0: every cell; otherwise an evenly strided sample of this many
    std::size_t max_listed = 16;  // violating cells listed by index in the report
};

struct ExactCheckReport {
    std::size_t cells_checked = 0;
    std::size_t violations = 0;  // cells with at least one of the failures below
    std::size_t box_violations = 0;
    std::size_t r_min_violations = 0;
    std::size_t r_max_violations = 0;
    std::size_t h_violations = 0;
    std::size_t theta_violations = 0;  // a corner direction certified outside every stored θ range
    std::size_t axis_violations = 0;   // the axis meets the cell but the stored boxes are not r_min = 0, full circle
    std::size_t theta_undecided = 0;   // corners within 1e-12 rad of a stored θ bound
    std::size_t axis_cells = 0;        // exact count of cells the axis meets
    std::size_t inverted_cells = 0;    // cells not certified valid in exact arithmetic (cell_validity.h)
    std::size_t invalid_cells = 0;     // of those, the Jacobian certainly changes sign
    std::size_t undecided_cells = 0;   // of those, neither certified within the subdivision depth
    std::size_t inverted_unflagged = 0;  // of the inverted cells, those stored without kCellInverted
    double worst_r_min_slack = 0;      // max over cells off the axis of (exact − stored) / exact r_min
    std::size_t worst_r_min_cell = 0;
    double mean_r_min_slack = 0;
    double seconds = 0;
    double seconds_per_cell = 0;
    std::vector<std::size_t> violating_cells;  // the first max_listed
};

// Throws InputError("cell mesh", ...) if `bounds` does not hold one entry per cell or a cell
// refers to a vertex out of range.
ExactCheckReport check_bounds_exact(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds,
                                    const ExactCheckConfig& config = {});

}  // namespace cylacc
