#include "preprocess/bounds/storage_rounding.h"

#include <algorithm>
#include <sstream>

#include "format/common/parallel.h"
#include "preprocess/bounds/cell_bounds_builder.h"

namespace cylacc {

StorageRounding check_storage_rounding(const HexMesh& mesh, const AxisFrame& frame,
                                       std::span<const CellBounds<float>> stored_bounds, unsigned threads) {
    const std::size_t n = std::min(mesh.hexes.size(), stored_bounds.size());
    const unsigned workers = resolve_thread_count(threads);
    std::vector<StorageRounding> per_worker(workers);
    parallel_chunks(n, workers, 4096, [&](std::size_t begin, std::size_t end, unsigned worker) {
        StorageRounding& local = per_worker[worker];
        for (std::size_t c = begin; c < end; ++c) {
            const bool stored_degenerate = (stored_bounds[c].flags & kCellDegenerate) != 0;
            const bool stored_not_valid = (stored_bounds[c].flags & kCellInverted) != 0;
            // A stored cell that is valid and not degenerate cannot have got worse.
            if (!stored_degenerate && !stored_not_valid) continue;
            std::array<Vec3d, 8> exact;
            for (int k = 0; k < 8; ++k) exact[k] = frame.to_local(mesh.vertices[mesh.hexes[c][k]]);
            const CellQuality input = assess_cell(exact);
            const bool collapsed = stored_degenerate && !input.degenerate;
            const bool lost = stored_not_valid && input.validity == CellValidity::kValid;
            local.collapsed += collapsed;
            local.validity_lost += lost;
            if (collapsed || lost) {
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
        total.examples.insert(total.examples.end(), w.examples.begin(), w.examples.end());
    }
    std::sort(total.examples.begin(), total.examples.end());
    if (total.examples.size() > StorageRounding::kMaxExamples) total.examples.resize(StorageRounding::kMaxExamples);
    return total;
}

nlohmann::json StorageRounding::to_json() const {
    return {{"cells", cells}, {"collapsed", collapsed}, {"validity_lost", validity_lost}, {"example_cells", examples}};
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

}  // namespace cylacc
