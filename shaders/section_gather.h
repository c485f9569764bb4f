// The push constants of shaders/section_gather.comp, the runtime's self-test kernel; one
// definition for C++ and GLSL (format/geometry/gpu_shared.h explains the rules).
//
//   row 0     image.x  u32  width in pixels      image.y  u32  height in pixels
//             image.z  u32  index multiplier     image.w  u32  reserved, zero
//   rows 1-2  source   SectionBinding of u32 elements
//   row 3     results.x u64  address of width*height u32 results (row-major)
//             results.y u64  reserved, zero
//
// Pixel (x, y) writes source[(p * multiplier + salt) % count] + p, p = y * width + x, where salt
// is specialization constant 2, so a wrong address, chunk split, tile origin, push constant or
// specialization constant each gives a different image.
#ifndef CYLACC_SHADERS_SECTION_GATHER_H
#define CYLACC_SHADERS_SECTION_GATHER_H

#include "format/geometry/gpu_shared.h"

CYLACC_GPU_NAMESPACE_BEGIN

CYLACC_GPU_CONST(uint, kSectionGatherSaltId, 2u);

CYLACC_GPU_STRUCT(SectionGatherParams) {
    uvec4 image;
    SectionBinding source;
    u64vec2 results;
}
CYLACC_GPU_STRUCT_END(SectionGatherParams, 4);

CYLACC_GPU_NAMESPACE_END

#endif  // CYLACC_SHADERS_SECTION_GATHER_H
