#include "preprocess/synthetic/pump_resolution.h"

#include <algorithm>
#include <cmath>

#include "preprocess/synthetic/pump_dimensions.h"

namespace cylacc {
namespace {

int scaled(int full, double scale, int floor) {
    const double n = std::round(static_cast<double>(full) * std::cbrt(scale));
    return std::max(floor, static_cast<int>(std::min(n, 1e9)));
}

std::size_t sz(int n) { return static_cast<std::size_t>(n); }

}  // namespace

std::size_t BladeRowResolution::cell_count() const {
    const std::size_t per_layer = sz(radial()) * sz(around()) - sz(radial_blade) * sz(blades) * sz(across_blade);
    return per_layer * sz(height);
}

std::size_t BladeRowResolution::vertex_count() const {
    // Nodes strictly inside a blade (in r and θ) touch no fluid cell and are left out.
    const std::size_t hidden = sz(radial_blade - 1) * sz(blades) * sz(across_blade - 1);
    return (sz(radial() + 1) * sz(around()) - hidden) * sz(height + 1);
}

std::size_t BladeRowResolution::passage_cell_count() const {
    return (sz(radial()) * sz(pitch()) - sz(radial_blade) * sz(across_blade)) * sz(height);
}

std::size_t BladeRowResolution::passage_vertex_count() const {
    const std::size_t hidden = sz(radial_blade - 1) * sz(across_blade - 1);
    return (sz(radial() + 1) * sz(pitch() + 1) - hidden) * sz(height + 1);
}

std::size_t PipeResolution::section_cells() const { return sz(core) * sz(core) + 4 * sz(core) * sz(radial); }
std::size_t PipeResolution::section_vertices() const {
    return sz(core + 1) * sz(core + 1) + 4 * sz(core) * sz(radial);
}
std::size_t PipeResolution::cell_count() const { return section_cells() * sz(axial); }
std::size_t PipeResolution::vertex_count() const { return section_vertices() * sz(axial + 1); }

// The full-scale numbers are chosen so that the totals land within 0.3% of the paper's Table 1
// (rotor 2,147,855 cells, diffuser 3,444,324, inlet 856,492).
BladeRowResolution rotor_resolution(double scale) {
    return {.blades = pump::kRotorBlades,
            .radial_inner = scaled(24, scale, 2),
            .radial_blade = scaled(128, scale, 12),
            .radial_outer = scaled(28, scale, 2),
            .across_blade = scaled(4, scale, 1),
            .across_passage = scaled(52, scale, 4),
            .height = scaled(32, scale, 3)};
}

BladeRowResolution diffuser_resolution(double scale) {
    return {.blades = pump::kDiffuserVanes,
            .radial_inner = scaled(18, scale, 2),
            .radial_blade = scaled(122, scale, 10),
            .radial_outer = scaled(48, scale, 2),
            .across_blade = scaled(6, scale, 1),
            .across_passage = scaled(36, scale, 4),
            .height = scaled(40, scale, 3)};
}

PipeResolution inlet_resolution(double scale) {
    return {.core = 2 * scaled(20, scale, 1), .radial = scaled(44, scale, 2), .axial = scaled(99, scale, 3)};
}

}  // namespace cylacc
