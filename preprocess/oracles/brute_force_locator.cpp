#include "preprocess/oracles/brute_force_locator.h"

#include <string>

#include "format/common/error.h"
#include "format/geometry/hex_predicate.h"

namespace cylacc {

BruteForceLocator::BruteForceLocator(const CellMeshView& mesh) {
    corners_.reserve(mesh.hexes.size());
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        for (const std::uint32_t v : mesh.hexes[c])
            if (v >= mesh.positions.size())
                throw InputError("cell mesh", "cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                                                  " of " + std::to_string(mesh.positions.size()));
        corners_.push_back(stored_corners(mesh, c));
    }
}

std::vector<std::uint32_t> BruteForceLocator::containing(Vec3d p) const {
    std::vector<std::uint32_t> out;
    for (std::size_t c = 0; c < corners_.size(); ++c)
        if (locate_in_hex(corners_[c], p).inside) out.push_back(static_cast<std::uint32_t>(c));
    return out;
}

std::optional<std::uint32_t> BruteForceLocator::first(Vec3d p) const {
    for (std::size_t c = 0; c < corners_.size(); ++c)
        if (locate_in_hex(corners_[c], p).inside) return static_cast<std::uint32_t>(c);
    return std::nullopt;
}

}  // namespace cylacc
