#pragma once
// The colour legend of a PNG preview: a band appended below the picture (so it never hides the
// part, which the default view fits to the frame) holding a title line, a colour bar of the
// transfer function with its opacity's profile above it, and the values at the bar's two ends. Text is drawn with FreeType from a TrueType
// font, in sRGB preview space: glyph coverage blends the text colour over the band. The EXR never
// gets a legend; it stays linear data.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/image/image_writers.h"

namespace cylacc {

// Debian's fonts-dejavu-core puts it here; cylacc-render --font names another.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// A line of text as glyph coverage: one byte per pixel (0 none, 255 full), row 0 at the top, the
// baseline `ascent` rows down. Empty text gives a mask of zero width.
struct TextMask {
    std::uint32_t width = 0, height = 0;
    std::uint32_t ascent = 0;
    std::vector<std::uint8_t> coverage;
    std::uint8_t at(std::uint32_t x, std::uint32_t y) const { return coverage[std::size_t{y} * width + x]; }
};

// A TrueType or OpenType face opened with FreeType. Throws InputError(path, ...) when the file is
// missing or FreeType cannot read it.
class Font {
public:
    explicit Font(const std::filesystem::path& path);
    ~Font();
    Font(const Font&) = delete;
    Font& operator=(const Font&) = delete;
    Font(Font&&) noexcept;
    Font& operator=(Font&&) noexcept;

    // `text` (UTF-8; an invalid byte draws as U+FFFD) laid out on one line at `pixel_size`
    // pixels per em, with the face's kerning.
    TextMask render(std::string_view text, std::uint32_t pixel_size) const;
    const std::filesystem::path& path() const { return path_; }

private:
    struct Face;
    std::filesystem::path path_;
    std::unique_ptr<Face> face_;
};

// What the legend says and shows.
struct Legend {
    std::string title;                            // field, component, frame and time
    std::vector<std::array<float, 3>> colours;    // linear RGB, low to high, at evenly spaced values
    // Opacity at the same values, drawn above the bar as a silhouette in the bar's colours, scaled
    // so that the highest reaches the top; empty: no profile.
    std::vector<float> opacity;
    std::string low_label, high_label;            // the values the bar's ends stand for
};

// Where the legend's parts go in a preview `width` pixels wide over a picture `height` tall: all
// rows from band_top down belong to the band.
struct LegendRect {
    std::uint32_t x = 0, y = 0, width = 0, height = 0;
};
struct LegendLayout {
    std::uint32_t band_top = 0, band_height = 0;
    std::uint32_t font_pixels = 0;
    LegendRect bar;
    LegendRect profile;  // the opacity's, just above the bar's frame
    // Top-left corners of the three text masks.
    std::uint32_t title_x = 0, title_y = 0;
    std::uint32_t low_x = 0, low_y = 0;
    std::uint32_t high_x = 0, high_y = 0;
};

// Previews narrower than this get no legend: its text would not fit.
inline constexpr std::uint32_t kMinLegendWidth = 96;

// The text pixel size for a preview `width` pixels wide (about a 24th of it, 11 to 22 pixels).
std::uint32_t legend_font_pixels(std::uint32_t width);

LegendLayout legend_layout(std::uint32_t width, std::uint32_t height, const TextMask& title, const TextMask& low,
                           const TextMask& high);

// The legend's text colour over its band's background (sRGB bytes).
inline constexpr std::array<std::uint8_t, 3> kLegendText{235, 235, 235};
inline constexpr std::array<std::uint8_t, 3> kLegendBackground{0, 0, 0};

// `preview` with the legend's band appended below it: the picture's rows stay as they were.
// Returns the preview unchanged when it is narrower than kMinLegendWidth.
PreviewImage with_legend(const PreviewImage& preview, const Legend& legend, const Font& font);

// The legend's number format: four significant digits, an exponent only outside 1e-3 to 1e5,
// written short ("1.5e6", "-2.5e-4"), and no negative zero.
std::string legend_number(double value);

}  // namespace cylacc
