#pragma once
// A rendered frame: linear, premultiplied RGBA in float (the OpenEXR convention), row 0 at the
// top, plus optional named per-pixel channels (the work counters: samples taken, cells tested,
// nodes visited), each float or 32-bit unsigned. Writers live in runtime/image/image_writers.h.
#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

namespace cylacc {

enum class ChannelType : std::uint8_t { kFloat, kUint };

struct ImageChannel {
    std::string name;
    ChannelType type = ChannelType::kFloat;
    std::vector<float> floats;        // kFloat: one per pixel
    std::vector<std::uint32_t> uints; // kUint: one per pixel
};

class Image {
public:
    Image() = default;
    Image(std::uint32_t width, std::uint32_t height);

    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }
    std::size_t pixel_count() const { return rgba_.size(); }
    std::size_t index(std::uint32_t x, std::uint32_t y) const { return std::size_t{y} * width_ + x; }

    std::array<float, 4>& rgba(std::uint32_t x, std::uint32_t y) { return rgba_[index(x, y)]; }
    const std::array<float, 4>& rgba(std::uint32_t x, std::uint32_t y) const { return rgba_[index(x, y)]; }
    const std::vector<std::array<float, 4>>& rgba_pixels() const { return rgba_; }

    // Adds a zero-filled channel; the reference stays valid for the image's lifetime (channels
    // live in a deque). The names R, G, B, A are the colour's and a name may occur once: both are
    // programming errors (asserted), not input errors.
    ImageChannel& add_channel(std::string name, ChannelType type);
    ImageChannel* channel(std::string_view name);
    const ImageChannel* channel(std::string_view name) const;
    const std::deque<ImageChannel>& channels() const { return channels_; }

private:
    std::uint32_t width_ = 0, height_ = 0;
    std::vector<std::array<float, 4>> rgba_;
    std::deque<ImageChannel> channels_;
};

// How much of the image the rendered part covers: the width and height of the smallest box
// around the pixels with any opacity, as fractions of the image's (0 for an empty image).
struct ImageSpan {
    double width_fraction = 0;
    double height_fraction = 0;
};
ImageSpan covered_span(const Image& image);

}  // namespace cylacc
