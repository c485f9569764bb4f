// Coherent location: format/geometry/hinted_walk.glsl, the text format/geometry/locate.h runs on the
// CPU (locate_hinted), over the dispatch's neighbours binding. Counts hint hits and walk steps as
// the CPU does, and every step against the pass's loop budget.
//
// Needs, before the include: raycast_mesh.glsl and its requirements.
#ifndef CYLACC_SHADERS_RAYCAST_WALK_GLSL
#define CYLACC_SHADERS_RAYCAST_WALK_GLSL

// The context format/geometry/hinted_walk.glsl asks for (count_step comes with raycast_bvh.glsl's
// context, which every raycast.comp includes). Entries are checked against the binding's element
// count, so a short or hostile section ends the walk, counted, and the structure answers.
uint cell_neighbour(uint cell, uint face) {
    uint64_t entry = uint64_t(cell) * uint64_t(kHexFaceCount) + uint64_t(face);
    if (entry >= section_element_count(P.neighbours)) {
        ++W.invalid_references;
        return kNoCell;
    }
    return section_u32(P.neighbours, uint(entry));
}
void count_hint_hit() { ++W.hint_hits; }
void count_walk_step() { ++W.walk_steps; }
void count_estimate() {}  // the CPU counts them (LocateCounters::walk_estimates); RaycastCounters has no row for them

#include "format/geometry/hinted_walk.glsl"

#endif  // CYLACC_SHADERS_RAYCAST_WALK_GLSL
