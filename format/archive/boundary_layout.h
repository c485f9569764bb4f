#pragma once
// The boundary_surface section (kind 0x0200): the mesh's boundary triangles for display and
// for cylacc-validate's surface oracle, stored cold (zstd) as bytes. schemas/ARCHIVE.md,
// "Boundary surface", draws the same layout; the bake writes it with encode_boundary_surface
// and SceneArchive reads it back with decode_boundary_surface (format/archive/boundary_layout.cpp).
//
//   BoundarySurfaceHeader                          16 B
//   f32 positions[3 · vertex_count]                axis frame, the mesh's own float32 values
//   u32 mesh_vertex[vertex_count]                  surface vertex → mesh vertex (field lookup)
//   u32 triangles[3 · triangle_count]              surface vertex indices, outward orientation
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/vec3.h"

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

// The section, decoded: the header and its three arrays.
struct StoredBoundarySurface {
    BoundarySurfaceHeader header;
    std::vector<Vec3f> positions;
    std::vector<std::uint32_t> mesh_vertex;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The section's bytes. The header's vertex and triangle counts are the arrays' sizes;
// `positions` and `mesh_vertex` have one element per surface vertex (std::invalid_argument
// otherwise, as for counts beyond 32 bits).
std::vector<std::byte> encode_boundary_surface(std::span<const Vec3f> positions,
                                               std::span<const std::uint32_t> mesh_vertex,
                                               std::span<const std::array<std::uint32_t, 3>> triangles,
                                               std::uint32_t quad_count);

// Reads the section's bytes. Throws InputError(subject, where + ": ...") when their length is not
// the one the header's counts give or the reserved field is not zero. Indices are not checked
// against anything: that is the content pass's K061.
StoredBoundarySurface decode_boundary_surface(std::span<const std::byte> bytes, const std::string& subject,
                                              const std::string& where);

}  // namespace cylacc
