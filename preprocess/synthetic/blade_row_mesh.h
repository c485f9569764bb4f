#pragma once
// A full annulus with a row of solid blades: the rotor and the diffuser.
//
// It is one structured grid in (radius i, angle j, height k), periodic in j, with the cells
// inside the blades left out. Every pitch holds `across_blade` angular cells for the blade and
// `across_passage` for the passage; between the blades' leading and trailing radii the blade
// cells are solid, inside and outside those radii they are fluid rings. Because the rings,
// the passages and the blade surfaces all take their nodes from the same grid, neighbouring
// blocks share their nodes by index: the mesh is conforming with no interface seams.
//
// Node angles follow the camber line; across a passage they are clustered toward both blade
// surfaces (tanh stretching), and across the height toward hub and shroud. Away from the
// blades (in the rings) the angular clustering blends smoothly into uniform spacing.
//
// One pitch of it (a passage part) is the same grid cut along the angular node line in the
// middle of a passage, on both sides of one blade: its nodes are the annulus's nodes, computed
// by the same expressions, so its `blades` rotations by the pitch are the annulus bit for bit
// up to the rotation's rounding. That node line follows the camber line, the lean and the
// height-varying sweep, so the two periodic boundaries are twisted surfaces, not planes of
// constant θ; neither is shared with the other, as the part is not periodic in itself.
#include <functional>

#include "preprocess/synthetic/part_geometry.h"
#include "preprocess/synthetic/pump_resolution.h"

namespace cylacc {

struct BladeRowShape {
    double r_min = 0, r_lead = 0, r_trail = 0, r_max = 0;
    std::function<double(double r)> hub_z, shroud_z;
    std::function<double(double r)> thickness;            // tangential blade thickness, metres
    std::function<double(double r, double g)> camber;     // θ of the blade middle; g = height fraction
    double lean = 0;               // rad added from hub (g = 0) to shroud (g = 1)
    double radial_beta = 1.5;      // tanh clustering toward the blade edges
    double blade_beta = 8.0;       // toward the blade surfaces, across the passage
    double wall_beta = 5.0;        // toward hub and shroud
    double boundary_layer = 0.0015;  // metres, for the wall factor
};

enum class BladeRowExtent {
    annulus,    // the full circle, periodic in j
    one_pitch,  // node columns j0 .. j0 + pitch, j0 = across_blade + across_passage / 2
};

PartGeometry build_blade_row(const BladeRowShape& shape, const BladeRowResolution& resolution,
                             BladeRowExtent extent, unsigned threads, const ProgressSlice& progress);

}  // namespace cylacc
