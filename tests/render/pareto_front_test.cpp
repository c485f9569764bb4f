// Pins mark_pareto_front (runtime/render/render_sweep.h) on hand-made sweep rows: dominance in time and
// error, the choice of GPU or wall time, and RMSEs that differ only by rounding counting as ties.
#include <catch2/catch.hpp>

#include <vector>

#include "runtime/render/render_sweep.h"

namespace cylacc {
namespace {

SweepRow row(StructureKind s, double step, double seconds, double rmse) {
    SweepRow r;
    r.structure = s;
    r.step = step;
    r.gpu_seconds = seconds;
    r.wall_seconds = seconds + 1.0;
    r.error.rmse = rmse;
    return r;
}

std::vector<bool> front(SweepReport report) {
    mark_pareto_front(report);
    std::vector<bool> out;
    for (const SweepRow& r : report.rows) out.push_back(r.pareto);
    return out;
}

TEST_CASE("Pareto front: a render is on it unless another is no slower and no worse, and better in one") {
    SweepReport report;
    report.uses_gpu_seconds = true;
    report.rows = {
        row(StructureKind::cyl_grid, 4, 1.0, 0.010),   // fastest: on the front
        row(StructureKind::cyl_grid, 2, 2.0, 0.005),   // slower but better: on it
        row(StructureKind::cart_grid, 4, 1.5, 0.010),  // slower, same error: dominated by the first
        row(StructureKind::cart_grid, 2, 2.0, 0.006),  // same time as the second, worse: dominated
        row(StructureKind::cyl_bvh, 1, 4.0, 0.002),    // slowest, best: on it
    };
    CHECK(front(report) == std::vector<bool>{true, true, false, false, true});
}

TEST_CASE("Pareto front: RMSEs within the tie tolerance are equal, so the slower render is dominated") {
    SweepReport report;
    report.uses_gpu_seconds = true;
    // What the full-scale rotor's sweep gave at its finest step: the same cells found, RMSEs
    // 1e-11 apart, one render five times slower than the other.
    report.rows = {row(StructureKind::cyl_grid, 0.00075, 2.26, 0.0014309671155112486),
                   row(StructureKind::cart_bvh, 0.00075, 10.87, 0.0014309671154221968)};
    CHECK(front(report) == std::vector<bool>{true, false});

    // A real difference in error, above the tolerance, keeps the slower render on the front.
    report.rows[1].error.rmse = 0.0014309671155112486 * (1.0 - 10 * kRmseTieTolerance);
    CHECK(front(report) == std::vector<bool>{true, true});
}

TEST_CASE("Pareto front: wall time decides when the rows lack GPU time") {
    SweepReport report;
    report.uses_gpu_seconds = false;
    report.rows = {row(StructureKind::cyl_grid, 1, 3.0, 0.01), row(StructureKind::cart_grid, 1, 2.0, 0.01)};
    report.rows[0].wall_seconds = 1.0;  // the GPU time says the opposite
    CHECK(front(report) == std::vector<bool>{true, false});
}

}  // namespace
}  // namespace cylacc
