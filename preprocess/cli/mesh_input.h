#pragma once
// What the INPUT argument of cylacc-bake and cylacc-validate names: a mesh file (.vtk, .vtu,
// .pvd) or the built-in synthetic pump, `synthetic:PART[:SCALE]` with PART one of diffuser,
// inlet, rotor, rotor-passage, diffuser-passage and SCALE the fraction of the paper's cell
// counts (default 1; a passage has 1/blades of its whole part's cells at the same scale).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace cylacc {

struct InputSpec {
    bool synthetic = false;
    std::filesystem::path path;  // when !synthetic
    PumpPart part = PumpPart::rotor;
    double scale = 1.0;
    std::string text;            // as the user wrote it, for messages
};

// The largest synthetic scale accepted: scale 8 is ~50 million cells and ~20 GB, the most
// this kind of machine holds.
inline constexpr double kMaxSyntheticScale = 8.0;

// Throws InputError(text, ...) for an unknown part or a scale out of (0, kMaxSyntheticScale].
InputSpec parse_input_spec(const std::string& text);

struct InputOptions {
    bool skip_non_hex = false;            // drop non-hexahedral cells instead of failing
    bool point_vectors = false;           // keep 3-component point arrays as vectors, not magnitudes
    std::size_t synthetic_frames = 80;    // frames of the synthetic fields, as in the pump data
    std::function<void(double)> progress; // called with the fraction done during long loads
};

HexMesh load_input(const InputSpec& spec, const InputOptions& options);

}  // namespace cylacc
