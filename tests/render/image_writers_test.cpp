// Pins runtime/image/image_writers.h: files read back with OpenEXR and libpng themselves equal what was
// written, extra channels included, and a failed write leaves nothing behind.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <png.h>

#include "format/common/error.h"
#include "runtime/image/image_writers.h"

namespace cylacc {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
struct ScratchDir {
    fs::path path;
    explicit ScratchDir(const std::string& name)
        : path(fs::temp_directory_path() / ("cylacc_render_" + name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(path)) names.push_back(e.path().filename().string());
        return names;
    }
};

Image test_image() {
    Image image(7, 5);
    ImageChannel& cells = image.add_channel("cells_tested", ChannelType::kUint);
    ImageChannel& depth = image.add_channel("depth", ChannelType::kFloat);
    for (std::uint32_t y = 0; y < image.height(); ++y)
        for (std::uint32_t x = 0; x < image.width(); ++x) {
            const float a = float(x + y) / 10.0f;
            image.rgba(x, y) = {a * 0.3f, a * 0.6f, a * float(y) / 4.0f, a};
            cells.uints[image.index(x, y)] = 4000000000u + x * 1000u + y;  // above 2^31: unsigned survives
            depth.floats[image.index(x, y)] = -1.5f * float(x) + 1e-7f * float(y);
        }
    return image;
}

TEST_CASE("EXR read back with OpenEXR equals what was written, extra channels included") {
    ScratchDir dir("exr");
    const Image image = test_image();
    const fs::path path = dir.path / "frame.exr";
    write_exr(image, path);
    CHECK(dir.entries() == std::vector<std::string>{"frame.exr"});

    Imf::InputFile in(path.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    REQUIRE(dw.max.x - dw.min.x + 1 == 7);
    REQUIRE(dw.max.y - dw.min.y + 1 == 5);
    const Imf::ChannelList& channels = in.header().channels();
    for (const char* name : {"R", "G", "B", "A", "depth"}) {
        REQUIRE(channels.findChannel(name) != nullptr);
        CHECK(channels.findChannel(name)->type == Imf::FLOAT);
    }
    REQUIRE(channels.findChannel("cells_tested") != nullptr);
    CHECK(channels.findChannel("cells_tested")->type == Imf::UINT);

    const std::size_t n = 35;
    std::vector<float> rgba(4 * n), depth(n);
    std::vector<std::uint32_t> cells(n);
    Imf::FrameBuffer fb;
    const char* names[4] = {"R", "G", "B", "A"};
    for (int k = 0; k < 4; ++k)
        fb.insert(names[k], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgba.data() + k), 16, 16 * 7));
    fb.insert("cells_tested", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(cells.data()), 4, 4 * 7));
    fb.insert("depth", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(depth.data()), 4, 4 * 7));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < 4; ++k) CHECK(rgba[4 * i + k] == image.rgba_pixels()[i][k]);
        CHECK(cells[i] == image.channel("cells_tested")->uints[i]);
        CHECK(depth[i] == image.channel("depth")->floats[i]);
    }
}

// The sRGB transfer function as IEC 61966-2-1 states it.
double srgb(double linear) {
    return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

TEST_CASE("PNG read back with libpng is the sRGB preview over the background") {
    ScratchDir dir("png");
    Image image(3, 2);
    image.rgba(0, 0) = {0, 0, 0, 0};           // empty: the background
    image.rgba(1, 0) = {0.5f, 0.2f, 0.05f, 1};  // opaque
    image.rgba(2, 0) = {0.25f, 0, 0, 0.5f};     // half covered, premultiplied
    image.rgba(0, 1) = {2, -1, 0.001f, 1};      // out of range: clamped
    const PngConfig config{{0.1f, 0.2f, 0.4f}};
    const fs::path path = dir.path / "preview.png";
    write_png(image, path, config);

    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&png, path.c_str()));
    CHECK(png.width == 3);
    CHECK(png.height == 2);
    png.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(png));
    REQUIRE(png_image_finish_read(&png, nullptr, px.data(), 0, nullptr));
    const auto expect = [&](int x, int y, double r, double g, double b) {
        const std::uint8_t* p = &px[3 * (std::size_t(y) * 3 + std::size_t(x))];
        const double want[3] = {r, g, b};
        for (int k = 0; k < 3; ++k) {
            const double v = 255.0 * srgb(std::min(1.0, std::max(0.0, want[k])));
            CHECK(std::abs(double(p[k]) - v) <= 0.5 + 1e-3);
        }
    };
    expect(0, 0, 0.1, 0.2, 0.4);
    expect(1, 0, 0.5, 0.2, 0.05);
    expect(2, 0, 0.25 + 0.5 * 0.1, 0.5 * 0.2, 0.5 * 0.4);
    expect(0, 1, 1.0, 0.0, 0.001);
    expect(1, 1, 0.1, 0.2, 0.4);
}

TEST_CASE("a failed write leaves no file behind") {
    ScratchDir dir("fail");
    const Image image = test_image();
    // Into a directory that does not exist.
    CHECK_THROWS_AS(write_exr(image, dir.path / "missing" / "a.exr"), InputError);
    CHECK_THROWS_AS(write_png(image, dir.path / "missing" / "a.png"), InputError);
    // Onto a non-empty directory: the final rename fails after the bytes were written.
    fs::create_directories(dir.path / "occupied" / "inner");
    try {
        write_exr(image, dir.path / "occupied");
        FAIL("wrote over a directory");
    } catch (const InputError& e) {
        CHECK(e.subject() == (dir.path / "occupied").string());
    }
    CHECK_THROWS_AS(write_png(image, dir.path / "occupied"), InputError);
    // An empty image is refused before anything is created.
    CHECK_THROWS_AS(write_exr(Image(), dir.path / "empty.exr"), InputError);
    CHECK_THROWS_AS(write_png(Image(0, 3), dir.path / "empty.png"), InputError);
    CHECK(dir.entries() == std::vector<std::string>{"occupied"});
    CHECK(fs::is_directory(dir.path / "occupied" / "inner"));
}

TEST_CASE("rewriting a file replaces it whole") {
    ScratchDir dir("rewrite");
    const fs::path path = dir.path / "frame.png";
    {
        std::ofstream old(path);
        old << "an older, unrelated file";
    }
    write_png(test_image(), path);
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&png, path.c_str()));
    CHECK(png.width == 7);
    png_image_free(&png);
    CHECK(dir.entries() == std::vector<std::string>{"frame.png"});
}

}  // namespace
}  // namespace cylacc
