// Point location through a two-level grid (format/geometry/grid_layout.h), the grid `locate` of
// format/geometry/locate.h: grid_find_leaf over the dispatch's sections, with the index arithmetic of
// format/geometry/grid_layout.h itself (the builder's float32 operations in the same order, `precise`),
// then the cells of the one leaf in ascending order, first hit wins.
//
// Needs, before the include: raycast_mesh.glsl and its requirements.
#ifndef CYLACC_SHADERS_RAYCAST_GRID_GLSL
#define CYLACC_SHADERS_RAYCAST_GRID_GLSL

// grid_find_leaf of format/geometry/grid_layout.h; the counts are the sections', not the header's.
uint grid_find_leaf(vec3 c) {
    GridTopPoint p = grid_top_point(P.grid, c);
    if (!section_has(P.nodes, p.index)) return kNoGridLeaf;
    uint64_t leaf = grid_leaf_in_top_cell(p, section_top_cell(P.nodes, p.index));
    return leaf < section_element_count(P.leaves) ? uint(leaf) : kNoGridLeaf;
}

// The containing cell, or kNoCell; `q` is p in the grid's space.
uint grid_locate(vec3 p, vec3 q) {
    uint leaf = grid_find_leaf(q);
    if (leaf == kNoGridLeaf) return kNoCell;
    GridLeaf range = section_leaf(P.leaves, leaf);
    if (range.start > range.end || uint64_t(range.end) > section_element_count(P.refs)) {
        ++W.invalid_references;
        return kNoCell;
    }
    // Bounded by the reference count, checked above.
    for (uint i = range.start; i < range.end; ++i) {
        ++W.loop_iterations;
        uint cell = section_u32(P.refs, i);
        if (mesh_test_cell(cell, p)) return cell;
    }
    return kNoCell;
}

#endif  // CYLACC_SHADERS_RAYCAST_GRID_GLSL
