#pragma once
// Colour maps as ParaView exports them (the colour map editor's "Save to preset" and the
// presets dialog's "Export"): a JSON array of presets, or one preset object, each with
//   "Name":       the preset's name,
//   "RGBPoints":  [x0, r0, g0, b0, x1, r1, g1, b1, ...]   colour control points,
//   "Points":     [x0, a0, m0, s0, ...]                    optional opacity points (x, opacity,
//                                                          midpoint, sharpness),
// and keys cylacc does not use ("ColorSpace", "NanColor", "Creator", ...). The first preset of
// an array is read. Positions are data values of the export; like ParaView applying a preset,
// cylacc rescales them to the rendered field's range (or --range). Colours are interpolated
// linearly in RGB, not in the preset's "ColorSpace" (a diverging map's midpoint region differs
// by a few hundredths), and the opacity points' midpoint and sharpness are read but not used:
// opacity is linear between points. Without "Points" the default opacity ramp applies.
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/render/transfer_function.h"

namespace cylacc {

// Whether a parsed transfer-function file is in ParaView's format (an array, or an object with
// "RGBPoints") rather than cylacc's own.
bool is_paraview_colormap(const nlohmann::json& root);

// Throws InputError(subject, ...) naming the key and the problem.
TransferFunction parse_paraview_colormap(const nlohmann::json& root, const std::string& subject);

}  // namespace cylacc
