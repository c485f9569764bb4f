// Point location through a binary BVH (format/geometry/bvh_layout.h), one text for the CPU
// (format/geometry/locate.h) and the shaders (shaders/raycast_bvh.glsl), so both enter the same nodes and
// test the same cells in the same order: depth-first, left child first, a fixed stack of
// kBvhMaxDepth pending right children, the first cell that contains the point wins. The answer
// is a containing cell; where cells overlap by the predicate's tolerance (points on a shared
// face) it need not be the lowest-numbered one.
//
// Hostile input (a corrupt or malicious archive) never hangs or reads out of bounds: the loop
// is bounded by the node count, every child index must lie after its parent (which rules out
// cycles) and inside the section, a leaf's reference range must lie inside the references, and
// the stack bound is checked. Such a query returns kNoCell and counts an invalid reference.
//
// Written in the common subset of C++ and GLSL (format/geometry/gpu_shared.h) against a context that
// provides, in its own language:
//   uint bvh_node_count()                 nodes in the section, saturated at 2^32 − 1
//   BvhNode bvh_node(uint i)              node i < bvh_node_count()
//   uint64_t bvh_ref_count()              references in the section
//   uint bvh_ref(uint i)                  reference i < bvh_ref_count()
//   bool mesh_test_cell(uint cell, vec3 p)  one counted predicate call; false for a bad index
//   void count_step()                     one loop iteration (the shader's per-pass budget)
//   void count_internal_node(), count_leaf_node(), count_invalid_reference()
// A node is counted as visited when the point lies in its box: that is when its children, or
// its cells, are read. C++ includes this file inside a class body (locate_detail::BvhTraversal),
// GLSL at file scope; each includes it once, so it has no include guard.

// The first cell containing `p`; `q` is p in the BVH's space.
CYLACC_GPU_FN uint bvh_locate(vec3 p, vec3 q) {
    uint count = bvh_node_count();
    if (count == 0u || !bvh_node_contains(bvh_node(0u), q)) return kNoCell;
    uint64_t ref_count = bvh_ref_count();
    uint stack[kBvhMaxDepth];
    uint depth = 0u;
    uint node = 0u;
    // Each step enters one node; a valid tree enters each node at most once.
    for (uint step = 0u; step < count; ++step) {
        count_step();
        BvhNode n = bvh_node(node);
        uint next = kNoCell;
        if (n.count != 0u) {
            count_leaf_node();
            if (uint64_t(n.index) > ref_count || uint64_t(n.count) > ref_count - uint64_t(n.index)) {
                count_invalid_reference();
                return kNoCell;
            }
            for (uint i = n.index; i < n.index + n.count; ++i) {
                count_step();
                uint cell = bvh_ref(i);
                if (mesh_test_cell(cell, p)) return cell;
            }
        } else {
            count_internal_node();
            uint left = node + 1u;
            uint right = n.index;
            // Children after their parent: what depth-first order gives, and what rules out cycles.
            if (left >= count || right <= node || right >= count) {
                count_invalid_reference();
                return kNoCell;
            }
            bool in_left = bvh_node_contains(bvh_node(left), q);
            bool in_right = bvh_node_contains(bvh_node(right), q);
            if (in_left && in_right) {
                if (depth == kBvhMaxDepth) {
                    count_invalid_reference();
                    return kNoCell;
                }
                stack[depth++] = right;
                next = left;
            } else if (in_left) {
                next = left;
            } else if (in_right) {
                next = right;
            }
        }
        if (next == kNoCell) {
            if (depth == 0u) return kNoCell;
            next = stack[--depth];
        }
        node = next;
    }
    count_invalid_reference();
    return kNoCell;
}
