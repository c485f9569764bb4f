#include "preprocess/bounds/storage_rounding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "format/common/parallel.h"
#include "preprocess/bounds/cell_bounds_builder.h"

namespace cylacc {

double cell_aspect_ratio(const std::array<Vec3d, 8>& c) {
    // Four times the columns of J(½) (hex_detail::direction_estimate writes them out the same way).
    const Vec3d eu = (c[1] - c[0]) + (c[2] - c[3]) + (c[5] - c[4]) + (c[6] - c[7]);
    const Vec3d ev = (c[3] - c[0]) + (c[2] - c[1]) + (c[7] - c[4]) + (c[6] - c[5]);
    const Vec3d ew = (c[4] - c[0]) + (c[5] - c[1]) + (c[6] - c[2]) + (c[7] - c[3]);
    const double volume = std::abs(dot(eu, cross(ev, ew))) / 64;
    const double largest_face = std::max({length(cross(eu, ev)), length(cross(ev, ew)), length(cross(ew, eu))}) / 16;
    const double extent = longest_side(corner_box(c));
    if (!(volume > 0)) return std::numeric_limits<double>::infinity();
    return extent * largest_face / volume;
}

StorageRounding check_storage_rounding(const HexMesh& mesh, const AxisFrame& frame,
                                       std::span<const CellBounds<float>> stored_bounds, unsigned threads) {
    const std::size_t n = std::min(mesh.hexes.size(), stored_bounds.size());
    const unsigned workers = resolve_thread_count(threads);
    std::vector<StorageRounding> per_worker(workers);
    std::vector<std::uint8_t> lost_cell(n, 0);  // a byte per cell, so that threads write apart
    parallel_chunks(n, workers, 4096, [&](std::size_t begin, std::size_t end, unsigned worker) {
        StorageRounding& local = per_worker[worker];
        for (std::size_t c = begin; c < end; ++c) {
            const bool stored_degenerate = (stored_bounds[c].flags & kCellDegenerate) != 0;
            const bool stored_not_valid = (stored_bounds[c].flags & kCellInverted) != 0;
            std::array<Vec3d, 8> exact;
            for (int k = 0; k < 8; ++k) exact[k] = frame.to_local(mesh.vertices[mesh.hexes[c][k]]);
            // A stored cell that is valid and not degenerate cannot have got worse; only its
            // aspect ratio is measured.
            if (!stored_degenerate && !stored_not_valid) {
                const double aspect = cell_aspect_ratio(exact);
                if (aspect > kFloat32AspectLimit && std::isfinite(aspect)) {
                    lost_cell[c] = 1;
                    ++local.beyond_float_aspect;
                    local.largest_aspect = std::max(local.largest_aspect, aspect);
                }
                continue;
            }
            const CellQuality input = assess_cell(exact);
            const bool collapsed = stored_degenerate && !input.degenerate;
            const bool lost = stored_not_valid && input.validity == CellValidity::kValid;
            local.collapsed += collapsed;
            local.validity_lost += lost;
            if (collapsed || lost) {
                lost_cell[c] = 1;
                ++local.cells;
                if (local.examples.size() < StorageRounding::kMaxExamples) local.examples.push_back(c);
            }
        }
    });
    StorageRounding total;
    for (const StorageRounding& w : per_worker) {
        total.cells += w.cells;
        total.collapsed += w.collapsed;
        total.validity_lost += w.validity_lost;
        total.beyond_float_aspect += w.beyond_float_aspect;
        total.largest_aspect = std::max(total.largest_aspect, w.largest_aspect);
        total.examples.insert(total.examples.end(), w.examples.begin(), w.examples.end());
    }
    total.lost_cells = cell_bit_set(lost_cell);
    std::sort(total.examples.begin(), total.examples.end());
    if (total.examples.size() > StorageRounding::kMaxExamples) total.examples.resize(StorageRounding::kMaxExamples);
    return total;
}

std::size_t limit_two_float(CellMesh& mesh, std::span<const std::uint32_t> lost_cells) {
    std::vector<bool> exact_vertex(mesh.positions.size(), false);
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        if (cell_bit(lost_cells, c))
            for (std::uint32_t v : mesh.hexes[c]) exact_vertex[v] = true;
    for (std::size_t v = 0; v < mesh.residuals.size(); ++v)
        if (!exact_vertex[v]) mesh.residuals[v] = {};
    std::vector<bool> in_double(mesh.hexes.size(), false);
    std::size_t count = 0;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        for (std::uint32_t v : mesh.hexes[c]) in_double[c] = in_double[c] || exact_vertex[v];
        count += in_double[c];
    }
    mesh.double_cells = cell_bit_set(in_double);
    return count;
}

nlohmann::json StorageRounding::to_json() const {
    return {{"cells", cells},
            {"collapsed", collapsed},
            {"validity_lost", validity_lost},
            {"example_cells", examples},
            {"beyond_float_aspect", beyond_float_aspect},
            {"largest_aspect", largest_aspect}};
}

std::string StorageRounding::summary() const {
    if (cells == 0) return "";
    std::ostringstream s;
    s << cells << " cells change in float32 storage (" << collapsed << " collapse, " << validity_lost
      << " lose their validity), e.g. cell";
    if (examples.size() > 1) s << "s";
    for (std::size_t i = 0; i < examples.size(); ++i) s << (i ? ", " : " ") << examples[i];
    s << ": they are thinner than float32's spacing at their distance from the axis frame's origin";
    return s.str();
}

std::string StorageRounding::two_float_reason() const {
    std::ostringstream s;
    if (cells != 0) s << summary();
    if (beyond_float_aspect != 0) {
        s << (cells != 0 ? "; " : "") << beyond_float_aspect << " cells of aspect ratio beyond "
          << static_cast<int>(kFloat32AspectLimit) << " (up to " << static_cast<long long>(largest_aspect)
          << "), which float arithmetic cannot resolve";
    }
    return s.str();
}

}  // namespace cylacc
