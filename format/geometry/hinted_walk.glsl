// Coherent point location: from a hint cell (the cell the previous sample of the ray, or the
// previous point of a batch, was found in) across faces towards the point, one text for the CPU
// (format/geometry/locate.h) and the shaders (shaders/raycast_walk.glsl), so both test the same
// cells in the same order.
//
// Each step tests one cell with the predicate in its walk mode (HexMode::kWalk), so that an
// outside verdict always comes with a (u, v, w) outside the unit cube: Newton's iterate, or where
// the box reject decided, one Newton step from the centre. The coordinate furthest outside
// [0, 1] names the face the point lies beyond (format/geometry/cell_neighbours.h numbers them), and the walk steps to the
// cell across it. It stops at the first cell that contains the point, and gives up (kNoCell) at
// the boundary, at a face with no neighbour, when no exit face is known, or after kWalkMaxCells
// cells; the caller then asks the acceleration structure. So the answer is a containing cell
// whenever the structure alone would find one; where cells overlap by the predicate's tolerance
// (points on a shared face) it may be another containing cell than the structure's.
//
// Hostile input (a corrupt neighbour section) never hangs or reads out of bounds: the loop is
// bounded by kWalkMaxCells, and the context range-checks every neighbour and cell index.
//
// Written in the common subset of C++ and GLSL (format/geometry/gpu_shared.h) against a context that
// provides, in its own language:
//   uint walk_test_cell(uint cell, vec3 p)   one counted predicate call without the box reject:
//                                            kWalkInside, an exit face, or kWalkLost
//   uint cell_neighbour(uint cell, uint face)  the cell across `face`, kNoCell when none or when
//                                            the entry lies outside the section (counted)
//   void count_step()                        one loop iteration (the shader's per-pass budget)
//   void count_hint_hit(), count_walk_step()
// C++ includes this file inside a class body (locate_detail::HintedWalk), GLSL at file scope;
// each includes it once, so it has no include guard.

// The cell containing `p` found by walking from `hint`, or kNoCell.
CYLACC_GPU_FN uint walk_locate(vec3 p, uint hint) {
    uint cell = hint;
    for (uint tested = 0u; tested < kWalkMaxCells; ++tested) {
        count_step();
        uint verdict = walk_test_cell(cell, p);
        if (verdict == kWalkInside) {
            if (tested == 0u) count_hint_hit();
            return cell;
        }
        if (verdict >= kHexFaceCount) return kNoCell;
        uint next = cell_neighbour(cell, verdict);
        if (next == kNoCell) return kNoCell;
        count_walk_step();
        cell = next;
    }
    return kNoCell;
}
