#pragma once
// Writing a rendered Image. Both writers encode into memory and hand the bytes to
// format/common/atomic_file.h, so a target is either left as it was or replaced by a complete file,
// never half-written; every failure is an InputError(path, problem).
#include <array>
#include <filesystem>

#include "runtime/image/image.h"

namespace cylacc {

// OpenEXR, scan lines, ZIP compression (lossless): channels R, G, B, A as FLOAT (linear,
// premultiplied, the OpenEXR convention) and every extra channel of the image under its own name,
// FLOAT or UINT as it is typed.
void write_exr(const Image& image, const std::filesystem::path& path);

struct PngConfig {
    // Linear RGB the image is composited over (the preview has no alpha): C + (1 − A)·background.
    std::array<float, 3> background{0.0f, 0.0f, 0.0f};
};

// An 8-bit RGB preview: composited over the background, clamped to [0, 1], sRGB-encoded
// (IEC 61966-2-1 transfer function), rounded to nearest.
void write_png(const Image& image, const std::filesystem::path& path, const PngConfig& config = {});

// The sRGB encoding of a linear value in [0, 1] (exposed for tests).
float linear_to_srgb(float linear);

}  // namespace cylacc
