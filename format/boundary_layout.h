#pragma once
// The boundary_surface section (kind 0x0200): the mesh's boundary triangles for display and
// for cylacc-validate's surface oracle, stored cold (zstd) as bytes. schemas/ARCHIVE.md,
// "Boundary surface", draws the same layout.
//
//   BoundarySurfaceHeader                          16 B
//   f32 positions[3 · vertex_count]                axis frame, the mesh's own float32 values
//   u32 mesh_vertex[vertex_count]                  surface vertex → mesh vertex (field lookup)
//   u32 triangles[3 · triangle_count]              surface vertex indices, outward orientation
#include <cstddef>
#include <cstdint>

namespace cylacc {

struct BoundarySurfaceHeader {
    std::uint32_t vertex_count = 0;
    std::uint32_t triangle_count = 0;
    std::uint32_t quad_count = 0;  // boundary quads the triangles come from
    std::uint32_t reserved = 0;    // must be zero
};
static_assert(sizeof(BoundarySurfaceHeader) == 16);
static_assert(offsetof(BoundarySurfaceHeader, triangle_count) == 4);
static_assert(offsetof(BoundarySurfaceHeader, quad_count) == 8);
static_assert(offsetof(BoundarySurfaceHeader, reserved) == 12);

// Bytes of a section with these counts (16 + 16·V + 12·T), in 64 bits so that hostile counts
// cannot wrap.
constexpr std::uint64_t boundary_surface_bytes(std::uint64_t vertices, std::uint64_t triangles) {
    return sizeof(BoundarySurfaceHeader) + vertices * 16 + triangles * 12;
}

}  // namespace cylacc
