#include "preprocess/oracles/boundary_surface_mesh.h"

#include <sstream>
#include <string>
#include <vector>

#include "format/common/atomic_file.h"
#include "format/common/error.h"

namespace cylacc {
namespace {

template <class Mesh, class Faces>
Mesh build(const BoundarySurface& surface, const Faces& faces, std::size_t* rejected) {
    Mesh mesh;
    mesh.reserve(surface.positions.size(), 2 * faces.size(), faces.size());
    std::vector<typename Mesh::VertexHandle> handles;
    handles.reserve(surface.positions.size());
    for (const Vec3f& p : surface.positions) handles.push_back(mesh.add_vertex(typename Mesh::Point(p.x, p.y, p.z)));
    std::size_t refused = 0;
    std::vector<typename Mesh::VertexHandle> corners;
    for (const auto& face : faces) {
        corners.clear();
        for (std::uint32_t v : face) {
            // A repeated corner (a collapsed cell side) is written once.
            if (corners.empty() || (handles[v] != corners.back() && handles[v] != corners.front()))
                corners.push_back(handles[v]);
        }
        if (corners.size() < 3 || !mesh.add_face(corners).is_valid()) ++refused;
    }
    if (rejected) *rejected = refused;
    return mesh;
}

std::vector<std::array<std::uint32_t, 4>> quad_corners(const BoundarySurface& surface) {
    std::vector<std::array<std::uint32_t, 4>> out;
    out.reserve(surface.quads.size());
    for (const BoundaryQuad& q : surface.quads) out.push_back(q.corners);
    return out;
}

template <class Mesh>
std::string encode(const Mesh& mesh, const std::string& ext, bool binary) {
    std::ostringstream os(std::ios::out | std::ios::binary);
    OpenMesh::IO::Options options = OpenMesh::IO::Options::Default;
    if (binary && ext == ".ply") options += OpenMesh::IO::Options::Binary;
    if (options.is_binary()) options += OpenMesh::IO::Options::LSB;
    // 9 significant digits round-trip every float32 through text.
    if (!OpenMesh::IO::write_mesh(mesh, os, ext, options, 9)) return {};
    return std::move(os).str();
}

}  // namespace

SurfacePolyMesh to_poly_mesh(const BoundarySurface& surface, std::size_t* rejected) {
    return build<SurfacePolyMesh>(surface, quad_corners(surface), rejected);
}

SurfaceTriMesh to_tri_mesh(const BoundarySurface& surface, std::size_t* rejected) {
    return build<SurfaceTriMesh>(surface, surface.triangles(), rejected);
}

void write_boundary_surface(const BoundarySurface& surface, const std::filesystem::path& path,
                            const SurfaceWriteConfig& config) {
    const std::string ext = path.extension().string();
    if (ext != ".ply" && ext != ".obj")
        throw InputError(path.string(), "a boundary surface is written as .ply or .obj, not '" + ext + "'");
    std::size_t rejected = 0;
    std::string bytes;
    if (config.faces == SurfaceFaces::quads) {
        const SurfacePolyMesh mesh = to_poly_mesh(surface, &rejected);
        if (rejected == 0) bytes = encode(mesh, ext, config.binary);
    } else {
        const SurfaceTriMesh mesh = to_tri_mesh(surface, &rejected);
        if (rejected == 0) bytes = encode(mesh, ext, config.binary);
    }
    if (rejected != 0)
        throw InputError(path.string(), std::to_string(rejected) +
                                            " faces of the boundary surface are non-manifold and cannot be written");
    if (bytes.empty()) throw InputError(path.string(), "OpenMesh could not encode the boundary surface");
    AtomicFile file(path);
    file.write(bytes.data(), bytes.size());
    file.commit();
}

}  // namespace cylacc
