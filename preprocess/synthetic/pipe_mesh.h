#pragma once
// The inlet: a pipe along the axis meshed as an O-grid ("butterfly"). Each cross-section is a
// square-ish core block plus four blocks that map the core's sides onto the wall; the ring
// blocks take the core's perimeter nodes as their first layer, so the five blocks share nodes
// by index. The middle node of the core sits on the pump axis at the bottom of the pipe; the
// pipe bends away from the axis going up, so higher cells contain the axis in their interior.
//
// Going up, each section is scaled (the pipe widens: a cone), shifted in x (the bend) and
// rotated (the twist, which makes the side faces non-planar). All sections start rotated by
// half a wall cell, so that no node line lies on θ = 0.
#include "preprocess/synthetic/part_geometry.h"
#include "preprocess/synthetic/pump_resolution.h"

namespace cylacc {

struct PipeShape {
    double z_bottom = 0, length = 0;
    double radius_bottom = 0, radius_top = 0;
    double bend = 0;          // x offset of the centre at the top; grows as t²
    double twist = 0;         // rad, bottom to top
    double core_half_width = 0.45;  // of the radius
    double core_roundness = 0.4;    // 0: square core; 1: the core's sides are circular arcs
    double wall_beta = 3.0;         // tanh clustering toward the wall
    double axial_beta = 1.0;        // toward both ends of the pipe
    double boundary_layer = 0.05;   // of the radius, for the wall factor
};

PartGeometry build_pipe(const PipeShape& shape, const PipeResolution& resolution, unsigned threads,
                        const ProgressSlice& progress);

}  // namespace cylacc
