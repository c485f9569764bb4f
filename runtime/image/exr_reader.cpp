#include "runtime/image/exr_reader.h"

#include <array>
#include <cstdint>
#include <exception>
#include <string>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include "format/common/error.h"

namespace cylacc {

Image read_exr_rgba(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path.string(), "no such file");
    try {
        Imf::InputFile in(path.string().c_str());
        const Imath::Box2i window = in.header().dataWindow();
        const std::int64_t w = std::int64_t{window.max.x} - window.min.x + 1;
        const std::int64_t h = std::int64_t{window.max.y} - window.min.y + 1;
        // The same limit the writers hold images to (image_writers.cpp): rows indexed by int.
        constexpr std::int64_t kMaxSide = 1 << 26;
        if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || w * h > (std::int64_t{1} << 31))
            throw InputError(path.string(), "image size " + std::to_string(w) + "x" + std::to_string(h) +
                                                " is empty or too large");
        const char* names[4] = {"R", "G", "B", "A"};
        for (const char* name : names)
            if (!in.header().channels().findChannel(name))
                throw InputError(path.string(), std::string("has no channel ") + name);
        Image image(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h));
        const std::size_t pixel_stride = sizeof(std::array<float, 4>);
        const std::size_t row_stride = pixel_stride * image.width();
        // The slices address the pixel (x, y) of the data window at base + x·xStride + y·yStride,
        // so base is moved back by the window's origin.
        char* base = reinterpret_cast<char*>(&image.rgba(0, 0)) -
                     std::ptrdiff_t{window.min.x} * std::ptrdiff_t(pixel_stride) -
                     std::ptrdiff_t{window.min.y} * std::ptrdiff_t(row_stride);
        Imf::FrameBuffer fb;
        for (int k = 0; k < 4; ++k)
            fb.insert(names[k], Imf::Slice(Imf::FLOAT, base + k * sizeof(float), pixel_stride, row_stride));
        in.setFrameBuffer(fb);
        in.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path.string(), std::string("reading OpenEXR failed: ") + e.what());
    }
}

}  // namespace cylacc
