// Point location through a binary BVH (format/bvh_layout.h), the port of the BVH `locate` of
// format/locate.h: depth-first, left child first, a fixed stack of kBvhMaxDepth entries, the
// loop bounded by the node count, every child index checked to lie after its parent (which
// rules out cycles) and inside the section; first containing cell wins. Counts internal and
// leaf nodes visited as the CPU does.
//
// Needs, before the include: raycast_mesh.glsl and its requirements.
#ifndef CYLACC_SHADERS_RAYCAST_BVH_GLSL
#define CYLACC_SHADERS_RAYCAST_BVH_GLSL

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer BvhNodeRef {
    vec4 lo_index;  // lo.xyz, index (u32 bits)
    vec4 hi_count;  // hi.xyz, count (u32 bits)
};

const uint kBvhMaxDepthGpu = 64u;  // format/bvh_layout.h kBvhMaxDepth; the renderer asserts equality

bool bvh_node_contains(BvhNodeRef n, vec3 c) {
    vec3 lo = n.lo_index.xyz;
    vec3 hi = n.hi_count.xyz;
    return c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y && c.z >= lo.z && c.z <= hi.z;
}

BvhNodeRef bvh_node(uint i) { return BvhNodeRef(section_element_address(P.nodes, i)); }

uint bvh_locate(vec3 p, vec3 q) {
    uint64_t count64 = section_element_count(P.nodes);
    uint count = count64 > uint64_t(0xffffffffu) ? 0xffffffffu : uint(count64);
    if (count == 0u || !bvh_node_contains(bvh_node(0u), q)) return kRaycastNoCell;
    uint64_t ref_count = section_element_count(P.refs);
    uint stack[kBvhMaxDepthGpu];
    uint depth = 0u;
    uint node = 0u;
    // Each step enters one node; a valid tree enters each node at most once.
    for (uint step = 0u; step < count; ++step) {
        ++W.loop_iterations;
        BvhNodeRef n = bvh_node(node);
        uint index = floatBitsToUint(n.lo_index.w);
        uint n_count = floatBitsToUint(n.hi_count.w);
        uint next = kRaycastNoCell;
        if (n_count != 0u) {
            ++W.leaf_nodes;
            if (uint64_t(index) > ref_count || uint64_t(n_count) > ref_count - uint64_t(index)) {
                ++W.invalid_references;
                return kRaycastNoCell;
            }
            for (uint i = index; i < index + n_count; ++i) {
                ++W.loop_iterations;
                uint cell = section_u32(P.refs, i);
                if (mesh_test_cell(cell, p)) return cell;
            }
        } else {
            ++W.internal_nodes;
            uint left = node + 1u;
            uint right = index;
            if (left >= count || right <= node || right >= count) {
                ++W.invalid_references;
                return kRaycastNoCell;
            }
            bool in_left = bvh_node_contains(bvh_node(left), q);
            bool in_right = bvh_node_contains(bvh_node(right), q);
            if (in_left && in_right) {
                if (depth == kBvhMaxDepthGpu) {
                    ++W.invalid_references;
                    return kRaycastNoCell;
                }
                stack[depth++] = right;
                next = left;
            } else if (in_left) {
                next = left;
            } else if (in_right) {
                next = right;
            }
        }
        if (next == kRaycastNoCell) {
            if (depth == 0u) return kRaycastNoCell;
            next = stack[--depth];
        }
        node = next;
    }
    ++W.invalid_references;
    return kRaycastNoCell;
}

#endif  // CYLACC_SHADERS_RAYCAST_BVH_GLSL
