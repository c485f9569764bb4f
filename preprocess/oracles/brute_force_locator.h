#pragma once
// The plainest locator there is: the double predicate on every cell, in index order. No boxes,
// no tree, nothing to get wrong but the predicate itself, which makes it the reference the cell
// oracle is checked against and the first "structure" the agreement runs are proven with.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/vec3.h"

namespace cylacc {

class BruteForceLocator {
public:
    // Copies the corners of every cell as doubles (exact); `mesh` need not outlive it.
    explicit BruteForceLocator(const CellMeshView& mesh);

    // Every cell whose double predicate accepts p, ascending.
    std::vector<std::uint32_t> containing(Vec3d p) const;
    // The lowest-numbered one: the oracles' and the grids' "first containing cell".
    std::optional<std::uint32_t> first(Vec3d p) const;
    std::optional<std::uint32_t> operator()(Vec3f p) const { return first({p.x, p.y, p.z}); }

    std::size_t cell_count() const { return corners_.size(); }

private:
    std::vector<std::array<Vec3d, 8>> corners_;
};

}  // namespace cylacc
