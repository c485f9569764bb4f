// Buffer device address access to sections (format/geometry/gpu_shared.h, SectionBinding). Every section
// is reached this way, whatever its size: a storage-buffer descriptor could not span more than
// maxStorageBufferRange (128 MiB on lavapipe), an address can span the whole allocation, and a
// section too large for one allocation is chunked, with a table of chunk addresses.
//
// Needs, before the include:
//   #extension GL_EXT_buffer_reference : require
//   #extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#ifndef CYLACC_SHADERS_DEVICE_ADDRESS_GLSL
#define CYLACC_SHADERS_DEVICE_ADDRESS_GLSL

#include "format/geometry/gpu_shared.h"

layout(buffer_reference, std430, buffer_reference_align = 8) readonly buffer ChunkTable {
    uint64_t chunk[];
};

// The device address of element `i` of the section. `i` must be below the element count (row 0
// y); the caller checks, as a descriptor's robustness would not apply to raw addresses.
uint64_t section_element_address(SectionBinding b, uint i) {
    uint64_t stride = uint64_t(b.element.x);
    uint shift = b.element.y;
    if (shift >= kSectionUnsplit) {
        return b.address.x + uint64_t(i) * stride;
    }
    uint64_t chunk_base = ChunkTable(b.address.x).chunk[i >> shift];
    return chunk_base + uint64_t(i & ((1u << shift) - 1u)) * stride;
}

uint64_t section_element_count(SectionBinding b) { return b.address.y; }

#endif  // CYLACC_SHADERS_DEVICE_ADDRESS_GLSL
