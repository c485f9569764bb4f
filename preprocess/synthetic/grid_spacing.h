#pragma once
// Node distributions along one block direction: maps from the uniform parameter t in [0, 1]
// to a clustered parameter in [0, 1], with the end points fixed. Boundary layers of a CFD mesh
// are graded this way (hyperbolic-tangent stretching, Vinokur 1983), which is what makes the
// near-wall cells of the pump thin and the passage-middle cells large.
#include <cmath>

namespace cylacc::grid_spacing {

// Clustered toward both ends; beta = 0 is uniform. The end spacing shrinks roughly like
// beta * exp(-beta) relative to the middle spacing.
inline double both_ends(double t, double beta) {
    if (beta <= 0) return t;
    return 0.5 * (1.0 + std::tanh(beta * (t - 0.5)) / std::tanh(0.5 * beta));
}

// Clustered toward t = 1 only.
inline double toward_end(double t, double beta) {
    if (beta <= 0) return t;
    return std::tanh(beta * t) / std::tanh(beta);
}

// Clustered toward t = 0 only.
inline double toward_start(double t, double beta) { return 1.0 - toward_end(1.0 - t, beta); }

// 0 at t <= 0, 1 at t >= 1, with zero slope at both ends.
inline double smoothstep(double t) {
    if (t <= 0) return 0;
    if (t >= 1) return 1;
    return t * t * (3.0 - 2.0 * t);
}

}  // namespace cylacc::grid_spacing
