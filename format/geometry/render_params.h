// The parameters of one ray-casting dispatch (shaders/raycast.comp), one definition for C++ and
// GLSL (format/geometry/gpu_shared.h gives the rules). The host writes one RenderParams into a small
// device buffer; the push constant is only its address (RaycastPush), since the block is larger
// than the 128 bytes of push constants Vulkan guarantees.
//
// RenderParams (640 B, 40 rows)
//   row 0   eye_step        eye.xyz (f32)            step (f32): sampling distance
//   row 1   forward_sor     forward.xyz              step / reference step
//   row 2   right_term      right_extent.xyz         termination alpha (≤ 2; > 1: never)
//   row 3   up_invw         up_extent.xyz            1 / width
//   row 4   box_lo          part box minimum.xyz     1 / height
//   row 5   box_hi          part box maximum.xyz     reserved, zero
//   row 6   tf              lo, 1 / (hi − lo)        reserved, zero (×2)
//   row 7   image (u32)     width, height, max samples per ray, point count (locate mode)
//   rows 8-11   grid        the grid's GridHeader as the archive stores it (format/geometry/grid_layout.h);
//                           zero for BVHs
//   rows 12-13  positions   SectionBinding, Vec3f (12 B) per vertex, axis frame (format/geometry/gpu_mesh.h)
//   rows 14-15  hexes       SectionBinding, 8 × u32 (32 B) per cell, VTK order
//   rows 16-17  field       SectionBinding, f32 per vertex: the frame being rendered (per cell
//                           with kInterpolationCellConstant)
//   rows 18-19  nodes       grids: GridTopCell (16 B); BVHs: BvhNode (32 B)
//   rows 20-21  leaves      grids: GridLeaf (8 B); BVHs: unused, empty
//   rows 22-23  refs        SectionBinding, u32 mesh cell indices
//   row 24  tables (u64)    x: address of a TfTableEntries (the TfTable's rgba); y: address of the
//                           input points (locate mode: vec4 per point, xyz used), else 0
//   row 25  outputs (u64)   x: address of width × height vec4 RGBA (premultiplied);
//                           y: address of width × height RaycastCounters (render mode: always,
//                           they are the ray's state between passes; locate mode: the counters)
//   row 26  march (u32)     samples per pass, loop iterations per pass, shading (1: gradient
//                           shading with the kShading* terms, 0: none), reserved
//   rows 27-28  neighbours  SectionBinding, u32: the cell_neighbours section as 6 entries per
//                           cell (format/geometry/cell_neighbours.h); read only with kCoherent = 1
//   rows 29-30  periodic    SectionBinding, PeriodicTurn (8 B) per copy: a periodic archive's
//                           periodic_turns section (format/geometry/periodic_fold.h); no elements:
//                           the archive holds the whole mesh and nothing is folded
//   rows 31-32  turn_cos    SectionBinding, f32 per field value: the part of a world vector
//   rows 33-34  turn_sin    component that turns with the copy (format/archive/field_spec.h's
//                           SampledField); no elements: the field is the same in every copy
//   rows 35-36  residuals   SectionBinding, Vec3f (12 B) per vertex: the position_residuals of a
//                           two-float archive (format/geometry/cell_mesh.h), read only by the
//                           CYLACC_TWO_FLOAT variant of raycast.comp; no elements otherwise
//   row 37  point_lo (u64)  x: address of the input points' residuals (locate mode with the
//                           two-float variant: vec4 per point, xyz the lo part of SplitPoint),
//                           else 0; y: reserved, zero
//   rows 38-39  double_cells  SectionBinding, u32: the double_cells section of a two-float
//                           archive, bit c % 32 of word c / 32 for cell c (format/geometry/cell_mesh.h,
//                           CellMeshView::cell_in_double); no elements: every cell in double
//
// Resumable marching. lavapipe (Mesa 22.3 gallivm) ends every loop of an invocation once all its
// loops together have run 65535 iterations (LP_MAX_TGSI_LOOP_ITERATIONS, one counter shared by
// the 8 lanes of a SIMD group), which a ray of hundreds of samples through a deep BVH exceeds.
// So a render is a sequence of passes over the same outputs: the host zeroes them, and each pass
// advances every unfinished ray by at most `samples per pass` samples, fewer once the loop
// iterations it counted (samples, BVH steps, cells of a leaf, Newton steps) reach `loop
// iterations per pass`; the budget is checked before each sample, so a pass always takes at least
// one and overruns by at most one sample's work. Between passes the RGBA output holds the colour
// accumulated so far and RaycastCounters the counters so far; the next sample index is the first
// one plus the samples taken, since every sample counts. A finished ray gets kRayDone and the host
// dispatches again until every ray has it. The samples, their order and the compositing are those
// of one uninterrupted march, so the result is too.
//
// Everything the shader indexes with data read from a section (cell indices, vertex indices,
// node and leaf indices, reference ranges) is checked against the binding's element count, not
// against counts the structure's header claims, so a hostile section can at worst give a wrong
// image, never an out-of-bounds read (format/geometry/locate.h does the same on the CPU).
#ifndef CYLACC_FORMAT_RENDER_PARAMS_H
#define CYLACC_FORMAT_RENDER_PARAMS_H

#include "format/geometry/gpu_mesh.h"
#include "format/geometry/gpu_shared.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/periodic_fold.h"

CYLACC_GPU_NAMESPACE_BEGIN

// Specialization constants of raycast.comp (0 and 1 are the workgroup size).
CYLACC_GPU_CONST(uint, kRaycastStructureId, 2u);      // kStructure*
CYLACC_GPU_CONST(uint, kRaycastInterpolationId, 3u);  // kInterpolation*
// 0: no counters, 1: write RaycastCounters. Render mode writes them whatever the value (they are
// the rays' state between passes), so the renderer always sets 1.
CYLACC_GPU_CONST(uint, kRaycastCountersId, 4u);
CYLACC_GPU_CONST(uint, kRaycastModeId, 5u);           // kMode*
// 1: coherent location (format/geometry/hinted_walk.glsl): each sample walks from the cell the
// ray's previous sample was found in, across the neighbours binding, before the structure is asked.
CYLACC_GPU_CONST(uint, kRaycastCoherentId, 6u);

CYLACC_GPU_CONST(uint, kStructureCartesianGrid, 0u);
CYLACC_GPU_CONST(uint, kStructureCylindricalGrid, 1u);
CYLACC_GPU_CONST(uint, kStructureCartesianBvh, 2u);
CYLACC_GPU_CONST(uint, kStructureCylindricalBvh, 3u);

CYLACC_GPU_CONST(uint, kInterpolationTrilinear, 0u);      // with the predicate's (u, v, w)
CYLACC_GPU_CONST(uint, kInterpolationInverseDistance, 1u);  // the paper's weighting
// The field binding holds one value per cell; a sample takes its cell's value as it is.
CYLACC_GPU_CONST(uint, kInterpolationCellConstant, 2u);

// kModeRender: one ray per pixel. kModeLocate: invocation i (pixel index of a width × height
// dispatch, i < point count) locates input point i alone, as one sample of the render would
// (with kCoherent, from the hint cell whose bits the point's w holds), and writes (u, v, w,
// value) to the RGBA output and (cell, cells tested, internal nodes, leaf nodes) to the
// counters' first row; it lets tests compare the traversal at given points.
CYLACC_GPU_CONST(uint, kModeRender, 0u);
CYLACC_GPU_CONST(uint, kModeLocate, 1u);

// RaycastCounters.status bits.
CYLACC_GPU_CONST(uint, kRayHitBox, 1u);      // the ray met the part's box
CYLACC_GPU_CONST(uint, kRayTerminated, 2u);  // stopped early, pixel saturated
CYLACC_GPU_CONST(uint, kRayTruncated, 4u);   // stopped by the sample cap before leaving the box
// A pass's march loop ended with none of its exit conditions met and its budget not used up: the
// driver cut it (lavapipe's loop limit, above). Resumable marching keeps every pass far below
// that limit, so this is a safety net: the ray is finished as it stands, and counted.
CYLACC_GPU_CONST(uint, kRayCutShort, 8u);
// The ray needs no further pass (set on every ray that left the box, terminated, was truncated
// or was cut short).
CYLACC_GPU_CONST(uint, kRayDone, 16u);

// Default budgets of one pass. Per lane at most kDefaultLoopIterationsPerPass plus one sample's
// work (a few hundred iterations for a valid structure); even if the 8 lanes of a SIMD group
// diverged completely and the driver's shared counter summed them, 8 × (4096 + 4000) < 65535.
CYLACC_GPU_CONST(uint, kDefaultSamplesPerPass, 1024u);
CYLACC_GPU_CONST(uint, kDefaultLoopIterationsPerPass, 4096u);

// Sample k of a ray sits at (k + ½)·step; k stays below 2^24, where float still counts in ones
// (runtime/render/ray_sampling.h).
CYLACC_GPU_CONST(uint, kMaxSampleIndex, 16777216u);

// Gradient shading (runtime/render/ray_sampling.h, shade_headlight): a headlight Phong term on the
// gradient of the trilinear interpolant in the sample's cell, two-sided, colour × (ambient +
// diffuse·|cos|) + specular·|cos|^shininess, each component clamped to 1; opacity unchanged.
CYLACC_GPU_CONST(float, kShadingAmbient, 0.35f);
CYLACC_GPU_CONST(float, kShadingDiffuse, 0.65f);
CYLACC_GPU_CONST(float, kShadingSpecular, 0.25f);
CYLACC_GPU_CONST(float, kShadingShininess, 24.0f);

// Entries of the transfer function's table (runtime/render/transfer_function.h, TfTable).
CYLACC_GPU_CONST(uint, kTfTableSize, 256u);

CYLACC_GPU_STRUCT(TfTableEntries) {
    vec4 rgba[kTfTableSize];  // entry i: the colour at value lo + i/(N−1)·(hi − lo)
}
CYLACC_GPU_STRUCT_END(TfTableEntries, 256);

CYLACC_GPU_STRUCT(RenderParams) {
    vec4 eye_step;
    vec4 forward_sor;
    vec4 right_term;
    vec4 up_invw;
    vec4 box_lo;
    vec4 box_hi;
    vec4 tf;
    uvec4 image;
    GridHeader grid;
    SectionBinding positions;
    SectionBinding hexes;
    SectionBinding field;
    SectionBinding nodes;
    SectionBinding leaves;
    SectionBinding refs;
    u64vec2 tables;
    u64vec2 outputs;
    uvec4 march;
    SectionBinding neighbours;
    SectionBinding periodic;
    SectionBinding turn_cos;
    SectionBinding turn_sin;
    SectionBinding residuals;
    u64vec2 point_lo;
    SectionBinding double_cells;
}
CYLACC_GPU_STRUCT_END(RenderParams, 40);

// Per pixel, with counters on (saturating at 2^32 − 1).
//   row 0  work   samples taken, cells tested, internal nodes visited, leaf nodes visited
//   row 1  misc   samples found in a cell, invalid references (hostile data: an index out of
//                 range, the BVH stack or loop bound hit), predicate non-convergences, status
//                 (kRay* bits)
//   row 2  walk   the ray's hint: the cell its last sample was found in (kNoCell: none; carried
//                 between passes, so a resumed ray walks as an uninterrupted one), samples whose
//                 hint cell contained them, steps to a neighbour, walks that gave up (the
//                 structure answered); zero with kCoherent = 0
//   row 3  fold   a periodic archive's copy: the hint's (render mode; carried between passes
//                 with the hint), the found point's (locate mode); structure queries in a copy
//                 beside the window's (LocateCounters::fold_retries); reserved, zero (×2)
CYLACC_GPU_STRUCT(RaycastCounters) {
    uvec4 work;
    uvec4 misc;
    uvec4 walk;
    uvec4 fold;
}
CYLACC_GPU_STRUCT_END(RaycastCounters, 4);

CYLACC_GPU_STRUCT(RaycastPush) {
    u64vec2 params;  // x: device address of the RenderParams; y: reserved, zero
}
CYLACC_GPU_STRUCT_END(RaycastPush, 1);

CYLACC_GPU_NAMESPACE_END


#endif  // CYLACC_FORMAT_RENDER_PARAMS_H
