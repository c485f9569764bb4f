#include "preprocess/validate/exact_pass.h"

#include <sstream>
#include <string>

#include "preprocess/exact/exact_bounds_check.h"
#include "preprocess/validate/validate_codes.h"

namespace cylacc {

nlohmann::json run_exact_pass(const CellMeshView& mesh, const std::vector<CellBounds<float>>& stored,
                              const ExactPassConfig& config, ValidationReport& report) {
    ExactCheckConfig exact;
    exact.max_cells = config.max_cells != 0 && config.max_cells < mesh.hexes.size() ? config.max_cells : 0;
    const ExactCheckReport r = check_bounds_exact(mesh, stored, exact);
    const auto n = [](std::size_t v) { return std::to_string(v); };
    if (exact.max_cells != 0)
        add_validate_finding(report, "X002", "checked an evenly strided sample of " + n(r.cells_checked) + " of " +
                                                 n(mesh.hexes.size()) + " cells");
    if (r.violations != 0) {
        std::string cells;
        for (std::size_t c : r.violating_cells) cells += (cells.empty() ? "" : ", ") + n(c);
        add_validate_finding(report, "X001",
                             n(r.violations) + " of " + n(r.cells_checked) + " cells (box " + n(r.box_violations) +
                                 ", r_min " + n(r.r_min_violations) + ", r_max " + n(r.r_max_violations) + ", h " +
                                 n(r.h_violations) + ", theta " + n(r.theta_violations) + ", axis " + n(r.axis_violations) +
                                 "); cells " + cells);
    }
    if (r.inverted_unflagged != 0)
        add_validate_finding(report, "X004", n(r.inverted_unflagged) + " of " + n(r.inverted_cells) +
                                                 " cells not certified valid in exact arithmetic (" + n(r.invalid_cells) +
                                                 " invalid, " + n(r.undecided_cells) +
                                                 " undecided) are stored without kCellInverted");
    if (r.theta_undecided != 0)
        add_validate_finding(report, "X005", n(r.theta_undecided) + " corner directions within 1e-12 rad of a stored angle");
    std::ostringstream summary;
    summary << n(r.cells_checked) << " cells in " << r.seconds << " s: " << n(r.violations)
            << " violations, worst r_min slack " << r.worst_r_min_slack << " (cell " << r.worst_r_min_cell
            << "), mean " << r.mean_r_min_slack << ", " << n(r.axis_cells) << " axis cells; validity: "
            << n(r.cells_checked - r.inverted_cells) << " valid, " << n(r.invalid_cells) << " invalid, "
            << n(r.undecided_cells) << " undecided";
    add_validate_finding(report, "X003", summary.str());
    return {{"cells", mesh.hexes.size()},
            {"cells_checked", r.cells_checked},
            {"sampled", exact.max_cells != 0},
            {"violations", r.violations},
            {"box_violations", r.box_violations},
            {"r_min_violations", r.r_min_violations},
            {"r_max_violations", r.r_max_violations},
            {"h_violations", r.h_violations},
            {"theta_violations", r.theta_violations},
            {"axis_violations", r.axis_violations},
            {"theta_undecided", r.theta_undecided},
            {"axis_cells", r.axis_cells},
            {"inverted_cells", r.inverted_cells},
            {"invalid_cells", r.invalid_cells},
            {"undecided_cells", r.undecided_cells},
            {"inverted_unflagged", r.inverted_unflagged},
            {"worst_r_min_slack", r.worst_r_min_slack},
            {"worst_r_min_cell", r.worst_r_min_cell},
            {"mean_r_min_slack", r.mean_r_min_slack},
            {"violating_cells", r.violating_cells},
            {"seconds", r.seconds}};
}

}  // namespace cylacc
