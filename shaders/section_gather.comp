#version 460
// The runtime's self-test kernel (tests/runtime): a gather through buffer device address from a
// possibly chunked section, over an image dispatched in tiles. shaders/section_gather.h says
// what each pixel computes.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#include "shaders/device_address.glsl"
#include "shaders/section_gather.h"

// Workgroup size comes from the runtime (compute_kernel.h, ids 0 and 1), which tiles in
// whole workgroups.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z = 1) in;
layout(constant_id = 2) const uint kSalt = 0u;

layout(push_constant) uniform Push {
    SectionGatherParams params;
};

layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer U32In {
    uint value;
};
layout(buffer_reference, std430, buffer_reference_align = 4) writeonly buffer U32Out {
    uint values[];
};

void main() {
    // gl_GlobalInvocationID includes the tile's base workgroup (vkCmdDispatchBase), so it is
    // the pixel itself; a tile at the image edge overhangs it.
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (pixel.x >= params.image.x || pixel.y >= params.image.y) {
        return;
    }
    uint p = pixel.y * params.image.x + pixel.x;
    uint count = uint(section_element_count(params.source));
    uint i = (p * params.image.z + kSalt) % count;
    uint v = U32In(section_element_address(params.source, i)).value;
    U32Out(params.results.x).values[p] = v + p;
}
