// Point location through a binary BVH (format/geometry/bvh_layout.h): format/geometry/bvh_traversal.glsl, the text
// format/geometry/locate.h runs on the CPU, over the dispatch's sections. Counts internal and leaf nodes
// visited as the CPU does, and every step and cell tested against the pass's loop budget.
//
// Needs, before the include: raycast_mesh.glsl and its requirements.
#ifndef CYLACC_SHADERS_RAYCAST_BVH_GLSL
#define CYLACC_SHADERS_RAYCAST_BVH_GLSL

// The context format/geometry/bvh_traversal.glsl asks for. Counts are the sections', not the header's.
uint bvh_node_count() {
    uint64_t count = section_element_count(P.nodes);
    return count > uint64_t(0xffffffffu) ? 0xffffffffu : uint(count);
}
BvhNode bvh_node(uint i) { return section_bvh_node(P.nodes, i); }
uint64_t bvh_ref_count() { return section_element_count(P.refs); }
uint bvh_ref(uint i) { return section_u32(P.refs, i); }
void count_step() { ++W.loop_iterations; }
void count_internal_node() { ++W.internal_nodes; }
void count_leaf_node() { ++W.leaf_nodes; }
void count_invalid_reference() { ++W.invalid_references; }

#include "format/geometry/bvh_traversal.glsl"

#endif  // CYLACC_SHADERS_RAYCAST_BVH_GLSL
