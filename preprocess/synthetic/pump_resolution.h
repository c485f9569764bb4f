#pragma once
// Cells per block direction of each synthetic pump part at a given scale. Every count is the
// full-scale count times scale^(1/3), rounded, with a small floor so that the tiniest scales
// still have every feature (a blade one cell thick, a passage a few cells wide). Cell and
// vertex totals follow from these by formula, so they are known without building the mesh.
#include <cstddef>

namespace cylacc {

// A row of blades (rotor) or vanes (diffuser) in a full annulus: radially three rings (inside
// the blades, along them, outside them), angularly per pitch the blade's own cells (solid
// between the blade's leading and trailing radii, fluid elsewhere) and the passage's cells.
// The passage counts are those of one pitch of the same grid (BladeRowExtent::one_pitch).
struct BladeRowResolution {
    int blades = 0;
    int radial_inner = 0;    // r_min .. leading edge
    int radial_blade = 0;    // leading .. trailing edge
    int radial_outer = 0;    // trailing edge .. r_max
    int across_blade = 0;    // per pitch, inside the blade's angular extent
    int across_passage = 0;  // per pitch, between two blades
    int height = 0;          // hub to shroud

    int radial() const { return radial_inner + radial_blade + radial_outer; }
    int pitch() const { return across_blade + across_passage; }  // angular cells per pitch
    int around() const { return blades * pitch(); }
    std::size_t cell_count() const;
    std::size_t vertex_count() const;
    // One pitch holds 1/blades of the cells; its two cut node columns are both its own, so
    // `blades` copies hold the annulus's vertices plus one cut column each.
    std::size_t passage_cell_count() const;
    std::size_t passage_vertex_count() const;
};

// An O-grid pipe: a core block of core × core cells and four blocks of core × radial cells
// mapping the core's sides to the wall, stacked `axial` times.
struct PipeResolution {
    int core = 0;  // even, so that the middle node of the core lies on the pipe's centre line
    int radial = 0;
    int axial = 0;

    std::size_t section_cells() const;
    std::size_t section_vertices() const;
    std::size_t cell_count() const;
    std::size_t vertex_count() const;
};

BladeRowResolution rotor_resolution(double scale);
BladeRowResolution diffuser_resolution(double scale);
PipeResolution inlet_resolution(double scale);

}  // namespace cylacc
