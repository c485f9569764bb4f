#pragma once
// The parameters of every acceleration structure, with their defaults and limits written once:
// the baker, the scene file, the command-line help, the benchmarks and the tests all read them
// from here.
#include <cstdint>
#include <string>

namespace cylacc {

struct StructureParams {
    // Two-level grids (Kalojanov et al. 2011; the paper's eq. (1) and (2), section 7.1).
    double lambda1 = 1.0 / 16.0;  // top-grid density: top cells per mesh cell
    double lambda2 = 4.0;         // second-level density per top cell (the paper's Table 2)
    std::uint64_t max_top_cells = 1u << 24;                // bounds memory on hostile extents
    std::uint64_t max_leaf_cells_per_top_cell = 1u << 18;  // likewise, per top cell
    // BVHs (binned SAH).
    std::uint32_t bvh_leaf_size = 1;  // boxes per leaf; the paper uses one
    std::uint32_t bvh_bins = 32;      // SAH candidate planes per axis and node, clamped to 2..256
    std::uint32_t bvh_parallel_subtree_min = 1u << 14;  // smaller subtrees stay on their thread
    // Both.
    unsigned threads = 0;  // 0: all hardware threads

    // The ranges a scene file or command line may ask for. λ1 and λ2 set cells per primitive:
    // beyond these the grids would need more memory than any machine has, below them a grid
    // has a single cell.
    static constexpr double kMaxLambda1 = 64.0;
    static constexpr double kMaxLambda2 = 1024.0;
    static constexpr std::uint32_t kMaxBvhLeafSize = 64;
};

// Throws InputError(subject, ...) naming the first parameter outside its range: λ1 in
// (0, kMaxLambda1], λ2 in (0, kMaxLambda2], the leaf size in [1, kMaxBvhLeafSize].
void check_structure_params(const StructureParams& params, const std::string& subject);

}  // namespace cylacc
