#include "preprocess/synthetic/pump_dimensions.h"

#include <algorithm>
#include <cmath>

namespace cylacc::pump {
namespace {

// Camber of a log-spiral-like blade whose cot(β) (β measured from the tangent) varies linearly
// in r from cot_lead to cot_trail: dθ/dr = sign·cot β(r) / r, integrated in closed form.
double spiral(double r, double r_lead, double r_trail, double cot_lead, double cot_trail, double sign) {
    const double slope = (cot_trail - cot_lead) / (r_trail - r_lead);
    const double rc = std::clamp(r, r_lead, r_trail);
    double theta = (cot_lead - slope * r_lead) * std::log(rc / r_lead) + slope * (rc - r_lead);
    if (r > r_trail) theta += cot_trail * std::log(r / r_trail);
    return sign * theta;
}

double deg_cot(double degrees) { return 1.0 / std::tan(degrees * kPi / 180.0); }

}  // namespace

double rotor_camber(double r, double g) {
    // β from 22° at the leading edge to 30° at the tip; the hub is swept a little more than the
    // shroud, so the blade surface is twisted and the cell faces on it are not planar.
    const double height_sweep = 0.04 * (0.5 - g);
    constexpr double kSeamOffset = 0.1;  // keeps node lines off θ = 0
    return kSeamOffset + spiral(r, kBladeLeadRadius, kBladeTrailRadius, deg_cot(22) + height_sweep,
                                deg_cot(30) + height_sweep, -1.0);
}

double diffuser_camber(double r, double g) {
    // The vane meets the flow leaving the impeller at a flat 12° and turns it to 30°.
    const double height_sweep = 0.05 * (g - 0.5);
    constexpr double kSeamOffset = 0.05;
    return kSeamOffset + spiral(r, kVaneLeadRadius, kVaneTrailRadius, deg_cot(12) + height_sweep,
                                deg_cot(30) + height_sweep, +1.0);
}

double diffuser_vane_thickness(double r) {
    const double s = std::clamp((r - kVaneLeadRadius) / (kVaneTrailRadius - kVaneLeadRadius), 0.0, 1.0);
    return 0.003 + 0.010 * s;
}

double rotor_hub_z(double r) {
    const double s = (r - kRotorInnerRadius) / (kRotorOuterRadius - kRotorInnerRadius);
    return 0.015 * (1 - s) * (1 - s);
}

double rotor_shroud_z(double r) {
    // The channel narrows from 57 mm at the eye to 22 mm at the tip, curving as it turns the
    // axial inflow radial.
    const double s = (r - kRotorInnerRadius) / (kRotorOuterRadius - kRotorInnerRadius);
    return rotor_hub_z(r) + 0.022 + 0.035 * (1 - s) * (1 - s);
}

double diffuser_hub_z(double r) {
    const double s = (r - kDiffuserInnerRadius) / (kDiffuserOuterRadius - kDiffuserInnerRadius);
    return -0.004 - 0.004 * s;
}

double diffuser_shroud_z(double r) {
    const double s = (r - kDiffuserInnerRadius) / (kDiffuserOuterRadius - kDiffuserInnerRadius);
    return 0.026 + 0.006 * s + 0.002 * std::sin(kPi * s);
}

}  // namespace cylacc::pump
