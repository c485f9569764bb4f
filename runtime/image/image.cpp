#include "runtime/image/image.h"

#include <algorithm>
#include <cassert>

namespace cylacc {

Image::Image(std::uint32_t width, std::uint32_t height)
    : width_(width), height_(height), rgba_(std::size_t{width} * height, std::array<float, 4>{0, 0, 0, 0}) {}

ImageChannel& Image::add_channel(std::string name, ChannelType type) {
    assert(name != "R" && name != "G" && name != "B" && name != "A" && !name.empty());
    assert(channel(name) == nullptr);
    ImageChannel& c = channels_.emplace_back();
    c.name = std::move(name);
    c.type = type;
    if (type == ChannelType::kFloat)
        c.floats.assign(pixel_count(), 0.0f);
    else
        c.uints.assign(pixel_count(), 0u);
    return c;
}

ImageChannel* Image::channel(std::string_view name) {
    for (ImageChannel& c : channels_)
        if (c.name == name) return &c;
    return nullptr;
}

const ImageChannel* Image::channel(std::string_view name) const {
    for (const ImageChannel& c : channels_)
        if (c.name == name) return &c;
    return nullptr;
}

ImageSpan covered_span(const Image& image) {
    std::uint32_t x_lo = image.width(), x_hi = 0, y_lo = image.height(), y_hi = 0;
    for (std::uint32_t y = 0; y < image.height(); ++y)
        for (std::uint32_t x = 0; x < image.width(); ++x)
            if (image.rgba(x, y)[3] > 0.0f) {
                x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
                y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
            }
    if (x_lo > x_hi) return {};
    return {double(x_hi - x_lo + 1) / double(image.width()), double(y_hi - y_lo + 1) / double(image.height())};
}

}  // namespace cylacc
