#include "runtime/image/image.h"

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

}  // namespace cylacc
