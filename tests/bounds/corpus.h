#pragma once
// The stiff and extreme geometry corpus: meshes built to break cylindrical bounds, the float
// predicate and their error model. tests/bounds runs every case through the exact check and
// the point properties; the structures tests reuse the meshes. Every generator is
// deterministic (fixed seeds); positions are float32 in the identity axis frame unless a case
// says otherwise.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/vec3.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc::corpus {

using Corners = std::array<Vec3d, 8>;

// A mesh of independent cells (no shared vertices), each rounded to float32.
CellMesh mesh_of_cells(const std::vector<Corners>& cells);

// Corners of the trilinear cell [x0,x1]×[y0,y1]×[z0,z1].
Corners box_cell(Vec3d lo, Vec3d hi);
// Corners of the annular sector r ∈ [r0,r1], θ ∈ [t0,t1], h ∈ [h0,h1] (straight edges).
Corners sector_cell(double r0, double r1, double t0, double t1, double h0, double h1);

CellMesh axis_inside_cells();     // the axis passes through the interior (also twisted)
CellMesh axis_vertex_cells();     // a corner exactly on the axis
CellMesh axis_edge_cells();       // an edge on the axis (vertical) or through it (horizontal)
CellMesh axis_face_cells();       // a face containing a segment of the axis
CellMesh seam_hair_cells();       // θ from 2π − 1e-7 to 1e-7, and ones just short of the seam
CellMesh c_shaped_cells();        // corner angle range 190° > π, the axis outside every face hull
CellMesh twisted_cells(std::size_t count, std::uint64_t seed);  // valid, strongly non-planar faces near the axis
CellMesh needle_pancake_cells();  // aspect ratio 1e6, along each direction
CellMesh tiny_far_cells();        // size 1e-6 at radius 1e4 (collapse under float32 rounding)
CellMesh degenerate_inverted_cells();  // flattened, collapsed, inverted, mirrored, folded between samples
CellMesh huge_cells();            // coordinates near kMaxCoordinate = 2^40

// A world-space mesh far from the origin (1e6) around a tilted axis, and that axis.
HexMesh far_tilted_mesh(Vec3d& axis_origin, Vec3d& axis_direction);

// Shared-vertex meshes for watertightness: a structured annulus (pipe) r ∈ [1, 2], full
// circle, with interior vertices jittered; and a Cartesian block [−1,1]²×[0,1] around the axis
// (its middle vertex line on the axis), also jittered.
struct StructuredMesh {
    CellMesh mesh;
    std::size_t ni = 0, nj = 0, nk = 0;  // cells along the three index directions
};
StructuredMesh pipe_mesh(std::size_t nr, std::size_t ntheta, std::size_t nh, double jitter, std::uint64_t seed);
StructuredMesh axis_block_mesh(std::size_t n, std::size_t nh, double jitter, std::uint64_t seed);

}  // namespace cylacc::corpus
