#pragma once
// An owned BVH (format/geometry/bvh_layout.h): what the BVH builders return and the archive writer
// stores section by section.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "format/geometry/bvh_layout.h"

namespace cylacc {

struct Bvh {
    BvhHeader header;
    std::vector<BvhNode> nodes;
    std::vector<std::uint32_t> refs;
    std::size_t source_cells = 0;  // mesh cells the tree was built over (refs may hold more)
    double build_seconds = 0.0;

    BvhView view() const { return {header, nodes, refs}; }
    std::size_t bytes() const {
        return sizeof(BvhHeader) + nodes.size() * sizeof(BvhNode) + refs.size() * sizeof(std::uint32_t);
    }
};

}  // namespace cylacc
