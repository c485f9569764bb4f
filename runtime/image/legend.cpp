#include "runtime/image/legend.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include <ft2build.h>
#include FT_FREETYPE_H

#include "format/common/error.h"

namespace cylacc {
namespace {

constexpr char32_t kReplacementCharacter = 0xFFFD;

// UTF-8 code points; a byte that starts no valid sequence becomes U+FFFD.
std::vector<char32_t> code_points(std::string_view text) {
    std::vector<char32_t> out;
    for (std::size_t i = 0; i < text.size();) {
        const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
        const unsigned char lead = byte(i);
        const std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
        bool valid = length != 0 && i + length <= text.size();
        char32_t cp = length == 1 ? lead : lead & (0x7F >> length);
        for (std::size_t k = 1; valid && k < length; ++k) {
            valid = (byte(i + k) & 0xC0) == 0x80;
            cp = (cp << 6) | (byte(i + k) & 0x3F);
        }
        out.push_back(valid ? cp : kReplacementCharacter);
        i += valid ? length : 1;
    }
    return out;
}

// A glyph's coverage where it lands on the line: x from the pen's start, y from the line's top.
struct PlacedGlyph {
    int x = 0, y = 0;
    std::uint32_t width = 0, rows = 0;
    std::vector<std::uint8_t> coverage;
};

int ceil_pixels(FT_Pos value_26_6) { return static_cast<int>((value_26_6 + 63) >> 6); }
int round_pixels(FT_Pos value_26_6) { return static_cast<int>((value_26_6 + 32) >> 6); }

void blend_text(PreviewImage& image, const TextMask& mask, std::uint32_t left, std::uint32_t top) {
    for (std::uint32_t y = 0; y < mask.height && top + y < image.height; ++y)
        for (std::uint32_t x = 0; x < mask.width && left + x < image.width; ++x) {
            const unsigned c = mask.at(x, y);
            if (c == 0) continue;
            std::uint8_t* p = image.pixel(left + x, top + y);
            for (std::size_t k = 0; k < 3; ++k)
                p[k] = static_cast<std::uint8_t>((p[k] * (255 - c) + kLegendText[k] * c + 127) / 255);
        }
}

void fill(PreviewImage& image, const LegendRect& r, const std::array<std::uint8_t, 3>& colour) {
    for (std::uint32_t y = r.y; y < r.y + r.height && y < image.height; ++y)
        for (std::uint32_t x = r.x; x < r.x + r.width && x < image.width; ++x) std::memcpy(image.pixel(x, y), colour.data(), 3);
}

// The colour at t ∈ [0, 1] of colours at evenly spaced positions, interpolated linearly.
std::array<float, 3> colour_at(const std::vector<std::array<float, 3>>& colours, double t) {
    if (colours.size() == 1) return colours.front();
    const double x = std::clamp(t, 0.0, 1.0) * double(colours.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(x), colours.size() - 2);
    const float f = static_cast<float>(x - double(i));
    std::array<float, 3> c{};
    for (std::size_t k = 0; k < 3; ++k) c[k] = colours[i][k] + f * (colours[i + 1][k] - colours[i][k]);
    return c;
}

// The bar: the colours left (low) to right (high), framed by a line of the text colour.
void draw_bar(PreviewImage& image, const LegendRect& bar, const std::vector<std::array<float, 3>>& colours) {
    fill(image, {bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2}, kLegendText);
    for (std::uint32_t x = 0; x < bar.width; ++x) {
        const std::array<float, 3> c = colour_at(colours, (double(x) + 0.5) / double(bar.width));
        const std::array<std::uint8_t, 3> srgb{linear_to_srgb_byte(c[0]), linear_to_srgb_byte(c[1]),
                                               linear_to_srgb_byte(c[2])};
        fill(image, {bar.x + x, bar.y, 1, bar.height}, srgb);
    }
}

// Each column of the profile filled from its bottom, in the bar's colour there, to the height of
// the opacity there relative to the highest.
void draw_profile(PreviewImage& image, const LegendRect& profile, const Legend& legend) {
    if (legend.opacity.empty()) return;
    const float highest = *std::max_element(legend.opacity.begin(), legend.opacity.end());
    if (!(highest > 0.0f)) return;
    for (std::uint32_t x = 0; x < profile.width; ++x) {
        const double t = (double(x) + 0.5) / double(profile.width);
        const double position = t * double(legend.opacity.size() - 1);
        const std::size_t i = std::min(static_cast<std::size_t>(position), legend.opacity.size() - 1);
        const std::size_t j = std::min(i + 1, legend.opacity.size() - 1);
        const double a = legend.opacity[i] + (position - double(i)) * (legend.opacity[j] - legend.opacity[i]);
        const auto rows = static_cast<std::uint32_t>(std::lround(std::clamp(a / highest, 0.0, 1.0) * profile.height));
        const std::array<float, 3> c = colour_at(legend.colours, t);
        const std::array<std::uint8_t, 3> srgb{linear_to_srgb_byte(c[0]), linear_to_srgb_byte(c[1]),
                                               linear_to_srgb_byte(c[2])};
        fill(image, {profile.x + x, profile.y + profile.height - rows, 1, rows}, srgb);
    }
}

}  // namespace

struct Font::Face {
    FT_Library library = nullptr;
    FT_Face face = nullptr;
    ~Face() {
        if (face) FT_Done_Face(face);
        if (library) FT_Done_FreeType(library);
    }
};

Font::Font(const std::filesystem::path& path) : path_(path), face_(std::make_unique<Face>()) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
        throw InputError(path.string(), "font not found (install fonts-dejavu-core, or give --font FILE)");
    if (FT_Init_FreeType(&face_->library)) throw InputError(path.string(), "FreeType failed to start");
    if (FT_New_Face(face_->library, path.c_str(), 0, &face_->face))
        throw InputError(path.string(), "not a font FreeType can read");
    if (!FT_IS_SCALABLE(face_->face)) throw InputError(path.string(), "not a scalable (TrueType or OpenType) font");
}

Font::~Font() = default;
Font::Font(Font&&) noexcept = default;
Font& Font::operator=(Font&&) noexcept = default;

TextMask Font::render(std::string_view text, std::uint32_t pixel_size) const {
    FT_Face face = face_->face;
    if (FT_Set_Pixel_Sizes(face, 0, pixel_size))
        throw InputError(path_.string(), "cannot scale the font to " + std::to_string(pixel_size) + " pixels");
    const int ascent = ceil_pixels(face->size->metrics.ascender);
    const int descent = ceil_pixels(-face->size->metrics.descender);
    std::vector<PlacedGlyph> glyphs;
    int pen = 0, left = 0, right = 0;
    FT_UInt previous = 0;
    for (const char32_t cp : code_points(text)) {
        const FT_UInt index = FT_Get_Char_Index(face, cp);
        if (previous && index && FT_HAS_KERNING(face)) {
            FT_Vector kerning{};
            if (!FT_Get_Kerning(face, previous, index, FT_KERNING_DEFAULT, &kerning)) pen += round_pixels(kerning.x);
        }
        if (FT_Load_Glyph(face, index, FT_LOAD_RENDER) || face->glyph->bitmap.pixel_mode != FT_PIXEL_MODE_GRAY)
            throw InputError(path_.string(), "cannot draw the glyph of code point " + std::to_string(cp));
        const FT_GlyphSlot slot = face->glyph;
        const FT_Bitmap& bitmap = slot->bitmap;
        PlacedGlyph g{pen + slot->bitmap_left, ascent - slot->bitmap_top, bitmap.width, bitmap.rows, {}};
        g.coverage.resize(std::size_t{g.width} * g.rows);
        for (std::uint32_t r = 0; r < g.rows; ++r)
            std::memcpy(g.coverage.data() + std::size_t{r} * g.width, bitmap.buffer + std::ptrdiff_t(r) * bitmap.pitch, g.width);
        left = std::min(left, g.x);
        right = std::max(right, g.x + static_cast<int>(g.width));
        pen += round_pixels(slot->advance.x);
        previous = index;
        glyphs.push_back(std::move(g));
    }
    TextMask mask;
    if (glyphs.empty()) return mask;
    mask.width = static_cast<std::uint32_t>(std::max(pen, right) - left);
    mask.height = static_cast<std::uint32_t>(ascent + descent);
    mask.ascent = static_cast<std::uint32_t>(ascent);
    mask.coverage.assign(std::size_t{mask.width} * mask.height, 0);
    for (const PlacedGlyph& g : glyphs)
        for (std::uint32_t r = 0; r < g.rows; ++r) {
            const int y = g.y + static_cast<int>(r);
            if (y < 0 || y >= static_cast<int>(mask.height)) continue;  // beyond the face's ascent or descent
            for (std::uint32_t c = 0; c < g.width; ++c) {
                std::uint8_t& m = mask.coverage[std::size_t(y) * mask.width + std::size_t(g.x - left) + c];
                m = std::max(m, g.coverage[std::size_t{r} * g.width + c]);
            }
        }
    return mask;
}

std::uint32_t legend_font_pixels(std::uint32_t width) {
    return std::clamp<std::uint32_t>((width + 12) / 24, 11, 22);
}

LegendLayout legend_layout(std::uint32_t width, std::uint32_t height, const TextMask& title, const TextMask& low,
                           const TextMask& high) {
    LegendLayout l;
    l.font_pixels = legend_font_pixels(width);
    const std::uint32_t pad = l.font_pixels / 2 + 2;
    l.band_top = height;
    l.title_x = pad;
    l.title_y = height + pad / 2;
    const std::uint32_t line = std::max({title.height, low.height, high.height, l.font_pixels});
    const std::uint32_t profile_height = l.font_pixels;
    l.profile = {pad, l.title_y + line + pad / 2, width - 2 * pad, profile_height};
    l.bar = {pad, l.profile.y + profile_height + 1, width - 2 * pad, l.font_pixels};
    l.low_x = pad;
    l.low_y = l.bar.y + l.bar.height + 3;
    l.high_x = width - pad - std::min(high.width, width - 2 * pad);
    l.high_y = l.low_y;
    l.band_height = l.low_y + line + pad / 2 - height;
    return l;
}

PreviewImage with_legend(const PreviewImage& preview, const Legend& legend, const Font& font) {
    assert(!legend.colours.empty());
    if (preview.width < kMinLegendWidth) return preview;
    const std::uint32_t pixels = legend_font_pixels(preview.width);
    const TextMask title = font.render(legend.title, pixels);
    const TextMask low = font.render(legend.low_label, pixels);
    const TextMask high = font.render(legend.high_label, pixels);
    const LegendLayout layout = legend_layout(preview.width, preview.height, title, low, high);
    PreviewImage out{preview.width, preview.height + layout.band_height, preview.rgb};
    out.rgb.resize(std::size_t{out.width} * out.height * 3);
    fill(out, {0, layout.band_top, out.width, layout.band_height}, kLegendBackground);
    draw_bar(out, layout.bar, legend.colours);
    draw_profile(out, layout.profile, legend);
    blend_text(out, title, layout.title_x, layout.title_y);
    blend_text(out, low, layout.low_x, layout.low_y);
    blend_text(out, high, layout.high_x, layout.high_y);
    return out;
}

std::string legend_number(double value) {
    if (!std::isfinite(value)) return value != value ? "nan" : value > 0 ? "inf" : "-inf";
    const double magnitude = std::fabs(value);
    if (magnitude < 0.5e-12) return "0";
    char text[48];
    const auto trim_zeros = [](std::string digits) {
        if (digits.find('.') == std::string::npos) return digits;
        while (digits.back() == '0') digits.pop_back();
        if (digits.back() == '.') digits.pop_back();
        return digits;
    };
    if (magnitude >= 1e-3 && magnitude < 1e6) {
        const int decimals = std::max(0, 3 - static_cast<int>(std::floor(std::log10(magnitude))));
        std::snprintf(text, sizeof text, "%.*f", decimals, value);
        const std::string fixed = trim_zeros(text);
        return fixed == "-0" ? "0" : fixed;
    }
    std::snprintf(text, sizeof text, "%.3e", value);
    const std::string scientific = text;
    const std::size_t e = scientific.find('e');
    return trim_zeros(scientific.substr(0, e)) + "e" + std::to_string(std::stoi(scientific.substr(e + 1)));
}

}  // namespace cylacc
