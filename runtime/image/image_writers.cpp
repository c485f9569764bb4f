#include "runtime/image/image_writers.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>
#include <png.h>

#include "format/common/atomic_file.h"
#include "format/common/error.h"

namespace cylacc {
namespace {

// OpenEXR's writer seeks back to patch the line-offset table, so the memory stream is seekable.
class MemoryOStream : public Imf::OStream {
public:
    explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
    void write(const char c[], int n) override {
        const std::size_t count = static_cast<std::size_t>(n);
        if (pos_ + count > bytes_.size()) bytes_.resize(pos_ + count);
        std::memcpy(bytes_.data() + pos_, c, count);
        pos_ += count;
    }
    uint64_t tellp() override { return pos_; }
    void seekp(uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }
    const std::vector<char>& bytes() const { return bytes_; }

private:
    std::vector<char> bytes_;
    std::size_t pos_ = 0;
};

void check_writable(std::uint32_t width, std::uint32_t height, const std::filesystem::path& path) {
    if (width == 0 || height == 0) throw InputError(path.string(), "cannot write an empty image");
    // Both formats index rows with signed 32-bit integers.
    constexpr std::uint32_t kMax = static_cast<std::uint32_t>(std::numeric_limits<int>::max() / 16);
    if (width > kMax || height > kMax)
        throw InputError(path.string(), "image too large to write");
}

void write_bytes(const std::filesystem::path& path, const void* data, std::size_t size) {
    AtomicFile file(path);
    file.write(data, size);
    file.commit();
}

}  // namespace

void write_exr(const Image& image, const std::filesystem::path& path) {
    check_writable(image.width(), image.height(), path);
    const int w = static_cast<int>(image.width()), h = static_cast<int>(image.height());
    MemoryOStream stream(path.string());
    try {
        Imf::Header header(w, h);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::FrameBuffer fb;
        const std::size_t pixel_stride = sizeof(std::array<float, 4>);
        const std::size_t row_stride = pixel_stride * image.width();
        // OpenEXR reads through non-const pointers but does not write when saving.
        char* base = const_cast<char*>(reinterpret_cast<const char*>(image.rgba_pixels().data()));
        const char* names[4] = {"R", "G", "B", "A"};
        for (int k = 0; k < 4; ++k) {
            header.channels().insert(names[k], Imf::Channel(Imf::FLOAT));
            fb.insert(names[k], Imf::Slice(Imf::FLOAT, base + k * sizeof(float), pixel_stride, row_stride));
        }
        for (const ImageChannel& c : image.channels()) {
            const bool is_float = c.type == ChannelType::kFloat;
            const Imf::PixelType type = is_float ? Imf::FLOAT : Imf::UINT;
            char* data = is_float ? const_cast<char*>(reinterpret_cast<const char*>(c.floats.data()))
                                  : const_cast<char*>(reinterpret_cast<const char*>(c.uints.data()));
            header.channels().insert(c.name, Imf::Channel(type));
            fb.insert(c.name, Imf::Slice(type, data, 4, 4 * image.width()));
        }
        Imf::OutputFile out(stream, header, 1);
        out.setFrameBuffer(fb);
        out.writePixels(h);
    } catch (const std::exception& e) {
        throw InputError(path.string(), std::string("encoding OpenEXR failed: ") + e.what());
    }
    write_bytes(path, stream.bytes().data(), stream.bytes().size());
}

float linear_to_srgb(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

std::uint8_t linear_to_srgb_byte(float linear) {
    return static_cast<std::uint8_t>(std::lround(linear_to_srgb(linear) * 255.0f));
}

PreviewImage srgb_preview(const Image& image, const PngConfig& config) {
    PreviewImage preview{image.width(), image.height(), std::vector<std::uint8_t>(image.pixel_count() * 3)};
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        const std::array<float, 4>& p = image.rgba_pixels()[i];
        const float cover = 1.0f - std::clamp(p[3], 0.0f, 1.0f);
        for (int k = 0; k < 3; ++k) {
            float v = p[static_cast<std::size_t>(k)] + cover * config.background[static_cast<std::size_t>(k)];
            if (!std::isfinite(v)) v = 0.0f;
            preview.rgb[3 * i + static_cast<std::size_t>(k)] = linear_to_srgb_byte(v);
        }
    }
    return preview;
}

void write_png(const PreviewImage& preview, const std::filesystem::path& path) {
    check_writable(preview.width, preview.height, path);
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = preview.width;
    png.height = preview.height;
    png.format = PNG_FORMAT_RGB;
    png_alloc_size_t size = 0;
    const png_int_32 stride = static_cast<png_int_32>(3 * preview.width);
    if (!png_image_write_get_memory_size(png, size, 0, preview.rgb.data(), stride, nullptr))
        throw InputError(path.string(), std::string("encoding PNG failed: ") + png.message);
    std::vector<std::uint8_t> encoded(size);
    if (!png_image_write_to_memory(&png, encoded.data(), &size, 0, preview.rgb.data(), stride, nullptr))
        throw InputError(path.string(), std::string("encoding PNG failed: ") + png.message);
    write_bytes(path, encoded.data(), size);
}

void write_png(const Image& image, const std::filesystem::path& path, const PngConfig& config) {
    check_writable(image.width(), image.height(), path);
    write_png(srgb_preview(image, config), path);
}

}  // namespace cylacc
