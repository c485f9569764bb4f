// The elements the ray caster reads from its sections, one reader per element type: the
// records of format/geometry/gpu_mesh.h, format/geometry/grid_layout.h and format/geometry/bvh_layout.h in their archive
// layout (std430 equals it; tests/runtime/gpu_shared_test.cpp checks), and plain u32 and f32.
// Element `i` must exist: callers check it against the section's element count first
// (section_has), as a descriptor's robustness would not apply to raw addresses.
//
// Needs, before the include: device_address.glsl and its requirements.
#ifndef CYLACC_SHADERS_SECTION_ELEMENTS_GLSL
#define CYLACC_SHADERS_SECTION_ELEMENTS_GLSL

#include "format/geometry/bvh_layout.h"
#include "format/geometry/gpu_mesh.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/periodic_fold.h"

layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer U32Ref { uint value; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer F32Ref { float value; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer MeshPositionRef { MeshPosition value; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer MeshHexRef { MeshHex value; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer GridTopCellRef { GridTopCell value; };
layout(buffer_reference, std430, buffer_reference_align = 8) readonly buffer GridLeafRef { GridLeaf value; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer BvhNodeRef { BvhNode value; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer PeriodicTurnRef { PeriodicTurn value; };

// Whether `i` indexes a section; element counts may exceed 32 bits, indices never do.
bool section_has(SectionBinding b, uint i) { return uint64_t(i) < section_element_count(b); }

uint section_u32(SectionBinding b, uint i) { return U32Ref(section_element_address(b, i)).value; }
float section_f32(SectionBinding b, uint i) { return F32Ref(section_element_address(b, i)).value; }
MeshPosition section_position(SectionBinding b, uint i) { return MeshPositionRef(section_element_address(b, i)).value; }
MeshHex section_hex(SectionBinding b, uint i) { return MeshHexRef(section_element_address(b, i)).value; }
GridTopCell section_top_cell(SectionBinding b, uint i) { return GridTopCellRef(section_element_address(b, i)).value; }
GridLeaf section_leaf(SectionBinding b, uint i) { return GridLeafRef(section_element_address(b, i)).value; }
BvhNode section_bvh_node(SectionBinding b, uint i) { return BvhNodeRef(section_element_address(b, i)).value; }
PeriodicTurn section_periodic_turn(SectionBinding b, uint i) { return PeriodicTurnRef(section_element_address(b, i)).value; }

#endif  // CYLACC_SHADERS_SECTION_ELEMENTS_GLSL
