#include "format/archive/boundary_layout.h"

#include <cstring>
#include <limits>
#include <stdexcept>

#include "format/common/error.h"

namespace cylacc {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

std::uint32_t count32(std::size_t n, const char* what) {
    if (n > std::numeric_limits<std::uint32_t>::max())
        throw std::invalid_argument(std::string("boundary surface: ") + what + " do not fit a 32-bit count");
    return static_cast<std::uint32_t>(n);
}

// Copies `count` elements of `out`'s type from `p` and returns the byte after them.
template <class T>
const std::byte* take(const std::byte* p, std::size_t count, std::vector<T>& out) {
    out.resize(count);
    if (count != 0) std::memcpy(out.data(), p, count * sizeof(T));
    return p + count * sizeof(T);
}

template <class T>
std::byte* put(std::byte* p, std::span<const T> values) {
    if (!values.empty()) std::memcpy(p, values.data(), values.size_bytes());
    return p + values.size_bytes();
}

}  // namespace

std::vector<std::byte> encode_boundary_surface(std::span<const Vec3f> positions,
                                               std::span<const std::uint32_t> mesh_vertex,
                                               std::span<const std::array<std::uint32_t, 3>> triangles,
                                               std::uint32_t quad_count) {
    if (mesh_vertex.size() != positions.size())
        throw std::invalid_argument("boundary surface: " + num(positions.size()) + " positions but " +
                                    num(mesh_vertex.size()) + " mesh vertex indices");
    BoundarySurfaceHeader h;
    h.vertex_count = count32(positions.size(), "vertices");
    h.triangle_count = count32(triangles.size(), "triangles");
    h.quad_count = quad_count;
    std::vector<std::byte> bytes(boundary_surface_bytes(h.vertex_count, h.triangle_count));
    std::byte* p = put(bytes.data(), std::span<const BoundarySurfaceHeader>(&h, 1));
    p = put(p, positions);
    p = put(p, mesh_vertex);
    put(p, triangles);
    return bytes;
}

StoredBoundarySurface decode_boundary_surface(std::span<const std::byte> bytes, const std::string& subject,
                                              const std::string& where) {
    StoredBoundarySurface s;
    if (bytes.size() < sizeof s.header) throw InputError(subject, where + ": shorter than its header");
    std::memcpy(&s.header, bytes.data(), sizeof s.header);
    const std::uint64_t expected = boundary_surface_bytes(s.header.vertex_count, s.header.triangle_count);
    if (s.header.reserved != 0 || expected != bytes.size())
        throw InputError(subject, where + ": " + num(bytes.size()) + " bytes, its header (" + num(s.header.vertex_count) +
                                      " vertices, " + num(s.header.triangle_count) + " triangles) needs " + num(expected) +
                                      (s.header.reserved != 0 ? " and a zero reserved field" : ""));
    const std::byte* p = bytes.data() + sizeof s.header;
    p = take(p, s.header.vertex_count, s.positions);
    p = take(p, s.header.vertex_count, s.mesh_vertex);
    take(p, s.header.triangle_count, s.triangles);
    return s;
}

}  // namespace cylacc
