#pragma once
// The whole wheel of a periodic archive's stored sector, replicated N times by turns of k·2π/N
// about the axis: what cylacc-validate's oracles judge the folded structures against, since the
// oracles must not fold (they would share the fold's mistakes). Copy k's vertex v is the sector's
// vertex turned in double and rounded to float once; wheel cell k·M + c is copy k of sector cell
// c (M the sector's cell count), so a folded answer (cell c, copy k) names it directly.
//
// Two versions of the wheel, cell for cell the same:
//   mesh    the copies welded: a vertex of copy k + 1 that lands within the tolerance of a vertex
//           of copy k is the same vertex (the lower copy's position), so the faces copies share
//           have one set of vertex indices and positions, as in a wheel meshed whole, and the
//           boundary surface is the wheel's outside (the surface oracle needs it closed). Vertices
//           on the axis are one vertex in every copy. The oracles judge on this one.
//   copies  every copy with its own vertices, as a viewer that copies the sector N times has it:
//           where copies meet, the two float images of a periodic boundary may miss each other by
//           a rounding, as the fold's copies do.
// Each welded vertex lies within max_weld_shift of its own copy's turned position, and every wheel
// vertex within vertex_shift of its copy's exact turn (the rounding to float, or the weld).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/periodic_fold.h"

namespace cylacc {

struct PeriodicWheel {
    CellMesh mesh;
    CellMesh copies_mesh;
    std::uint32_t copies = 1;
    std::size_t sector_cells = 0;
    std::size_t welded_vertices = 0;  // wheel vertices that two or more copies share
    double max_weld_shift = 0;        // metres: the farthest a copy's vertex moved to its weld
    // metres: max(√3·2⁻²⁴ of the largest coordinate, max_weld_shift), the most a wheel vertex lies
    // from the sector's vertex turned exactly
    double vertex_shift = 0;
    std::vector<ExactTurn> turns;     // copy k's exact turn

    std::uint32_t wheel_cell(std::uint32_t sector_cell, std::uint32_t copy) const {
        return static_cast<std::uint32_t>(copy * sector_cells + sector_cell);
    }
};

// `copies` ≥ 2 turns of `sector` (the archive's mesh); `tolerance` in metres, ≤ 0 for 1e-6 of
// the largest radius. Throws InputError("periodic wheel", ...) when the wheel would have 2^32
// cells or more.
PeriodicWheel replicate_sector(const CellMeshView& sector, std::uint32_t copies, double tolerance = 0);

}  // namespace cylacc
