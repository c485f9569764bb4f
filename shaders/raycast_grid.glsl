// Point location through a two-level grid (format/grid_layout.h), the port of grid_find_leaf
// and of the grid `locate` of format/locate.h: the same float32 operations in the same order
// (`precise`: no fused multiply-add, which would move a coordinate across a cell border the
// builder computed without one), the cells of the one leaf in ascending order, first hit wins.
//
// Needs, before the include: raycast_mesh.glsl and its requirements.
#ifndef CYLACC_SHADERS_RAYCAST_GRID_GLSL
#define CYLACC_SHADERS_RAYCAST_GRID_GLSL

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer GridTopCellRef {
    uvec4 v;  // leaf_offset, res.xyz
};
layout(buffer_reference, std430, buffer_reference_align = 8) readonly buffer GridLeafRef {
    uvec2 v;  // [start, end) into refs
};

const uint kNoGridLeaf = 0xffffffffu;

uint grid_cell_coord(float t, uint res) {
    if (!(t > 0.0f)) return 0u;
    if (t >= float(res)) return res - 1u;
    uint i = uint(t);
    return i < res ? i : res - 1u;
}

uint grid_sub_cell_coord(float t, uint top_coord, uint sub_res) {
    precise float s = (t - float(top_coord)) * float(sub_res);
    return grid_cell_coord(s, sub_res);
}

uint grid_find_leaf(vec3 c) {
    uvec3 res = P.grid_res.xyz;
    uint i[3];
    float t[3];
    for (int a = 0; a < 3; ++a) {
        if (!(c[a] >= P.grid_lo[a] && c[a] <= P.grid_hi[a]) || res[a] == 0u) return kNoGridLeaf;
        precise float ta = (c[a] - P.grid_lo[a]) * P.grid_scale[a];
        t[a] = ta;
        i[a] = grid_cell_coord(ta, res[a]);
    }
    uint ti = (i[2] * res[1] + i[1]) * res[0] + i[0];  // wraps as the C++ u32 does
    if (!section_has(P.nodes, ti)) return kNoGridLeaf;
    uvec4 top = GridTopCellRef(section_element_address(P.nodes, ti)).v;
    if (top.y == 0u || top.z == 0u || top.w == 0u) return kNoGridLeaf;
    uint j[3];
    for (int a = 0; a < 3; ++a) j[a] = grid_sub_cell_coord(t[a], i[a], top[a + 1]);
    uint64_t leaf = uint64_t(top.x) + (uint64_t(j[2]) * uint64_t(top.z) + uint64_t(j[1])) * uint64_t(top.y) +
                    uint64_t(j[0]);
    return leaf < section_element_count(P.leaves) ? uint(leaf) : kNoGridLeaf;
}

// The containing cell, or kRaycastNoCell; `q` is p in the grid's space.
uint grid_locate(vec3 p, vec3 q) {
    uint leaf = grid_find_leaf(q);
    if (leaf == kNoGridLeaf) return kRaycastNoCell;
    uvec2 range = GridLeafRef(section_element_address(P.leaves, leaf)).v;
    if (range.x > range.y || uint64_t(range.y) > section_element_count(P.refs)) {
        ++W.invalid_references;
        return kRaycastNoCell;
    }
    // Bounded by the reference count, checked above.
    for (uint i = range.x; i < range.y; ++i) {
        ++W.loop_iterations;
        uint cell = section_u32(P.refs, i);
        if (mesh_test_cell(cell, p)) return cell;
    }
    return kRaycastNoCell;
}

#endif  // CYLACC_SHADERS_RAYCAST_GRID_GLSL
