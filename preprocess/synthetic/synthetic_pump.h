#pragma once
// The built-in synthetic centrifugal pump: a deterministic stand-in for the IEEE VIS 2011
// contest data set the paper uses (its section 3, Table 1, Figures 1 and 3), in three parts of
// about the paper's sizes, so that every structure can be built, validated and measured
// without the original files, and one-passage parts of the two bladed ones for rotational
// periodicity. `cylacc-bake synthetic:PART[:SCALE]` reads it.
//
// Dimensions (metres; axis = world z through the origin; pump_dimensions.h has them all)
//   rotor     r 0.035 .. 0.190, z from hub to shroud: 0.015 .. 0.072 at the eye, 0 .. 0.022 at
//             the tip. 7 backward-swept blades from r = 0.060 to the tip at 0.175, 5 mm thick,
//             camber log-spiral-like with β from 22° (leading edge) to 30° (tip), wrapping
//             ~130°; the hub is swept a little more than the shroud while the blade leans the
//             other way (0.02 rad), so the blade surfaces twist from leading edge to tip. The
//             impeller turns in +θ.
//   diffuser  r 0.190 .. 0.330, z about -0.004 .. 0.026 widening outward. 12 wedge guide vanes
//             (3 to 13 mm thick) from r = 0.200 to 0.285, turning the flow from 12° to 30°
//             (curving forward, +θ with r), twisted the same way as the blades, gentler.
//             Nothing near the axis.
//   inlet     a pipe above the rotor eye, z 0.075 .. 0.375, radius 0.062 widening to 0.075,
//             its centre bent 12 mm off the axis at the top (as t²) and its O-grid twisted by
//             0.3 rad bottom to top. At the bottom its core's middle node lies on the axis.
// Across a part a ray takes a few hundred samples at the paper's distances (1.12e-3 diffuser,
// 3.8e-4 inlet, 1.5e-3 rotor).
//
// Block structure (all hexahedra, conforming: neighbours share faces by vertex index)
//   rotor, diffuser  one structured grid in (r, θ, z), periodic in θ over the full circle,
//             with the blade cells left out (blade_row_mesh.h): radially an inner ring, the
//             bladed zone and an outer ring; per pitch the blade's angular cells and the
//             passage's. Across each passage the nodes cluster toward both blade surfaces
//             (tanh, β = 8 rotor / 6 diffuser) and across the height toward hub and shroud
//             (β = 5 / 4): beside a blade, cells are hundreds of times smaller in volume than
//             mid-passage cells at the same radius; at scale 1 the rotor's cell volumes span
//             1.8e-13 .. 1.9e-8 m³ and its aspect ratios reach ~600. In the rings the angular
//             clustering blends into uniform spacing. Where a passage or the height has few
//             cells (tiny scales), β is capped at one per cell, since the wide middle cells a
//             strong clustering leaves would otherwise invert against the blade's sweep.
//   inlet     an O-grid (pipe_mesh.h): a core block and four ring blocks per section, the
//             rings clustered toward the wall, sections stacked along the pipe.
//   All three are full circles whose angular node lines miss θ = 0, so a column of cells
//   straddles the seam θ = 0/2π. Twist (lean, height-varying sweep, the inlet's rotation)
//   makes many faces non-planar.
//   rotor-passage, diffuser-passage  one pitch (2π/7, 2π/12) of the rotor's or diffuser's grid,
//             cut along the angular node line in the middle of a passage on either side of one
//             blade: its vertices are the whole part's nodes bit for bit, and its 7 (12) rotations
//             by the pitch about z give the whole part's vertices and cells, each cell once. The
//             two cut boundaries follow the camber line's sweep and twist, so they are not planes
//             of constant θ. The mesh declares the periodicity (HexMesh::periodicity: zone and
//             donor the part's name, connection "passage", rotation (0, 0, 2π/B) about the
//             origin). Its fields are the whole part's at the same nodes, so a rotor passage's
//             are one period of the rotor's; the diffuser's carry the rotor's 7 wakes and are
//             not periodic over its 12 vanes.
//
// Resolutions and counts (pump_resolution.h). Cells per direction at scale 1:
//   rotor     radial 24 + 128 + 28, per pitch 4 (blade) + 52 (passage) × 7, height 32
//             → 2,143,232 cells (Table 1: 2,147,855), 2,253,405 vertices (2,247,800)
//   diffuser  radial 18 + 122 + 48, per pitch 6 + 36 × 12, height 40
//             → 3,438,720 cells (3,444,324), 3,607,836 vertices (3,551,244)
//   inlet     core 40 × 40, ring 44 layers × 160 around, 99 sections deep
//             → 855,360 cells (856,492), 872,100 vertices (892,086)
//   A passage has the same cells per direction as its whole part at the same scale, one pitch
//   around: 306,176 (rotor-passage) and 286,560 (diffuser-passage) cells at scale 1.
// At scale s each direction gets round(n · s^(1/3)) cells, with a floor (1 cell across a
// blade, 4 across a passage, 10-12 along a blade, 3 in height) so that every feature survives
// and every cell stays valid at any scale. Totals grow about as s: scale 0.001 gives 800
// (inlet) to 4,000 (diffuser) cells, scale 0.01 some 7,000 to 36,000; below 0.001 the floors
// dominate. pump_part_cell_count() computes a total without building.
//
// Generation (geometry plus the fields' per-vertex state) of all three parts at scale 1 takes
// about 1.3 s and at most 260 MiB (the diffuser) on a 2-core machine; bench/pump_generate_bench.
//
// Fields `pressure` (Pa) and `velocity` (magnitude, m/s): frame_count frames of a turning
// impeller, computed lazily per frame by Field::read (pump_fields.h).
#include <cstddef>
#include <functional>
#include <optional>
#include <string_view>

#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

enum class PumpPart { diffuser, inlet, rotor, rotor_passage, diffuser_passage };

// "diffuser" | "inlet" | "rotor" | "rotor-passage" | "diffuser-passage"; nullopt for anything else.
std::optional<PumpPart> parse_pump_part(std::string_view name);
std::string_view pump_part_name(PumpPart part);

// The full part a passage is one pitch of (rotor for rotor-passage); a full part is its own.
PumpPart pump_whole_part(PumpPart part);

struct PumpConfig {
    double scale = 1.0;             // cell count as a fraction of the paper's Table 1
    std::size_t frame_count = 80;   // the contest data set's frame count
    unsigned threads = 0;           // 0 = all cores; the result does not depend on it
    double revolutions = 1.0;       // impeller turns over all frames
    double rpm = 1450.0;            // sets the tip speed (26.6 m/s) and the frame times
    bool fields = true;             // false: geometry only, no per-vertex field state kept
};

// Cells and vertices make_pump_part(part, {.scale = scale}) produces, from the resolutions alone.
std::size_t pump_part_cell_count(PumpPart part, double scale);
std::size_t pump_part_vertex_count(PumpPart part, double scale);

// Impeller angle of frame k in radians, growing in the direction of rotation (+θ):
// 2π · revolutions · k / frame_count.
double pump_rotor_angle(std::size_t frame, const PumpConfig& config);

// Builds one part. Deterministic: the same config gives the same mesh bit for bit, whatever
// the thread count. `progress` gets fractions in [0, 1] now and then, on the calling thread.
// Throws InputError("synthetic:PART", ...) for a scale that is not positive and finite or so
// large that vertex indices would pass 32 bits, and for a frame count of 0.
HexMesh make_pump_part(PumpPart part, const PumpConfig& config,
                       const std::function<void(double fraction)>& progress = {});

}  // namespace cylacc
