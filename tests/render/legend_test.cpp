// Pins runtime/image/legend.h and runtime/render/render_legend.h: the legend is a band below the
// picture, which keeps every pixel it had; the text it names is drawn where the layout puts it
// (its glyph coverage, rendered on its own, is what the band shows there, and another string's is
// not); the colour bar runs from the transfer function's low colour to its high one, under its
// opacity's profile; a missing or unreadable font is one InputError naming the file.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "format/common/error.h"
#include "runtime/image/legend.h"
#include "runtime/render/render_legend.h"

namespace cylacc {
namespace {

const Font& dejavu() {
    static const Font font(kDefaultFontPath);
    return font;
}

// A picture with something in every pixel, so that a changed pixel shows.
PreviewImage test_picture(std::uint32_t width, std::uint32_t height) {
    PreviewImage p{width, height, std::vector<std::uint8_t>(std::size_t{width} * height * 3)};
    for (std::size_t i = 0; i < p.rgb.size(); ++i) p.rgb[i] = static_cast<std::uint8_t>(37 + i * 7);
    return p;
}

Legend test_legend(std::string title) {
    return {std::move(title), {{0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f}}, {}, "-2.5", "1.5e6"};
}

std::array<std::uint8_t, 3> rgb_at(const PreviewImage& image, std::uint32_t x, std::uint32_t y) {
    const std::uint8_t* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
}

// Pixels of `mask` placed at (left, top) in `image` that disagree with it: full coverage must show
// the text colour, none the band's background.
std::size_t mask_mismatches(const PreviewImage& image, const TextMask& mask, std::uint32_t left, std::uint32_t top) {
    std::size_t wrong = 0;
    for (std::uint32_t y = 0; y < mask.height; ++y)
        for (std::uint32_t x = 0; x < mask.width && left + x < image.width; ++x) {
            const std::array<std::uint8_t, 3> shown = rgb_at(image, left + x, top + y);
            if (mask.at(x, y) == 255 && shown != kLegendText) ++wrong;
            if (mask.at(x, y) == 0 && shown != kLegendBackground) ++wrong;
        }
    return wrong;
}

TEST_CASE("the legend is a band below the picture, whose pixels stay as they were") {
    const PreviewImage picture = test_picture(256, 200);
    const PreviewImage out = with_legend(picture, test_legend("pressure · frame 3"), dejavu());
    REQUIRE(out.width == picture.width);
    REQUIRE(out.height > picture.height);
    CHECK(std::equal(picture.rgb.begin(), picture.rgb.end(), out.rgb.begin()));
    // The band holds text and the bar: not all background.
    std::size_t lit = 0;
    for (std::uint32_t y = picture.height; y < out.height; ++y)
        for (std::uint32_t x = 0; x < out.width; ++x) lit += rgb_at(out, x, y) != kLegendBackground;
    CHECK(lit > 1000);
    // Too narrow for text: left as it was.
    const PreviewImage narrow = test_picture(kMinLegendWidth - 1, 40);
    CHECK(with_legend(narrow, test_legend("pressure"), dejavu()).rgb == narrow.rgb);
}

TEST_CASE("the legend draws the field's name and the range's ends where its layout puts them") {
    const PreviewImage picture = test_picture(320, 160);
    const Legend legend = test_legend("pressure · frame 3 · t = 0.015");
    const PreviewImage out = with_legend(picture, legend, dejavu());
    const std::uint32_t pixels = legend_font_pixels(picture.width);
    const TextMask title = dejavu().render(legend.title, pixels);
    const TextMask low = dejavu().render(legend.low_label, pixels);
    const TextMask high = dejavu().render(legend.high_label, pixels);
    const LegendLayout layout = legend_layout(picture.width, picture.height, title, low, high);
    REQUIRE(out.height == picture.height + layout.band_height);
    REQUIRE(title.width > 50);
    CHECK(mask_mismatches(out, title, layout.title_x, layout.title_y) == 0);
    CHECK(mask_mismatches(out, low, layout.low_x, layout.low_y) == 0);
    CHECK(mask_mismatches(out, high, layout.high_x, layout.high_y) == 0);
    CHECK(layout.high_x + high.width <= picture.width);
    // Another field's name at the same place does not match what is drawn.
    const TextMask other = dejavu().render("velocity · frame 3 · t = 0.015", pixels);
    CHECK(mask_mismatches(out, other, layout.title_x, layout.title_y) > 50);
}

TEST_CASE("the legend's bar runs from the low colour to the high one, in sRGB") {
    const PreviewImage out = with_legend(test_picture(256, 64), test_legend("pressure"), dejavu());
    const LegendLayout layout = legend_layout(256, 64, dejavu().render("pressure", legend_font_pixels(256)),
                                              dejavu().render("-2.5", legend_font_pixels(256)),
                                              dejavu().render("1.5e6", legend_font_pixels(256)));
    const std::uint32_t middle_row = layout.bar.y + layout.bar.height / 2;
    const std::array<std::uint8_t, 3> left = rgb_at(out, layout.bar.x, middle_row);
    const std::array<std::uint8_t, 3> right = rgb_at(out, layout.bar.x + layout.bar.width - 1, middle_row);
    CHECK(left[2] >= 254);
    CHECK(left[0] <= 40);
    CHECK(right[0] >= 254);
    CHECK(right[2] <= 40);
    // Half way the linear mix of blue and red is 0.5 each, sRGB-encoded.
    const std::array<std::uint8_t, 3> centre = rgb_at(out, layout.bar.x + layout.bar.width / 2, middle_row);
    CHECK(int(centre[0]) == Approx(int(linear_to_srgb_byte(0.5f))).margin(3));
    CHECK(int(centre[2]) == Approx(int(linear_to_srgb_byte(0.5f))).margin(3));
}

TEST_CASE("the legend's opacity profile rises with the opacity, in the bar's colours") {
    Legend legend = test_legend("pressure");
    legend.opacity = {0.0f, 0.02f, 0.0f, 0.04f};  // a low peak, then the highest at the top end
    const PreviewImage out = with_legend(test_picture(256, 64), legend, dejavu());
    const std::uint32_t pixels = legend_font_pixels(256);
    const LegendLayout layout = legend_layout(256, 64, dejavu().render("pressure", pixels),
                                              dejavu().render("-2.5", pixels), dejavu().render("1.5e6", pixels));
    const LegendRect& p = layout.profile;
    REQUIRE(p.height > 4);
    REQUIRE(p.y + p.height < layout.bar.y);
    const auto column_height = [&](std::uint32_t x) {
        std::uint32_t rows = 0;
        for (std::uint32_t y = p.y; y < p.y + p.height; ++y) rows += rgb_at(out, x, y) != kLegendBackground;
        return rows;
    };
    const std::uint32_t first = p.x, last = p.x + p.width - 1;
    const std::uint32_t low_peak = p.x + p.width / 3, trough = p.x + 2 * p.width / 3;
    CHECK(column_height(first) == 0);
    CHECK(column_height(last) >= p.height - 1);
    CHECK(column_height(low_peak) == Approx(p.height / 2.0).margin(1.5));
    CHECK(column_height(trough) <= 1);
    // Filled with the bar's colour in that column.
    CHECK(rgb_at(out, last, p.y + p.height - 1) == rgb_at(out, last, layout.bar.y + layout.bar.height / 2));
}

TEST_CASE("legend numbers have four significant digits and short exponents") {
    CHECK(legend_number(0.0) == "0");
    CHECK(legend_number(-0.0) == "0");
    CHECK(legend_number(101325.4) == "101325");
    CHECK(legend_number(1.0) == "1");
    CHECK(legend_number(-2.5) == "-2.5");
    CHECK(legend_number(0.0123456) == "0.01235");
    CHECK(legend_number(3.14159) == "3.142");
    CHECK(legend_number(1.5e6) == "1.5e6");
    CHECK(legend_number(-2.5e-4) == "-2.5e-4");
    CHECK(legend_number(6.02214e23) == "6.022e23");
}

TEST_CASE("a missing or unreadable font is one error naming the file") {
    const std::filesystem::path missing = "/nonexistent/cylacc/NoSuchFont.ttf";
    try {
        Font font(missing);
        FAIL("a missing font was accepted");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find(missing.string()) != std::string::npos);
        CHECK(std::string(e.what()).find("fonts-dejavu-core") != std::string::npos);
    }
    const std::filesystem::path text = std::filesystem::temp_directory_path() /
                                       ("cylacc_not_a_font_" + std::to_string(::getpid()) + ".ttf");
    std::ofstream(text) << "not a font";
    CHECK_THROWS_AS(Font(text), InputError);
    std::filesystem::remove(text);
}

TEST_CASE("a render's legend names its field, component, frame and time, and samples its transfer function") {
    CHECK(legend_field_label("velocity_magnitude") == "velocity (magnitude)");
    CHECK(legend_field_label("pressure") == "pressure");
    CHECK(legend_field_label("_magnitude") == "_magnitude");

    RenderOutcome outcome;
    outcome.field = "velocity_magnitude";
    outcome.frame = 40;
    outcome.tf = builtin_transfer_function("coolwarm");
    outcome.tf.set_range(-3.5, 120000.0);
    CHECK(legend_title(outcome) == "velocity (magnitude) · frame 40");
    outcome.frame_time = 0.0207;
    CHECK(legend_title(outcome) == "velocity (magnitude) · frame 40 · t = 0.0207");

    const Legend legend = render_legend(outcome);
    CHECK(legend.low_label == "-3.5");
    CHECK(legend.high_label == "120000");
    REQUIRE(legend.colours.size() == kLegendColourCount);
    const Rgba<double> low = outcome.tf.evaluate(-3.5), high = outcome.tf.evaluate(120000.0);
    CHECK(legend.colours.front()[0] == Approx(low.r));
    CHECK(legend.colours.front()[2] == Approx(low.b));
    CHECK(legend.colours.back()[0] == Approx(high.r));
    CHECK(legend.colours.back()[2] == Approx(high.b));
    REQUIRE(legend.opacity.size() == kLegendColourCount);
    CHECK(legend.opacity.front() == Approx(low.a));
    CHECK(legend.opacity.back() == Approx(high.a));
}

}  // namespace
}  // namespace cylacc
