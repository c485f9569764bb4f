#include "runtime/render/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "format/common/error.h"
#include "runtime/render/paraview_colormap.h"

namespace cylacc {
namespace {

// Colour-map control points. viridis and inferno are every 16th entry (and the last) of the
// 256-entry tables published with matplotlib by N. J. Smith, S. van der Walt and
// E. Firing (2015, "A Better Default Colormap for Matplotlib", released CC0). coolwarm is every
// other entry of the 33-entry table of K. Moreland's diverging cool-to-warm map ("Diverging Color
// Maps for Scientific Visualization", ISVC 2009): end points (0.230, 0.299, 0.754) and
// (0.706, 0.016, 0.150) through the grey (0.865, 0.865, 0.865). Linear interpolation between these
// 17 points stays within 0.03 of the full tables in every component (0.020 viridis, 0.025
// inferno, 0.029 coolwarm): the hue order is kept; more points are a table edit away. The two
// matplotlib maps share their positions, so they share a table: {x, viridis r, g, b, inferno r, g,
// b}; the others are {x, r, g, b}.
constexpr double kViridisInferno[][7] = {
    {0.000000, 0.267004, 0.004874, 0.329415, 0.001462, 0.000466, 0.013866},
    {0.062745, 0.282327, 0.094955, 0.417331, 0.042253, 0.028139, 0.141141},
    {0.125490, 0.278826, 0.175490, 0.483397, 0.129285, 0.047293, 0.290788},
    {0.188235, 0.258965, 0.251537, 0.524736, 0.238273, 0.036621, 0.396353},
    {0.250980, 0.229739, 0.322361, 0.545706, 0.341500, 0.062325, 0.429425},
    {0.313725, 0.199430, 0.387607, 0.554642, 0.441207, 0.099338, 0.431594},
    {0.376471, 0.172719, 0.448791, 0.557885, 0.540920, 0.134729, 0.415123},
    {0.439216, 0.149039, 0.508051, 0.557250, 0.640135, 0.171438, 0.381065},
    {0.501961, 0.127568, 0.566949, 0.550556, 0.735683, 0.215906, 0.330245},
    {0.564706, 0.120638, 0.625828, 0.533488, 0.822386, 0.275197, 0.266085},
    {0.627451, 0.157851, 0.683765, 0.501686, 0.894305, 0.353399, 0.193584},
    {0.690196, 0.246070, 0.738910, 0.452024, 0.946965, 0.449191, 0.115272},
    {0.752941, 0.369214, 0.788888, 0.382914, 0.978422, 0.557937, 0.034931},
    {0.815686, 0.515992, 0.831158, 0.294279, 0.987874, 0.675267, 0.065257},
    {0.878431, 0.678489, 0.863742, 0.189503, 0.974638, 0.797692, 0.206332},
    {0.941176, 0.845561, 0.887322, 0.099702, 0.947594, 0.917399, 0.410665},
    {1.000000, 0.993248, 0.906157, 0.143936, 0.988362, 0.998364, 0.644924},
};
constexpr double kCoolwarm[][4] = {
    {0.000000, 0.229806, 0.298718, 0.753683}, {0.062500, 0.303869, 0.406535, 0.844959},
    {0.125000, 0.383013, 0.509419, 0.917388}, {0.187500, 0.466667, 0.604563, 0.968155},
    {0.250000, 0.552953, 0.688929, 0.995376}, {0.312500, 0.639176, 0.759600, 0.998151},
    {0.375000, 0.722193, 0.813953, 0.976575}, {0.437500, 0.798692, 0.849786, 0.931689},
    {0.500000, 0.865395, 0.865410, 0.865396}, {0.562500, 0.924128, 0.827385, 0.774508},
    {0.625000, 0.958853, 0.769768, 0.678008}, {0.687500, 0.969954, 0.694267, 0.579375},
    {0.750000, 0.958003, 0.602842, 0.481776}, {0.812500, 0.923945, 0.497309, 0.387970},
    {0.875000, 0.869187, 0.378313, 0.300267}, {0.937500, 0.795632, 0.241284, 0.220526},
    {1.000000, 0.705673, 0.015556, 0.150233},
};
constexpr double kGrayscale[][4] = {{0, 0, 0, 0}, {1, 1, 1, 1}};

// One control point: the position in row[0], the colour from row[rgb] on.
constexpr TfColorPoint color_point(const double* row, std::size_t rgb) {
    return {row[0], row[rgb], row[rgb + 1], row[rgb + 2]};
}

struct Builtin {
    const char* name;
    std::size_t count;
    TfColorPoint (*point)(std::size_t i);
};
constexpr Builtin kBuiltins[] = {
    {"coolwarm", std::size(kCoolwarm), [](std::size_t i) { return color_point(kCoolwarm[i], 1); }},
    {"grayscale", std::size(kGrayscale), [](std::size_t i) { return color_point(kGrayscale[i], 1); }},
    {"inferno", std::size(kViridisInferno), [](std::size_t i) { return color_point(kViridisInferno[i], 4); }},
    {"viridis", std::size(kViridisInferno), [](std::size_t i) { return color_point(kViridisInferno[i], 1); }},
};

const Builtin* find_builtin(std::string_view name) {
    for (const Builtin& b : kBuiltins)
        if (name == b.name) return &b;
    return nullptr;
}

std::string builtin_list() {
    std::string s;
    for (const Builtin& b : kBuiltins) s += (s.empty() ? "" : ", ") + std::string(b.name);
    return s;
}

std::vector<TfOpacityPoint> default_ramp() { return opacity_preset(kDefaultOpacityPreset); }

// Isosurface-like bands: kBandCount triangular peaks of this half width and opacity, evenly
// spaced, with nothing between them, so each band reads as a shell at one value.
constexpr int kBandCount = 5;
constexpr double kBandHalfWidth = 0.025;
constexpr double kBandOpacity = 0.5;

std::vector<TfOpacityPoint> bands() {
    std::vector<TfOpacityPoint> points{{0.0, 0.0}};
    for (int i = 0; i < kBandCount; ++i) {
        const double centre = (i + 0.5) / kBandCount;
        points.push_back({centre - kBandHalfWidth, 0.0});
        points.push_back({centre, kBandOpacity});
        points.push_back({centre + kBandHalfWidth, 0.0});
    }
    points.push_back({1.0, 0.0});
    return points;
}

struct OpacityPreset {
    const char* name;
    std::vector<TfOpacityPoint> (*points)();
};
// "high" and "low" hide the lower or upper 60% of the range and ramp steeply over the rest, so
// the extremes stand out against a clear volume.
constexpr OpacityPreset kOpacityPresets[] = {
    {"ramp", [] { return std::vector<TfOpacityPoint>{{0.0, 0.0}, {1.0, kDefaultMaxOpacity}}; }},
    {"flat", [] { return std::vector<TfOpacityPoint>{{0.0, 0.5 * kDefaultMaxOpacity}, {1.0, 0.5 * kDefaultMaxOpacity}}; }},
    {"bands", bands},
    {"high", [] { return std::vector<TfOpacityPoint>{{0.0, 0.0}, {0.6, 0.0}, {1.0, 0.25}}; }},
    {"low", [] { return std::vector<TfOpacityPoint>{{0.0, 0.25}, {0.4, 0.0}, {1.0, 0.0}}; }},
};

// Piecewise-linear interpolation over points with non-decreasing x; `get(i, k)` is component k of
// point i. Clamps to the end points; at a repeated x (a step) the later point wins.
template <class P, class Get>
double interpolate(const std::vector<P>& points, double x, int component, Get get) {
    if (!(x > points.front().x)) return get(points.front(), component);
    if (!(x < points.back().x)) return get(points.back(), component);
    const auto upper = std::upper_bound(points.begin(), points.end(), x,
                                        [](double v, const P& p) { return v < p.x; });
    const P& b = *upper;
    const P& a = *(upper - 1);
    const double span = b.x - a.x;
    const double f = span > 0 ? (x - a.x) / span : 1.0;
    return get(a, component) + f * (get(b, component) - get(a, component));
}

double color_component(const TfColorPoint& p, int k) { return k == 0 ? p.r : (k == 1 ? p.g : p.b); }
double opacity_component(const TfOpacityPoint& p, int) { return p.a; }

using Json = nlohmann::json;

std::vector<double> numbers_of(const Json& entry, std::size_t n, const std::string& subject, const char* key,
                               std::size_t index) {
    const std::string where = std::string("\"") + key + "\"[" + std::to_string(index) + "]";
    if (!entry.is_array() || entry.size() != n)
        throw InputError(subject, where + " must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (const Json& e : entry) {
        if (!e.is_number()) throw InputError(subject, where + " must hold numbers only");
        const double d = e.get<double>();
        if (!std::isfinite(d)) throw InputError(subject, where + " holds a non-finite number");
        v.push_back(d);
    }
    for (std::size_t k = 1; k < n; ++k)
        if (v[k] < 0.0 || v[k] > 1.0)
            throw InputError(subject, where + ": colour and opacity components must be in [0, 1]");
    return v;
}

// Reads [[x, c1, ..., c_{n-1}], ...]: at least two points, x non-decreasing, first x < last x.
std::vector<std::vector<double>> point_list(const Json& root, const char* key, std::size_t n,
                                            const std::string& subject) {
    const Json& list = root.at(key);
    if (!list.is_array() || list.size() < 2)
        throw InputError(subject, std::string("\"") + key + "\" must be an array of at least two points");
    std::vector<std::vector<double>> points;
    for (std::size_t i = 0; i < list.size(); ++i) {
        points.push_back(numbers_of(list[i], n, subject, key, i));
        if (i > 0 && points[i][0] < points[i - 1][0])
            throw InputError(subject, std::string("\"") + key + "\": positions must be non-decreasing, but point " +
                                          std::to_string(i) + " comes before point " + std::to_string(i - 1));
    }
    if (!(points.front()[0] < points.back()[0]))
        throw InputError(subject, std::string("\"") + key + "\": the first and last positions must differ");
    return points;
}

}  // namespace

std::vector<std::string_view> opacity_preset_names() {
    std::vector<std::string_view> names;
    for (const OpacityPreset& p : kOpacityPresets) names.emplace_back(p.name);
    return names;
}

std::vector<TfOpacityPoint> opacity_preset(std::string_view name) {
    std::string known;
    for (const OpacityPreset& p : kOpacityPresets) {
        if (name == p.name) return p.points();
        known += (known.empty() ? "" : ", ") + std::string(p.name);
    }
    throw InputError("--opacity", "unknown opacity preset '" + std::string(name) + "' (known: " + known + ")");
}

void TransferFunction::set_range(double range_lo, double range_hi) {
    if (!(range_hi > range_lo)) {
        const double half = std::max(std::abs(range_lo), 1.0) * 1e-6;
        range_hi = range_lo + half;
        range_lo -= half;
    }
    lo = range_lo;
    hi = range_hi;
    has_range = true;
}

double TransferFunction::normalized(double value) const { return (value - lo) / (hi - lo); }

Rgba<double> TransferFunction::evaluate(double value) const {
    const double x = normalized(value);
    return {interpolate(color, x, 0, color_component), interpolate(color, x, 1, color_component),
            interpolate(color, x, 2, color_component), interpolate(opacity, x, 0, opacity_component)};
}

void check_transfer_function(const TransferFunction& tf) {
    if (!tf.has_range) throw InputError("--tf", "the transfer function has no value range (set_range)");
    if (tf.color.empty() || tf.opacity.empty())
        throw InputError("--tf", "the transfer function needs colour and opacity points");
}

std::vector<std::string> builtin_transfer_function_names() {
    std::vector<std::string> names;
    for (const Builtin& b : kBuiltins) names.emplace_back(b.name);
    return names;
}

TransferFunction builtin_transfer_function(std::string_view name) {
    const Builtin* b = find_builtin(name);
    if (b == nullptr)
        throw InputError("--tf", "unknown transfer function '" + std::string(name) + "' (built-in: " + builtin_list() +
                                     "; or give a file path)");
    TransferFunction tf;
    for (std::size_t i = 0; i < b->count; ++i) tf.color.push_back(b->point(i));
    tf.opacity = default_ramp();
    return tf;
}

TransferFunction parse_transfer_function(std::string_view text, const std::string& subject) {
    Json root;
    try {
        root = Json::parse(text.begin(), text.end());
    } catch (const Json::parse_error& e) {
        throw InputError(subject, std::string("not valid JSON: ") + e.what());
    }
    if (is_paraview_colormap(root)) return parse_paraview_colormap(root, subject);
    if (!root.is_object())
        throw InputError(subject, "a transfer function file must hold a JSON object (cylacc's format) or a ParaView "
                                  "colour map export");
    static const std::set<std::string> kKeys = {"range", "space", "colormap", "color", "points", "opacity"};
    for (const auto& [key, value] : root.items())
        if (kKeys.count(key) == 0)
            throw InputError(subject, "unknown key \"" + key + "\" (known: range, space, colormap, color, points, opacity)");
    const int colour_sources = int(root.contains("colormap")) + int(root.contains("color")) + int(root.contains("points"));
    if (colour_sources != 1)
        throw InputError(subject, "give exactly one of \"colormap\", \"color\" and \"points\"");
    if (root.contains("points") && root.contains("opacity"))
        throw InputError(subject, "\"points\" already holds the opacity; drop \"opacity\" or use \"color\"");

    bool value_space = false;
    if (root.contains("space")) {
        const Json& s = root["space"];
        if (!s.is_string() || (s != "normalized" && s != "value"))
            throw InputError(subject, "\"space\" must be \"normalized\" or \"value\"");
        value_space = s == "value";
    }
    if (value_space && root.contains("colormap") && !root.contains("opacity") && !root.contains("range"))
        throw InputError(subject, "\"space\": \"value\" needs point lists to take the positions from");

    TransferFunction tf;
    if (root.contains("colormap")) {
        const Json& name = root["colormap"];
        if (!name.is_string()) throw InputError(subject, "\"colormap\" must be a string");
        const Builtin* b = find_builtin(name.get<std::string>());
        if (b == nullptr)
            throw InputError(subject, "unknown colormap \"" + name.get<std::string>() + "\" (built-in: " + builtin_list() + ")");
        tf = builtin_transfer_function(b->name);
        tf.opacity.clear();
    }
    std::vector<std::vector<double>> color_points, opacity_points;
    if (root.contains("color")) color_points = point_list(root, "color", 4, subject);
    if (root.contains("points")) color_points = point_list(root, "points", 5, subject);
    if (root.contains("opacity")) opacity_points = point_list(root, "opacity", 2, subject);
    if (root.contains("points")) {
        for (const auto& p : color_points) opacity_points.push_back({p[0], p[4]});
    }

    // Positions: in value space they are data values, normalised here against the range.
    double lo = 0, hi = 1;
    bool has_range = false;
    if (root.contains("range")) {
        const Json& r = root["range"];
        if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
            throw InputError(subject, "\"range\" must be [lo, hi]");
        lo = r[0].get<double>();
        hi = r[1].get<double>();
        if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
            throw InputError(subject, "\"range\" must be two finite numbers with lo < hi");
        has_range = true;
    } else if (value_space) {
        lo = std::min(color_points.empty() ? opacity_points.front()[0] : color_points.front()[0],
                      opacity_points.empty() ? color_points.front()[0] : opacity_points.front()[0]);
        hi = std::max(color_points.empty() ? opacity_points.back()[0] : color_points.back()[0],
                      opacity_points.empty() ? color_points.back()[0] : opacity_points.back()[0]);
        has_range = true;
    }
    const auto position = [&](double x, const char* key) {
        const double n = value_space ? (x - lo) / (hi - lo) : x;
        if (!value_space && (x < 0.0 || x > 1.0))
            throw InputError(subject, std::string("\"") + key +
                                          "\": normalized positions must be in [0, 1] (use \"space\": \"value\" for data values)");
        return n;
    };
    if (!color_points.empty()) {
        const char* key = root.contains("points") ? "points" : "color";
        for (const auto& p : color_points) tf.color.push_back({position(p[0], key), p[1], p[2], p[3]});
    }
    if (!opacity_points.empty()) {
        const char* key = root.contains("points") ? "points" : "opacity";
        for (const auto& p : opacity_points) tf.opacity.push_back({position(p[0], key), p[1]});
    } else {
        tf.opacity = default_ramp();
    }
    if (has_range) tf.set_range(lo, hi);
    return tf;
}

TransferFunction load_transfer_function(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string(), "cannot open the transfer function file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(path.string(), "reading the transfer function file failed");
    return parse_transfer_function(text.str(), path.string());
}

TransferFunction transfer_function_from_option(const std::string& text) {
    if (find_builtin(text) != nullptr) return builtin_transfer_function(text);
    std::error_code ec;
    if (!std::filesystem::exists(text, ec))
        throw InputError("--tf", "'" + text + "' is neither a built-in transfer function (" + builtin_list() +
                                     ") nor an existing file");
    return load_transfer_function(text);
}

TfTable sample_table(const TransferFunction& tf) {
    TfTable table;
    for (std::uint32_t i = 0; i < kTfTableSize; ++i) {
        const double x = static_cast<double>(i) / static_cast<double>(kTfTableSize - 1);
        const Rgba<double> c = tf.evaluate(tf.lo + x * (tf.hi - tf.lo));
        table.rgba[i] = {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), static_cast<float>(c.a)};
    }
    table.lo = static_cast<float>(tf.lo);
    table.inv_span = static_cast<float>(1.0 / (tf.hi - tf.lo));
    return table;
}

}  // namespace cylacc
