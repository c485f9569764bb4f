#pragma once
// Checks a declared rotational periodicity against the mesh before the bake folds by it
// (format/geometry/periodic_fold.h, docs/DESIGN.md §3.8). A mesh is taken as one of N copies of a
// sector turned by α = 2π/N about the axis when
//   - it leaves an arc of the circle empty (a whole wheel has nothing to fold),
//   - its angular extent, measured over its cells, is at least α (copies would leave gaps)
//     and at most (2·kPeriodicMaxReach + 1)·α (folding tries a point's window copy and up to
//     kPeriodicMaxReach copies on either side),
//   - some boundary faces, turned by +α, land on boundary faces facing them (the two periodic
//     boundaries: faces are paired by their centroids, within a quarter of the face's diameter,
//     and by outward normals within 25° of opposite), and
//   - every such pair matches vertex for vertex within the tolerance, in metres.
// Inlets, outlets, hubs, shrouds and blade walls are boundary faces that meet no face of opposite
// orientation when turned, and are left alone. A wrong N finds no pairs; sides that do not match find pairs with a
// mismatch above the tolerance. Either is refused with one line naming the worst place.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "format/geometry/axis_frame.h"
#include "format/geometry/periodic_fold.h"
#include "format/geometry/vec3.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct PeriodicityCheck {
    std::uint32_t copies = 1;
    double tolerance = 0;          // metres: the largest vertex mismatch accepted
    double extent = 0;             // radians: the arc the cells span (2π − the widest arc no cell covers)
    double gap_middle = 0;         // radians, in the frame checked: the middle of the widest empty arc
    std::uint32_t reach = 1;       // the fold's reach (format/geometry/periodic_fold.h) for that extent
    std::size_t boundary_faces = 0;
    std::size_t face_pairs = 0;    // boundary faces that land on one when turned by +α
    double worst_mismatch = 0;     // metres, over the pairs' vertices
    Vec3d worst_at{};              // world coordinates of the worst-matching vertex
    std::string problem;           // empty when the mesh is periodic as declared

    bool ok() const { return problem.empty(); }
    // "4 copies of 90°: 1,600 face pairs, worst mismatch 2.1e-09 m (tolerance 1.9e-07 m), sector 90.0°"
    std::string summary() const;
    nlohmann::json to_json() const;
};

// The default tolerance, as a share of the largest radius of the mesh (float32 input files, as
// OpenFOAM's foamToVTK writes, round vertices to about 6e-8 of it).
inline constexpr double kDefaultPeriodicTolerance = 1e-6;

// Checks `mesh` (world coordinates, double) for an N-fold periodicity about `axis`'s e3.
// `tolerance` ≤ 0 takes kDefaultPeriodicTolerance of the largest radius.
PeriodicityCheck check_periodicity(const HexMesh& mesh, const AxisFrame& axis, std::uint32_t copies,
                                   double tolerance = 0);

// What --periodic (BakeConfig::periodic) asks for besides a copy count N ≥ 2: fold as the input
// declares (declared_periodic_copies), or never.
inline constexpr std::uint32_t kPeriodicAuto = 0;
inline constexpr std::uint32_t kPeriodicNone = 1;

// The periodicity a bake (or its dry run) folds by: `periodic` (N, kPeriodicAuto, kPeriodicNone)
// resolved against what the mesh declares, and checked against the mesh.
struct RequestedPeriodicity {
    PeriodicityCheck check;
    bool declared_by_input = false;  // kPeriodicAuto took the input's declaration
    std::string source() const { return declared_by_input ? "the input" : "--periodic"; }
    // Why a bake refuses it (check.problem with who declared what), for one error line.
    std::string refusal() const;
};
// The copies `periodic` asks to fold by: N, the input's declaration for kPeriodicAuto, or 0 (none).
std::uint32_t requested_copies(const HexMesh& mesh, const AxisFrame& axis, std::uint32_t periodic);
// nullopt when nothing is to be folded.
std::optional<RequestedPeriodicity> requested_periodicity(const HexMesh& mesh, const AxisFrame& axis,
                                                         std::uint32_t periodic, double tolerance);

// The copies the input declares (a DeclaredPeriodicity that is a rotation about `axis`'s e3 by
// 2π/N, N ≥ 2, about a point on the axis), or 0 when it declares none that fits.
std::uint32_t declared_periodic_copies(const HexMesh& mesh, const AxisFrame& axis);

}  // namespace cylacc
