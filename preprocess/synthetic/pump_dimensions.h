#pragma once
// The shape of the synthetic centrifugal pump, in metres, axis = world z. One place for every
// dimension, so that the geometry of the three parts and the fields computed on them agree
// (the wakes of the field follow the rotor's blade camber line). See synthetic_pump.h for the
// overview and preprocess/synthetic/*_mesh.cpp for how the blocks are laid out.
#include <numbers>

namespace cylacc::pump {

// Rotor (impeller): 7 backward-swept blades between hub and shroud. The impeller turns in +θ
// (counter-clockwise seen from +z); backward swept means the camber line falls behind, θ
// decreasing with radius.
inline constexpr int kRotorBlades = 7;
inline constexpr double kRotorInnerRadius = 0.035;  // hub bore at the eye
inline constexpr double kBladeLeadRadius = 0.060;   // blade leading edge
inline constexpr double kBladeTrailRadius = 0.175;  // blade trailing edge = impeller tip
inline constexpr double kRotorOuterRadius = 0.190;  // end of the vaneless ring behind the tip
inline constexpr double kBladeThickness = 0.005;    // tangential, constant
// rad, shroud behind hub: against the height-varying sweep (rotor_camber), which puts the
// shroud ahead toward the tip, so the blade surface twists from leading to trailing edge.
inline constexpr double kBladeLean = -0.02;

// Diffuser: 12 guide vanes, wedge-shaped, curving forward with the swirl leaving the impeller.
inline constexpr int kDiffuserVanes = 12;
inline constexpr double kDiffuserInnerRadius = 0.190;
inline constexpr double kVaneLeadRadius = 0.200;
inline constexpr double kVaneTrailRadius = 0.285;
inline constexpr double kDiffuserOuterRadius = 0.330;
inline constexpr double kVaneLean = -0.01;  // rad, against the height-varying sweep

// Inlet: a slightly conical, slightly bent pipe above the rotor eye.
inline constexpr double kInletBottom = 0.075;       // z at the eye
inline constexpr double kInletLength = 0.300;
inline constexpr double kInletRadiusBottom = 0.062;
inline constexpr double kInletRadiusTop = 0.075;
inline constexpr double kInletBend = 0.012;         // offset of the pipe centre in x at the top
inline constexpr double kInletTwist = 0.30;         // rad, rotation of the O-grid bottom to top
inline constexpr double kInletCoreHalfWidth = 0.45; // of the radius: the square core of the O-grid
inline constexpr double kInletCoreRoundness = 0.40; // 0 square core, 1 round core

// Blade and vane camber lines: θ of the middle of the blade at radius r and height fraction g
// (0 at the hub, 1 at the shroud), defined for every r of the part; beyond the blade ends the
// line continues as a log spiral with the end angle (outside) or stays at the edge (inside).
double rotor_camber(double r, double g);
double diffuser_camber(double r, double g);
double diffuser_vane_thickness(double r);

// Meridional contours: z of hub and shroud at radius r.
double rotor_hub_z(double r);
double rotor_shroud_z(double r);
double diffuser_hub_z(double r);
double diffuser_shroud_z(double r);

inline constexpr double kPi = std::numbers::pi;

}  // namespace cylacc::pump
