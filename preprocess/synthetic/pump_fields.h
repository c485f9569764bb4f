#pragma once
// The time-dependent fields of the synthetic pump: `pressure` (Pa) and `velocity` (magnitude,
// m/s) per vertex and frame, computed on demand in Field::read from a compact per-vertex state
// (r, θ, z and the wall factor in float), so that no frame is ever stored.
//
// The shapes are made to look like a pump's, not to solve anything: static pressure rises with
// radius (centrifugal head in the rotor, diffusion in the diffuser, swirl in the inlet); the
// impeller's blade wakes, 7 spiral lobes following the rotor camber line, turn with the frame
// index by rotor angle α_k = 2π·revolutions·k/frame_count, weaken away from the impeller, and
// carry a pressure dip and a velocity deficit; velocity peaks near the impeller tip, falls as
// 1/r in the diffuser, and goes to zero at walls through the boundary-layer wall factor.
#include <vector>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace cylacc {

// Pressure and velocity fields over `vertices`; `wall` has one factor per vertex. Field::read
// runs on `threads` threads (config.threads already resolved).
std::vector<Field> make_pump_fields(PumpPart part, const std::vector<Vec3d>& vertices, const std::vector<float>& wall,
                                    const PumpConfig& config, unsigned threads);

}  // namespace cylacc
