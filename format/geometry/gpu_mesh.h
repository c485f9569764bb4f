// The mesh sections as the shaders read them, and the answer "no cell", one definition for C++
// and GLSL (format/geometry/gpu_shared.h gives the rules).
//
//   positions  Vec3f (12 B) per vertex, axis frame: x, y, z (f32)
//   hexes      Hex (32 B) per cell: 8 vertex indices (u32), VTK order (format/geometry/hex.h)
//   fields     f32 per vertex
//
// C++ reads positions and hexes as Vec3f and Hex (format/geometry/cell_mesh.h), types with arithmetic
// that GLSL cannot share; the shaders read them as MeshPosition and MeshHex, declared here for
// GLSL only. The static_asserts below pin the C++ side of those layouts and
// tests/runtime/gpu_shared_test.cpp checks the GLSL side against them in the compiled shaders.
#ifndef CYLACC_FORMAT_GPU_MESH_H
#define CYLACC_FORMAT_GPU_MESH_H

#include "format/geometry/gpu_shared.h"

CYLACC_GPU_NAMESPACE_BEGIN

// What a point location returns when no cell contains the point (and what no valid cell index
// is: a mesh has fewer than 2^32 − 1 cells).
CYLACC_GPU_CONST(uint, kNoCell, 0xffffffffu);

CYLACC_GPU_NAMESPACE_END

#ifdef __cplusplus
#include <cstddef>

#include "format/geometry/hex.h"
#include "format/geometry/vec3.h"

static_assert(sizeof(cylacc::Vec3f) == 12 && alignof(cylacc::Vec3f) == 4);
static_assert(offsetof(cylacc::Vec3f, y) == 4 && offsetof(cylacc::Vec3f, z) == 8);
static_assert(sizeof(cylacc::Hex) == 32 && alignof(cylacc::Hex) == 4);
#else
struct MeshPosition {
    float x;
    float y;
    float z;
};
struct MeshHex {
    uint vertex[8];
};
#endif

#endif  // CYLACC_FORMAT_GPU_MESH_H
