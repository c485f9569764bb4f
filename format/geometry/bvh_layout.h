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
//
// The records, kBvhMaxDepth and bvh_node_contains compile as C++ and as GLSL
// (format/geometry/gpu_shared.h gives the rules); the traversal both run is format/geometry/bvh_traversal.glsl.
#ifndef CYLACC_FORMAT_BVH_LAYOUT_H
#define CYLACC_FORMAT_BVH_LAYOUT_H

#include "format/geometry/gpu_shared.h"
#include "format/geometry/grid_layout.h"  // StructureSpace

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <span>
#endif

CYLACC_GPU_NAMESPACE_BEGIN

CYLACC_GPU_RECORD(BvhHeader) {
    uint space CYLACC_GPU_ZERO;  // StructureSpace
    uint node_count CYLACC_GPU_ZERO;
    uint ref_count CYLACC_GPU_ZERO;
    uint depth CYLACC_GPU_ZERO;
}
CYLACC_GPU_RECORD_END(BvhHeader, 16);

CYLACC_GPU_RECORD(BvhNode) {
    vec3 lo;
    uint index CYLACC_GPU_ZERO;
    vec3 hi;
    uint count CYLACC_GPU_ZERO;
#ifdef __cplusplus
    bool is_leaf() const { return count != 0; }
#endif
}
CYLACC_GPU_RECORD_END(BvhNode, 32);

// Traversal keeps at most `depth` pending nodes; builders keep depth below this.
CYLACC_GPU_CONST(uint, kBvhMaxDepth, 64u);

CYLACC_GPU_FN bool bvh_node_contains(BvhNode n, vec3 c) {
    return c.x >= n.lo.x && c.x <= n.hi.x && c.y >= n.lo.y && c.y <= n.hi.y && c.z >= n.lo.z && c.z <= n.hi.z;
}

CYLACC_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(offsetof(cylacc::gpu::BvhNode, index) == 12 && offsetof(cylacc::gpu::BvhNode, hi) == 16 &&
                  offsetof(cylacc::gpu::BvhNode, count) == 28,
              "the row map above");

namespace cylacc {

using gpu::bvh_node_contains;
using gpu::BvhHeader;
using gpu::BvhNode;
using gpu::kBvhMaxDepth;

// A non-owning view; it may point into a memory-mapped archive.
struct BvhView {
    BvhHeader header;
    std::span<const BvhNode> nodes;
    std::span<const std::uint32_t> refs;
};

}  // namespace cylacc
#endif

#endif  // CYLACC_FORMAT_BVH_LAYOUT_H
