// The mesh as raycast.comp reads it: positions, hexahedra and the field frame, through the
// sections of RenderParams (format/geometry/render_params.h), and the one counted cell test of
// format/geometry/locate.h (locate_test_cell). Every index read from a section is checked against the
// element count of the section it indexes before it is used.
//
// Needs, before the include: the extensions of device_address.glsl, `RenderParams P` (the
// dispatch's parameters) and `RaycastWork W` (the current ray's counters and loop iterations).
//
// Two-float archives (CYLACC_TWO_FLOAT, format/geometry/cell_mesh.h): for a cell located in double
// (P.double_cells, CellMeshView::cell_in_double) each corner's residual is read beside it
// (P.residuals) and the cell tested in double on hi + lo, the point taken as p + g_point_residual,
// as locate_test_cell_at and locate_estimate_at of format/geometry/locate.h do; the archive's
// other cells are tested in float on hi, as in a float32 archive. Interpolation, the gradient and inverse-distance weighting keep the float hi corners
// (g_cell_corners), as the CPU reference renderer's float path does: only which cell holds a
// point, and where, needs the residuals.
#ifndef CYLACC_SHADERS_RAYCAST_MESH_GLSL
#define CYLACC_SHADERS_RAYCAST_MESH_GLSL

#include "shaders/hex_predicate.glsl"
#include "shaders/section_elements.glsl"
#include "format/geometry/cell_neighbours.h"

// The cell last tested by mesh_test_cell: its vertices and corners, which interpolation reads
// once the containing cell is found (the last cell tested is the one found).
uint g_cell_vertices[8];
vec3 g_cell_corners[8];
vec3 g_cell_uvw;

// The cell whose vertices and corners g_cell_vertices and g_cell_corners hold (kNoCell: none), so
// that a walk's test of the cell its estimate was just made in reads no corner twice.
uint g_loaded_cell = kNoCell;

// The rest of the point being located beyond its float p (locate mode: the lo part of a
// SplitPoint); zero for a ray's samples, which are float, and for a point folded into the sector.
vec3 g_point_residual = vec3(0.0f);

#ifdef CYLACC_TWO_FLOAT
// Whether the cell in g_cell_corners is located in double, and then its corners as hi + lo,
// exact in double (joined).
bool g_cell_in_double = false;
dvec3 g_cell_corners_two_float[8];

// CellMeshView::cell_in_double: bit cell % 32 of word cell / 32; no word for it (no set: every
// cell), double.
bool cell_in_double(uint cell) {
    uint word = cell >> 5u;
    if (!section_has(P.double_cells, word)) return true;
    return ((section_u32(P.double_cells, word) >> (cell & 31u)) & 1u) != 0u;
}

// The point p + g_point_residual in double (joined of format/geometry/cell_mesh.h), exact.
dvec3 joined_point(vec3 p) {
    precise dvec3 x = dvec3(p) + dvec3(g_point_residual);
    return x;
}
#endif

// Loads mesh cell `cell` into g_cell_vertices and g_cell_corners; false (counted) for a bad index.
bool mesh_load_cell(uint cell) {
    if (cell == g_loaded_cell) return true;
    g_loaded_cell = kNoCell;
    if (!section_has(P.hexes, cell)) {
        ++W.invalid_references;
        return false;
    }
    MeshHex hex = section_hex(P.hexes, cell);
    for (int k = 0; k < 8; ++k) {
        uint v = hex.vertex[k];
        if (!section_has(P.positions, v)) {
            ++W.invalid_references;
            return false;
        }
        MeshPosition c = section_position(P.positions, v);
        g_cell_vertices[k] = v;
        g_cell_corners[k] = vec3(c.x, c.y, c.z);
    }
#ifdef CYLACC_TWO_FLOAT
    // load_cell_residuals: every corner's residual, checked against the residuals' own count.
    g_cell_in_double = cell_in_double(cell);
    for (int k = 0; k < 8 && g_cell_in_double; ++k) {
        uint v = g_cell_vertices[k];
        if (!section_has(P.residuals, v)) {
            ++W.invalid_references;
            return false;
        }
        MeshPosition r = section_position(P.residuals, v);
        precise dvec3 x = dvec3(g_cell_corners[k]) + dvec3(r.x, r.y, r.z);
        g_cell_corners_two_float[k] = x;
    }
#endif
    g_loaded_cell = cell;
    return true;
}

// One predicate call on mesh cell `cell`, counted as locate_test_cell_at counts it; false for a
// bad index. walk: the walk's test (HexMode::kWalk), whose outside verdict leaves in g_cell_uvw a
// (u, v, w) that names the face to walk across.
bool mesh_load_and_test_cell(uint cell, vec3 p, bool walk, out HexLocation loc) {
    loc = HexLocation(false, false, kHexOutcomeNotConverged, 0, vec3(0.0f));
    if (!mesh_load_cell(cell)) return false;
    ++W.cells_tested;
#ifdef CYLACC_TWO_FLOAT
    if (g_cell_in_double) {
        dvec3 x = joined_point(p);
        loc = hex_narrowed(walk ? locate_in_hex_walk_two_float(g_cell_corners_two_float, x)
                                : locate_in_hex_two_float(g_cell_corners_two_float, x));
    } else {
        loc = walk ? locate_in_hex_walk(g_cell_corners, p) : locate_in_hex(g_cell_corners, p);
    }
#else
    loc = walk ? locate_in_hex_walk(g_cell_corners, p) : locate_in_hex(g_cell_corners, p);
#endif
    W.loop_iterations += uint(loc.iterations) + 1u;  // Newton steps, and the final residual check
    if (!loc.converged) {
        ++W.not_converged;
    }
    g_cell_uvw = loc.uvw;
    return true;
}

// One predicate call, as locate_test_cell: whether `cell` contains p.
bool mesh_test_cell(uint cell, vec3 p) {
    HexLocation loc;
    return mesh_load_and_test_cell(cell, p, false, loc) && loc.inside;
}

// The walk's test (HintedWalk::walk_test_cell of format/geometry/locate.h): kWalkInside, the face
// p lies beyond, or kWalkLost.
uint walk_test_cell(uint cell, vec3 p) {
    HexLocation loc;
    if (!mesh_load_and_test_cell(cell, p, true, loc)) return kWalkLost;
    return loc.inside ? kWalkInside : hex_exit_face(loc.uvw);
}

// The walk's estimate (HintedWalk::walk_estimate, locate_estimate_at): hex_direction_estimate in
// `cell`, in double on hi + lo for two-float archives; the centre for a bad index.
vec3 walk_estimate(uint cell, vec3 p) {
    if (!mesh_load_cell(cell)) return vec3(0.5f);
#ifdef CYLACC_TWO_FLOAT
    if (g_cell_in_double) return vec3(hex_direction_estimate_two_float(g_cell_corners_two_float, joined_point(p)));
#endif
    return hex_direction_estimate(g_cell_corners, p);
}

// Corner values of the last tested cell; false when the field is shorter than a vertex index
// (a field section that does not belong to this mesh).
bool mesh_cell_values(out float values[8]) {
    for (int k = 0; k < 8; ++k) {
        uint v = g_cell_vertices[k];
        if (!section_has(P.field, v)) {
            ++W.invalid_references;
            return false;
        }
        values[k] = section_f32(P.field, v);
    }
    return true;
}

// interpolate_inverse_distance of format/geometry/hex_predicate.h: a point on a corner takes its value.
float mesh_interpolate_inverse_distance(float values[8], vec3 p) {
    precise float weight_sum = 0.0f;
    precise float sum = 0.0f;
    for (int i = 0; i < 8; ++i) {
        precise vec3 e = g_cell_corners[i] - p;
        precise float dist = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
        if (dist == 0.0f) {
            return values[i];
        }
        precise float wgt = 1.0f / dist;
        weight_sum += wgt;
        sum += wgt * values[i];
    }
    precise float value = sum / weight_sum;
    return value;
}

#endif  // CYLACC_SHADERS_RAYCAST_MESH_GLSL
