#pragma once
// Pass "exact" (cylacc-validate --exact): the stored float32 bounds against CGAL's exact
// recomputation (preprocess/exact), every cell up to `max_cells` and an evenly strided sample
// of that many beyond, so that the pass stays within minutes on the full pump parts
// (~0.2 ms per cell on this machine's cores).
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/archive/archive_report.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"

namespace cylacc {

struct ExactPassConfig {
    std::size_t max_cells = 1'000'000;  // 0: every cell whatever the size
};

// Adds X0xx findings; returns the numbers for the JSON report.
nlohmann::json run_exact_pass(const CellMeshView& mesh, const std::vector<CellBounds<float>>& stored,
                              const ExactPassConfig& config, ValidationReport& report);

}  // namespace cylacc
