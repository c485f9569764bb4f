#pragma once
// The boundary of a hexahedral mesh: every cell face that no other cell uses (faces matched by
// their sorted four vertex ids), oriented outward, with the checks that say whether it bounds a
// volume — open edges (holes), non-manifold edges and vertices, faces that two cells traverse
// the same way. The surface oracle casts rays against it, the validator reports its counts, and
// its raw arrays are what an archive stores as a cold section.
//
// Orientation. kHexFaces lists each face counter-clockwise seen from outside a cell of positive
// Jacobian, so a boundary quad keeps the corner order its one cell gives it and its normal (right
// hand) points out of the mesh. An inverted cell turns its faces inward; the validator finds such
// cells by their Jacobian, and here they show up as misoriented edges.
//
// Triangulation. Each quad splits along the diagonal through its corner of lowest mesh vertex id:
// a rule of the four ids alone, so the two sides of a shared face would split it the same way and
// the split never depends on the order in which cells are visited.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/vec3.h"

namespace cylacc {

struct BoundaryQuad {
    std::array<std::uint32_t, 4> corners{};  // surface vertex indices, counter-clockwise from outside
    std::uint32_t cell = 0;                  // the one cell that uses this face
    std::uint8_t face = 0;                   // the face's index in kHexFaces
};

struct BoundarySurfaceStats {
    std::size_t cell_faces = 0;                  // 6 per cell
    std::size_t interior_faces = 0;              // used by exactly two cells
    std::size_t boundary_quads = 0;              // used by exactly one cell
    std::size_t overused_faces = 0;              // used by three or more cells: cells overlap
    std::size_t misoriented_interior_faces = 0;  // both cells traverse the shared face the same way
    std::size_t collapsed_faces = 0;             // fewer than three distinct vertex ids: left out
    std::size_t surface_vertices = 0;
    std::size_t surface_edges = 0;
    std::size_t open_edges = 0;           // used by one boundary quad: a hole in the surface
    std::size_t nonmanifold_edges = 0;    // used by three or more boundary quads
    std::size_t misoriented_edges = 0;    // used by two quads in the same direction
    std::size_t nonmanifold_vertices = 0; // the quads around the vertex form more than one fan
    std::size_t components = 0;           // connected pieces of the surface (through shared edges)
    long long euler_characteristic = 0;   // V − E + F; 2 per sphere-like piece, 2 − 2g for genus g

    // Every edge has exactly two quads: no holes.
    bool closed() const { return open_edges == 0 && nonmanifold_edges == 0; }
    // Closed, and every vertex a single fan, and orientations consistent.
    bool manifold() const {
        return closed() && nonmanifold_vertices == 0 && misoriented_edges == 0;
    }
    friend bool operator==(const BoundarySurfaceStats&, const BoundarySurfaceStats&) = default;
};

struct BoundarySurface {
    std::vector<std::uint32_t> mesh_vertex;  // surface vertex → vertex of the cell mesh
    std::vector<Vec3f> positions;            // surface vertices, axis frame (the mesh's float32 values)
    std::vector<BoundaryQuad> quads;         // ordered by (cell, face)
    BoundarySurfaceStats stats;

    // Two triangles per quad (a quad with a repeated corner gives one), split along the diagonal
    // through the corner of lowest mesh vertex id, orientation kept. triangle_quad[k] is the quad
    // that triangle k comes from.
    std::vector<std::array<std::uint32_t, 3>> triangles(std::vector<std::uint32_t>* triangle_quad = nullptr) const;

    // Raw arrays for storage: x,y,z per vertex; three indices per triangle.
    std::vector<float> position_array() const;
    std::vector<std::uint32_t> triangle_index_array() const;
};

// Extracts the boundary of `mesh`. Throws InputError("cell mesh", ...) for a vertex index out of
// range; everything else a mesh can get wrong is counted in the stats, not thrown.
BoundarySurface extract_boundary_surface(const CellMeshView& mesh);

}  // namespace cylacc
