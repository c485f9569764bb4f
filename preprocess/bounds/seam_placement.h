#pragma once
// Where θ = 0 of the axis frame goes. A cell whose θ range crosses 0 is stored as two boxes, and
// a cylindrical structure spans the θ range its boxes cover, so a sector mesh that straddles
// θ = 0 (an OpenFOAM or gmsh sector, a blade passage) gets split cells along its edge and a θ
// extent of the whole circle, most of it empty. When the cells leave an arc of the circle empty,
// turning the frame about its axis so that θ = 0 falls in the middle of the widest empty arc
// removes both; the turned frame is what the archive stores (docs/DESIGN.md §1.4).
#include <span>

#include "format/geometry/axis_frame.h"
#include "format/geometry/cell_bounds.h"

namespace cylacc {

// An empty arc narrower than this (radians) is left alone: it could come from a
// rounding gap between cells that meet, and would buy nothing.
inline constexpr double kMinSeamGap = 1e-3;

struct SeamPlacement {
    AxisFrame frame;   // the input frame turned about e3 by `turn` (the input frame when turn = 0)
    double turn = 0;   // radians in [0, 2π): θ in the turned frame = θ in the input frame − turn
    double gap = 0;    // the widest arc no cell's stored box covers, radians (0: none)
};

// The frame `frame` turned by `angle` radians about its axis e3 (right-handed: e1 towards e2);
// a whole number of quarter turns is exact.
AxisFrame turn_about_axis(const AxisFrame& frame, double angle);

// From the cells' stored bounds in `frame`: the widest arc of θ no cylindrical box covers and the
// frame turned to put θ = 0 in it: at the quarter turn nearest its middle when that lies in the
// arc by at least kMinSeamGap / 2 (so an axis-aligned mesh stays axis-aligned), else at its middle. A cell on the axis covers the whole circle; with one,
// or with no empty arc of at least kMinSeamGap, the frame is returned as it is.
SeamPlacement place_seam(std::span<const CellBounds<float>> bounds, const AxisFrame& frame);

}  // namespace cylacc
