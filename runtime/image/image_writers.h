#pragma once
// Writing a rendered Image. Both writers encode into memory and hand the bytes to
// format/common/atomic_file.h, so a target is either left as it was or replaced by a complete file,
// never half-written; every failure is an InputError(path, problem).
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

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

// An 8-bit sRGB picture, row 0 at the top, three bytes per pixel: what a PNG preview holds and
// what runtime/image/legend.h draws on.
struct PreviewImage {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3
    std::uint8_t* pixel(std::uint32_t x, std::uint32_t y) { return rgb.data() + 3 * (std::size_t{y} * width + x); }
    const std::uint8_t* pixel(std::uint32_t x, std::uint32_t y) const {
        return rgb.data() + 3 * (std::size_t{y} * width + x);
    }
};

// The preview of `image`: composited over the background, clamped to [0, 1], sRGB-encoded
// (IEC 61966-2-1 transfer function), rounded to nearest.
PreviewImage srgb_preview(const Image& image, const PngConfig& config = {});

// An 8-bit RGB PNG of the preview.
void write_png(const PreviewImage& preview, const std::filesystem::path& path);
// The same for srgb_preview(image, config).
void write_png(const Image& image, const std::filesystem::path& path, const PngConfig& config = {});

// The sRGB byte of a linear value in [0, 1] (clamped), rounded to nearest.
std::uint8_t linear_to_srgb_byte(float linear);

// The sRGB encoding of a linear value in [0, 1] (exposed for tests).
float linear_to_srgb(float linear);

}  // namespace cylacc
