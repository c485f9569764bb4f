#pragma once
// A BoundarySurface as an OpenMesh mesh, and written to .ply or .obj through OpenMesh's IO, so
// that other tools (and OpenMesh's own reader, in the tests) can inspect it.
//
// OpenMesh's half-edge meshes hold only manifold surfaces: a quad that would make an edge or a
// vertex non-manifold is refused by add_face (OpenMesh says so on its error stream) and counted
// in `rejected`; the BoundarySurface keeps every face and counts the problems exactly.
#include <OpenMesh/Core/IO/MeshIO.hh>  // before the kernels: it registers the readers and writers
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cstddef>
#include <filesystem>

#include "preprocess/oracles/boundary_surface.h"

namespace cylacc {

using SurfacePolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
using SurfaceTriMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// One OpenMesh vertex per surface vertex (same order), one face per quad (per triangle of
// BoundarySurface::triangles for the TriMesh). `rejected`, if given, receives the faces
// OpenMesh refused.
SurfacePolyMesh to_poly_mesh(const BoundarySurface& surface, std::size_t* rejected = nullptr);
SurfaceTriMesh to_tri_mesh(const BoundarySurface& surface, std::size_t* rejected = nullptr);

enum class SurfaceFaces { quads, triangles };

struct SurfaceWriteConfig {
    SurfaceFaces faces = SurfaceFaces::quads;  // quads are the surface as it is; triangles what the rays hit
    bool binary = true;                        // PLY only (binary keeps the float32 positions exact); OBJ is text
};

// Writes `path` (.ply or .obj, by extension) atomically: a reader sees the old file or the
// whole new one. Throws InputError(path, ...) for another extension, a refused face (a
// non-manifold surface does not survive the round trip) or a write error.
void write_boundary_surface(const BoundarySurface& surface, const std::filesystem::path& path,
                            const SurfaceWriteConfig& config = {});

}  // namespace cylacc
