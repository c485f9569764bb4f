#pragma once
// The binary BVH as the archive stores it and the shaders read it, Cartesian over (x, y, z) or
// cylindrical over (r, θ, h) (the paper's section 5).
//
//   BvhHeader (16 B): space, node_count, ref_count, depth (levels below the root)
//   BvhNode[node_count] (32 B, two 16-byte rows), depth-first order, root at 0:
//     row 0  lo.xyz (f32×3)  index (u32)
//     row 1  hi.xyz (f32×3)  count (u32)
//     count == 0: internal node; left child is the next node (implicit), right child is `index`
//     count  > 0: leaf; refs[index .. index+count) are its mesh cell indices
//   u32 refs[ref_count]
//
// Implicit left children keep the node at 32 bytes with a full 6-float box and make the left
// descent a sequential read. A cell crossing the θ seam is two leaves (two cylindrical boxes)
// whose refs name the same cell, so no node's θ range wraps.
#include <cstddef>
#include <cstdint>
#include <span>

#include "format/grid_layout.h"  // StructureSpace
#include "format/vec3.h"

namespace cylacc {

struct BvhHeader {
    std::uint32_t space = 0;  // StructureSpace
    std::uint32_t node_count = 0;
    std::uint32_t ref_count = 0;
    std::uint32_t depth = 0;
};
static_assert(sizeof(BvhHeader) == 16);

struct BvhNode {
    Vec3f lo;
    std::uint32_t index = 0;
    Vec3f hi;
    std::uint32_t count = 0;

    bool is_leaf() const { return count != 0; }
};
static_assert(sizeof(BvhNode) == 32);
static_assert(offsetof(BvhNode, index) == 12);
static_assert(offsetof(BvhNode, hi) == 16);
static_assert(offsetof(BvhNode, count) == 28);

// Traversal keeps at most `depth` pending nodes; builders keep depth below this.
inline constexpr std::uint32_t kBvhMaxDepth = 64;

// A non-owning view; it may point into a memory-mapped archive.
struct BvhView {
    BvhHeader header;
    std::span<const BvhNode> nodes;
    std::span<const std::uint32_t> refs;
};

inline bool bvh_node_contains(const BvhNode& n, Vec3f c) {
    return c.x >= n.lo.x && c.x <= n.hi.x && c.y >= n.lo.y && c.y <= n.hi.y &&
           c.z >= n.lo.z && c.z <= n.hi.z;
}

}  // namespace cylacc
