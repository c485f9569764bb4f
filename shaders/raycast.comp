#version 460
// The paper's ray caster (its sections 3 and 7.3) over one part, one ray per pixel: samples
// evenly spaced inside the part's box (runtime/render/ray_sampling.h), each located through the
// acceleration structure the specialization constant kStructure names (raycast_grid.glsl,
// raycast_bvh.glsl: the order and the counting of format/geometry/locate.h), interpolated (trilinear in
// the predicate's (u, v, w), or inverse distance), mapped by the transfer-function table,
// corrected for the step and composited front to back until the pixel saturates.
//
// Every loop is bounded whatever the data: samples by the per-ray cap and the 2^24 sample
// index, a leaf's cells by the reference count, BVH traversal by the node count with a fixed
// stack, Newton by its iteration count; and a render is resumable (format/geometry/render_params.h): a
// pass stops a ray once it has used the pass's budget of samples or of loop iterations, counted in
// W.loop_iterations, and the next pass resumes it at the same sample. format/geometry/render_params.h
// describes the inputs and outputs.
//
// Compiled twice (shaders/CMakeLists.txt): raycast for float32 archives, and with CYLACC_TWO_FLOAT
// raycast_two_float for archives with two-float positions, whose cells are tested in double
// (raycast_mesh.glsl). Only the second uses double, so only it needs shaderFloat64.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#include "shaders/device_address.glsl"
#include "format/geometry/render_params.h"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z = 1) in;
layout(constant_id = 2) const uint kStructure = 0u;      // kStructure*
layout(constant_id = 3) const uint kInterpolation = 0u;  // kInterpolation*
layout(constant_id = 4) const uint kCounters = 1u;       // locate mode: write RaycastCounters
layout(constant_id = 5) const uint kMode = 0u;           // kModeRender or kModeLocate
layout(constant_id = 6) const uint kCoherent = 0u;       // 1: walk from the ray's hint first

layout(push_constant) uniform Push {
    RaycastPush push;
};

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer RenderParamsRef {
    RenderParams params;
};
layout(buffer_reference, std430, buffer_reference_align = 16) writeonly buffer Vec4OutRef {
    vec4 v[];
};
layout(buffer_reference, std430, buffer_reference_align = 16) writeonly buffer CountersOutRef {
    RaycastCounters v[];
};
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer Vec4InRef {
    vec4 v[];
};
// Render mode: the outputs are also the rays' state between passes (format/geometry/render_params.h).
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Vec4StateRef {
    vec4 v[];
};
layout(buffer_reference, std430, buffer_reference_align = 16) buffer CountersStateRef {
    RaycastCounters v[];
};

// Work of the current ray (or point), the counters of format/geometry/locate.h.
struct RaycastWork {
    uint cells_tested;
    uint internal_nodes;
    uint leaf_nodes;
    uint not_converged;
    uint invalid_references;
    uint hint_hits;
    uint walk_steps;
    uint fallbacks;
    uint fold_retries;
    // Loop iterations of this invocation (samples, BVH steps, cells of a leaf, Newton steps),
    // against the pass's budget; not carried between passes.
    uint loop_iterations;
};

RenderParams P;
RaycastWork W;
// The cell the ray's last sample was found in (kNoCell: none), where the next walk starts; in a
// periodic archive, the copy it was found in.
uint g_hint = kNoCell;
uint g_hint_copy = 0u;
// The last sample located: the copy it lies in and its position turned into the stored sector.
uint g_copy = 0u;
vec3 g_sector_point = vec3(0.0f);

#include "shaders/raycast_mesh.glsl"
#include "shaders/raycast_grid.glsl"
#include "shaders/raycast_bvh.glsl"
#include "shaders/raycast_walk.glsl"
#include "shaders/raycast_sampling.glsl"

const bool kIsGrid = kStructure == kStructureCartesianGrid || kStructure == kStructureCylindricalGrid;
const bool kIsCylindrical = kStructure == kStructureCylindricalGrid || kStructure == kStructureCylindricalBvh;

// structure_coordinates of format/geometry/locate.h.
vec3 structure_coordinates(vec3 p) {
    if (kIsCylindrical) {
        return vec3(cyl_radius(p.x, p.y), cyl_atan2(p.y, p.x), p.z);
    }
    return p;
}

// The structure's answer for p (locate of format/geometry/locate.h).
uint structure_locate(vec3 p) {
    vec3 q = structure_coordinates(p);
    return kIsGrid ? grid_locate(p, q) : bvh_locate(p, q);
}

// A periodic archive's copy count, 0 when nothing is folded (format/geometry/periodic_fold.h).
uint periodic_copies() {
    uint64_t n = section_element_count(P.periodic);
    return n < uint64_t(kPeriodicMinCopies) || n > uint64_t(kPeriodicMaxCopies) ? 0u : uint(n);
}

// locate, or with kCoherent locate_hinted, of format/geometry/locate.h; the answer becomes the hint.
// In a periodic archive locate_periodic: the walk in the hint's copy, then the structure in the
// window's copy and the two beside it.
uint locate_cell(vec3 p) {
    g_copy = 0u;
    g_sector_point = p;
    uint copies = periodic_copies();
    // locate_periodic passes no residual: a point folded into the sector is its float turn.
    if (copies != 0u) g_point_residual = vec3(0.0f);
    if (copies == 0u) {
        if (kCoherent != 0u && g_hint != kNoCell) {
            uint cell = walk_locate(p, g_hint);
            if (cell != kNoCell) {
                g_hint = cell;
                return cell;
            }
            ++W.fallbacks;
        }
        g_hint = structure_locate(p);
        return g_hint;
    }
    if (kCoherent != 0u && g_hint != kNoCell && g_hint_copy < copies) {
        vec3 q = periodic_unturn(p, section_periodic_turn(P.periodic, g_hint_copy));
        uint cell = walk_locate(q, g_hint);
        if (cell != kNoCell) {
            g_hint = cell;
            g_copy = g_hint_copy;
            g_sector_point = q;
            return cell;
        }
        ++W.fallbacks;
    }
    uint first = periodic_window_copy(cyl_atan2(p.y, p.x), copies);
    uint tries = periodic_tries(section_periodic_turn(P.periodic, 0u).reach);
    for (uint attempt = 0u; attempt < tries; ++attempt) {
        uint k = periodic_try_copy(first, attempt, copies);
        if (k == kNoCell) continue;
        if (attempt != 0u) ++W.fold_retries;
        vec3 q = periodic_unturn(p, section_periodic_turn(P.periodic, k));
        uint cell = structure_locate(q);
        if (cell != kNoCell) {
            g_hint = cell;
            g_hint_copy = k;
            g_copy = k;
            g_sector_point = q;
            return cell;
        }
    }
    g_hint = kNoCell;
    return kNoCell;
}

// Copy g_copy's value of stored slot i (a vertex, or a cell): the sector's, or a world vector
// component turned with the copy (format/archive/field_spec.h's SampledField turn parts).
float copy_value(uint i, float value) {
    if (g_copy == 0u || !section_has(P.turn_cos, i) || !section_has(P.turn_sin, i)) return value;
    PeriodicTurn t = section_periodic_turn(P.periodic, g_copy);
    precise float turned = value + (t.cos_turn - 1.0f) * section_f32(P.turn_cos, i) + t.sin_turn * section_f32(P.turn_sin, i);
    return turned;
}

// The value of a piecewise-constant cell field (kInterpolationCellConstant: one value per cell)
// in `cell`; false when the field is shorter than the cell index.
bool cell_constant_value(uint cell, out float value) {
    value = 0.0f;
    if (!section_has(P.field, cell)) {
        ++W.invalid_references;
        return false;
    }
    value = copy_value(cell, section_f32(P.field, cell));
    return true;
}

// The field at p, if some cell contains it; with `shading`, also the gradient of the trilinear
// interpolant in that cell (whatever the interpolation, as the CPU reference takes it). A
// piecewise-constant cell field has no gradient inside a cell: zero, as on the CPU.
bool sample_value(vec3 p, bool shading, out float value, out vec3 gradient) {
    value = 0.0f;
    gradient = vec3(0.0f);
    uint cell = locate_cell(p);
    if (cell == kNoCell) return false;
    if (kInterpolation == kInterpolationCellConstant) return cell_constant_value(cell, value);
    float values[8];
    if (!mesh_cell_values(values)) return false;
    for (int k = 0; k < 8; ++k) values[k] = copy_value(g_cell_vertices[k], values[k]);
    if (kInterpolation == kInterpolationInverseDistance) {
        value = mesh_interpolate_inverse_distance(values, g_sector_point);
    } else {
        value = interpolate_trilinear(values, g_cell_uvw);
    }
    if (shading) {
        gradient = hex_trilinear_gradient(g_cell_corners, values, clamp(g_cell_uvw, vec3(0.0f), vec3(1.0f)));
        if (g_copy != 0u) gradient = periodic_turn(gradient, section_periodic_turn(P.periodic, g_copy));
    }
    return true;
}

uint saturating_add(uint a, uint b) { return a + b < a ? 0xffffffffu : a + b; }

void locate_point(uint index) {
    vec4 input_point = Vec4InRef(P.tables.y).v[index];
    vec3 p = input_point.xyz;
    g_hint = floatBitsToUint(input_point.w);
    g_hint_copy = 0u;
#ifdef CYLACC_TWO_FLOAT
    // The point's lo part (a SplitPoint), when the host gave one.
    if (P.point_lo.x != uint64_t(0)) g_point_residual = Vec4InRef(P.point_lo.x).v[index].xyz;
#endif
    float value = 0.0f;
    uint cell = locate_cell(p);
    if (cell != kNoCell && kInterpolation == kInterpolationCellConstant) {
        cell_constant_value(cell, value);
    } else if (cell != kNoCell) {
        float values[8];
        if (mesh_cell_values(values)) {
            for (int k = 0; k < 8; ++k) values[k] = copy_value(g_cell_vertices[k], values[k]);
            value = kInterpolation == kInterpolationInverseDistance ? mesh_interpolate_inverse_distance(values, g_sector_point)
                                                                    : interpolate_trilinear(values, g_cell_uvw);
        }
    }
    Vec4OutRef(P.outputs.x).v[index] = vec4(cell == kNoCell ? vec3(0.0f) : g_cell_uvw, value);
    if (kCounters != 0u) {
        CountersOutRef(P.outputs.y).v[index] = RaycastCounters(
            uvec4(cell, W.cells_tested, W.internal_nodes, W.leaf_nodes),
            uvec4(cell == kNoCell ? 0u : 1u, W.invalid_references, W.not_converged, 0u),
            uvec4(g_hint, W.hint_hits, W.walk_steps, W.fallbacks), uvec4(g_copy, W.fold_retries, 0u, 0u));
    }
}

void main() {
    // Through a named reference: glslang 11.12/11.13 crash in their `precise` propagation on
    // a member access of a reference constructed in the same expression.
    RenderParamsRef params_ref = RenderParamsRef(push.params.x);
    P = params_ref.params;
    W = RaycastWork(0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u);
    // gl_GlobalInvocationID includes the tile's base workgroup (vkCmdDispatchBase), so it is the
    // pixel itself; edge tiles overhang the image.
    uvec2 pixel = gl_GlobalInvocationID.xy;
    uint width = P.image.x;
    if (pixel.x >= width || pixel.y >= P.image.y) return;
    uint index = pixel.y * width + pixel.x;
    if (kMode == kModeLocate) {
        if (index < P.image.w) locate_point(index);
        return;
    }

    // 0. The ray's state after the passes before this one (zero before the first).
    Vec4StateRef rgba_ref = Vec4StateRef(P.outputs.x);
    CountersStateRef counters_ref = CountersStateRef(P.outputs.y);
    RaycastCounters state = counters_ref.v[index];
    uint status = state.misc.w;
    if ((status & kRayDone) != 0u) return;
    vec4 acc = rgba_ref.v[index];
    uint samples = state.work.x;
    uint found = state.misc.x;
    W = RaycastWork(state.work.y, state.work.z, state.work.w, state.misc.z, state.misc.y, state.walk.y, state.walk.z,
                    state.walk.w, state.fold.y, 0u);
    // Zero before the first pass means cell 0 only if a sample was taken.
    g_hint = samples == 0u ? kNoCell : state.walk.x;
    g_hint_copy = state.fold.x;

    // 1. The ray and its interval inside the part's box, recomputed each pass (the same floats).
    RaySetup ray = generate_ray(pixel.x, pixel.y);
    float t0;
    float t1;
    if (!intersect_ray_box(ray.origin, ray.direction, P.box_lo.xyz, P.box_hi.xyz, t0, t1)) {
        status |= kRayDone;
    } else {
        status |= kRayHitBox;
        float step = P.eye_step.w;
        float step_over_reference = P.forward_sor.w;
        float termination = P.right_term.w;
        uint max_samples = P.image.z;
        uint samples_per_pass = max(P.march.x, 1u);
        uint iterations_per_pass = P.march.y;
        bool shading = P.march.z != 0u;
        TfTableRef table = TfTableRef(P.tables.x);
        // 2. March: sample k sits at (k + ½)·step, from the first at or after t0 to t1. Every
        // sample taken counts, so this pass resumes at first + samples.
        uint first = first_sample_index(t0, step);
        bool ended = false;   // an exit condition was met
        bool paused = false;  // this pass's budget is used up; the next pass goes on
        for (uint n = 0u; n <= samples_per_pass; ++n) {
            uint i = samples;
            uint k = first + i;
            float t = sample_t(k, step);
            if (k >= kMaxSampleIndex || !(t < t1)) {
                ended = true;
                break;
            }
            if (i >= max_samples) {
                status |= kRayTruncated;
                ended = true;
                break;
            }
            if (n > 0u && (n >= samples_per_pass || W.loop_iterations >= iterations_per_pass)) {
                paused = true;
                break;
            }
            ++W.loop_iterations;
            ++samples;
            // 3. Locate, interpolate, classify, composite.
            float value;
            vec3 gradient;
            if (!sample_value(sample_point(ray, t), shading, value, gradient)) continue;
            ++found;
            vec4 c = tf_lookup(table, value);
            if (shading) c = shade_headlight(c, gradient, ray.direction);
            composite(acc, c, correct_opacity(c.w, step_over_reference));
            // 4. Early termination once the pixel is saturated.
            if (acc.w >= termination) {
                status |= kRayTerminated;
                ended = true;
                break;
            }
        }
        // Neither: the driver cut the loop (kRayCutShort); the ray is finished as it stands.
        if (!ended && !paused) status |= kRayCutShort;
        if (!paused) status |= kRayDone;
    }
    rgba_ref.v[index] = acc;
    counters_ref.v[index] = RaycastCounters(uvec4(samples, W.cells_tested, W.internal_nodes, W.leaf_nodes),
                                            uvec4(found, W.invalid_references, W.not_converged, status),
                                            uvec4(g_hint, W.hint_hits, W.walk_steps, W.fallbacks),
                                            uvec4(g_hint_copy, W.fold_retries, 0u, 0u));
}
