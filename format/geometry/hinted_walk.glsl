// Coherent point location: from a hint cell (the cell the previous sample of the ray, or the
// previous point of a batch, was found in) across faces towards the point, one text for the CPU
// (format/geometry/locate.h) and the shaders (shaders/raycast_walk.glsl), so both test the same
// cells in the same order.
//
// First a stride: the linear estimate of p's (u, v, w) in the hint cell (one Newton step from its
// centre, exact for a parallelepiped) says how many whole cells beyond each face p lies, and the
// walk crosses that many faces without testing the cells in between: the samples of a ray at the
// paper's sampling distance lie one to three cells apart in the pump's thin cells, and each test
// skipped is a Newton solve saved. Crossing a face whose far cell numbers its faces otherwise
// (the cell across is found from the neighbour entry that points back) turns the stride onto the
// far cell's face for the same direction; the other axes' faces are not known there, so the
// stride stops at the end of that axis. The stride only chooses where testing starts: a wrong
// estimate costs steps back, never a wrong answer.
//
// Then each step tests one cell with the predicate in its walk mode (HexMode::kWalk), so that an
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
//   vec3 walk_estimate(uint cell, vec3 p)    hex_detail::direction_estimate in `cell` (the centre,
//                                            (½, ½, ½), for a bad index)
//   uint cell_neighbour(uint cell, uint face)  the cell across `face`, kNoCell when none or when
//                                            the entry lies outside the section (counted)
//   void count_step()                        one loop iteration (the shader's per-pass budget)
//   void count_hint_hit(), count_walk_step(), count_estimate()
// C++ includes this file inside a class body (locate_detail::HintedWalk), GLSL at file scope;
// each includes it once, so it has no include guard.

// The face of `cell` across which `from` lies: where the walk entered it (kHexFaceCount: none).
CYLACC_GPU_FN uint entry_face(uint cell, uint from) {
    for (uint f = 0u; f < kHexFaceCount; ++f) {
        if (cell_neighbour(cell, f) == from) return f;
    }
    return kHexFaceCount;
}

// One stride from `from`: stride_cells of the estimate's coordinate along each of u, v, w in
// turn, across the faces that coordinate leaves by. Stops after an axis on which a far cell's
// faces were numbered otherwise. kNoCell at a face with no neighbour: the point lies a whole
// cell beyond the mesh's boundary there. At most 3 · kWalkMaxStride crossings, each a walk step.
CYLACC_GPU_FN uint stride_once(uint from, vec3 p) {
    count_estimate();
    vec3 e = walk_estimate(from, p);
    int offsets[3] = {stride_cells(e.x), stride_cells(e.y), stride_cells(e.z)};
    uint cell = from;
    for (uint axis = 0u; axis < 3u; ++axis) {
        int n = offsets[axis];
        if (n == 0) continue;
        uint face = 2u * (2u - axis) + (n > 0 ? 1u : 0u);  // u: faces 4, 5; v: 2, 3; w: 0, 1
        bool renumbered = false;
        for (int k = 0; k < kWalkMaxStride && k < (n > 0 ? n : -n); ++k) {
            uint next = cell_neighbour(cell, face);
            if (next == kNoCell) return kNoCell;
            uint back = cell_neighbour(next, face ^ 1u) == cell ? face ^ 1u : entry_face(next, cell);
            if (back >= kHexFaceCount) return next;
            renumbered = renumbered || back != (face ^ 1u);
            count_walk_step();
            cell = next;
            face = back ^ 1u;
        }
        if (renumbered) return cell;
    }
    return cell;
}

// The cell the walk tests first: strides from `hint` until the estimate lies in the cell reached
// (a graded mesh's next cells are larger or smaller than the one the estimate was made in, so
// a second estimate where the first stride ended corrects the count), at most
// kWalkMaxEstimates; kNoCell when a stride met the boundary.
CYLACC_GPU_FN uint walk_stride(uint hint, vec3 p) {
    uint cell = hint;
    for (uint round = 0u; round < kWalkMaxEstimates; ++round) {
        uint next = stride_once(cell, p);
        if (next == cell || next == kNoCell) return next;
        cell = next;
    }
    return cell;
}

// The cell containing `p` found by walking from `hint`, or kNoCell.
CYLACC_GPU_FN uint walk_locate(vec3 p, uint hint) {
    uint cell = walk_stride(hint, p);
    if (cell == kNoCell) return kNoCell;
    for (uint tested = 0u; tested < kWalkMaxCells; ++tested) {
        count_step();
        uint verdict = walk_test_cell(cell, p);
        if (verdict == kWalkInside) {
            if (tested == 0u && cell == hint) count_hint_hit();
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
