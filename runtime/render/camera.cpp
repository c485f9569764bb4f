#include "runtime/render/camera.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>
#include <vector>

#include "format/common/error.h"

namespace cylacc {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Below this |sin| between the view direction and the up hint the cross product is too short
// to normalise without amplifying rounding into a visibly tilted image.
constexpr double kParallelSine = 1e-6;

bool finite(Vec3d v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
Vec3d normalized(Vec3d v) { return (1.0 / length(v)) * v; }

void check_fov(double fov_deg) {
    if (!(fov_deg > 0.0 && fov_deg < 180.0))
        throw InputError("--camera", "the field of view must be in (0, 180) degrees, got " + std::to_string(fov_deg));
}

Vec3d least_aligned_axis(Vec3d f) {
    const double ax = std::abs(f.x), ay = std::abs(f.y), az = std::abs(f.z);
    return (ax <= ay && ax <= az) ? Vec3d{1, 0, 0} : (ay <= az ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1});
}

Vec3d box_centre(const AabbD& b) { return 0.5 * (b.lo + b.hi); }

double parse_number(std::string_view text, const std::string& option, std::string_view key) {
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
        throw InputError(option, "'" + std::string(key) + "' needs a finite number, got '" + std::string(text) + "'");
    return value;
}

Vec3d parse_vector(std::string_view text, const std::string& option, std::string_view key) {
    std::vector<std::string_view> parts;
    std::size_t pos = 0;
    while (true) {
        const std::size_t comma = text.find(',', pos);
        parts.push_back(text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
        if (comma == std::string_view::npos) break;
        pos = comma + 1;
    }
    if (parts.size() != 3)
        throw InputError(option, "'" + std::string(key) + "' needs three comma-separated numbers x,y,z, got '" +
                                     std::string(text) + "'");
    return {parse_number(parts[0], option, key), parse_number(parts[1], option, key),
            parse_number(parts[2], option, key)};
}

}  // namespace

Camera camera_look_at(Vec3d eye, Vec3d target, Vec3d up_hint, double vertical_fov_deg) {
    check_fov(vertical_fov_deg);
    if (!finite(eye) || !finite(target) || !finite(up_hint))
        throw InputError("--camera", "eye, target and up must be finite");
    const Vec3d view = target - eye;
    const double distance = length(view);
    if (!(distance > 0.0)) throw InputError("--camera", "the eye and the target must differ");
    const Vec3d f = (1.0 / distance) * view;
    const double up_len = length(up_hint);
    Vec3d r = cross(f, up_len > 0.0 ? (1.0 / up_len) * up_hint : Vec3d{0, 0, 0});
    if (!(length(r) > kParallelSine)) r = cross(f, least_aligned_axis(f));
    r = normalized(r);
    Camera c;
    c.eye = eye;
    c.forward = f;
    c.right = r;
    c.up = cross(r, f);
    c.vertical_fov_deg = vertical_fov_deg;
    return c;
}

Camera camera_orbit(Vec3d target, double azimuth_deg, double elevation_deg, double distance,
                    double vertical_fov_deg) {
    check_fov(vertical_fov_deg);
    if (!finite(target) || !std::isfinite(azimuth_deg))
        throw InputError("--camera", "the target and the azimuth must be finite");
    if (!(elevation_deg >= -90.0 && elevation_deg <= 90.0))
        throw InputError("--camera", "the elevation must be in [-90, 90] degrees, got " + std::to_string(elevation_deg));
    if (!(distance > 0.0) || !std::isfinite(distance))
        throw InputError("--camera", "the distance must be positive and finite, got " + std::to_string(distance));
    const double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
    const double ca = std::cos(az), sa = std::sin(az), ce = std::cos(el), se = std::sin(el);
    const Vec3d outward{ce * ca, ce * sa, se};
    Camera c;
    c.eye = target + distance * outward;
    c.forward = -1.0 * outward;
    c.up = Vec3d{-se * ca, -se * sa, ce};
    c.right = cross(c.forward, c.up);
    c.vertical_fov_deg = vertical_fov_deg;
    return c;
}

double framing_distance(const AabbD& bounds, double vertical_fov_deg, double aspect) {
    check_fov(vertical_fov_deg);
    const double radius = 0.5 * length(bounds.hi - bounds.lo);
    const double half_v = 0.5 * vertical_fov_deg * kDegToRad;
    const double half_h = std::atan(std::tan(half_v) * aspect);
    const double half = std::min(half_v, half_h);
    // A point-sized part still needs a camera that is not at the point.
    const double scale = std::max({1.0, std::abs(bounds.lo.x), std::abs(bounds.lo.y), std::abs(bounds.lo.z)});
    return std::max(radius, 1e-9 * scale) / std::sin(half);
}

Camera default_camera_for(const AabbD& bounds, double aspect, double vertical_fov_deg) {
    return camera_orbit(box_centre(bounds), kDefaultAzimuthDeg, kDefaultElevationDeg,
                        framing_distance(bounds, vertical_fov_deg, aspect), vertical_fov_deg);
}

CameraSpec parse_camera_option(const std::string& text, const std::string& option) {
    if (text.empty())
        throw InputError(option, "expected eye=x,y,z:target=x,y,z[:up=x,y,z] or azimuth=deg:elevation=deg[:distance=d]");
    CameraSpec spec;
    std::string_view rest = text;
    while (true) {
        const std::size_t colon = rest.find(':');
        const std::string_view item = rest.substr(0, colon);
        const std::size_t eq = item.find('=');
        if (eq == std::string_view::npos || eq == 0)
            throw InputError(option, "expected key=value, got '" + std::string(item) + "'");
        const std::string_view key = item.substr(0, eq), value = item.substr(eq + 1);
        const auto set_vec = [&](std::optional<Vec3d>& slot) {
            if (slot) throw InputError(option, "'" + std::string(key) + "' given twice");
            slot = parse_vector(value, option, key);
        };
        const auto set_num = [&](std::optional<double>& slot) {
            if (slot) throw InputError(option, "'" + std::string(key) + "' given twice");
            slot = parse_number(value, option, key);
        };
        if (key == "eye") set_vec(spec.eye);
        else if (key == "target") set_vec(spec.target);
        else if (key == "up") set_vec(spec.up);
        else if (key == "azimuth") set_num(spec.azimuth_deg);
        else if (key == "elevation") set_num(spec.elevation_deg);
        else if (key == "distance") set_num(spec.distance);
        else if (key == "fov") set_num(spec.fov_deg);
        else
            throw InputError(option, "unknown key '" + std::string(key) +
                                         "' (known: eye, target, up, azimuth, elevation, distance, fov)");
        if (colon == std::string_view::npos) break;
        rest = rest.substr(colon + 1);
    }
    const bool orbit = spec.azimuth_deg || spec.elevation_deg || spec.distance;
    if (spec.eye && orbit)
        throw InputError(option, "give either eye=... or azimuth/elevation/distance, not both");
    if (!spec.eye && !orbit)
        throw InputError(option, "needs eye=x,y,z or azimuth=deg:elevation=deg");
    if (spec.up && !spec.eye)
        throw InputError(option, "'up' applies to eye=... only (an orbit's up follows the elevation)");
    if (spec.elevation_deg && !(*spec.elevation_deg >= -90.0 && *spec.elevation_deg <= 90.0))
        throw InputError(option, "the elevation must be in [-90, 90] degrees");
    if (spec.distance && !(*spec.distance > 0.0)) throw InputError(option, "the distance must be positive");
    if (spec.fov_deg && !(*spec.fov_deg > 0.0 && *spec.fov_deg < 180.0))
        throw InputError(option, "the field of view must be in (0, 180) degrees");
    if (spec.eye && spec.target && *spec.eye == *spec.target)
        throw InputError(option, "the eye and the target must differ");
    return spec;
}

Camera resolve_camera(const CameraSpec& spec, const AabbD& bounds, double aspect, std::span<const Vec3f> points) {
    const double fov = spec.fov_deg.value_or(kDefaultVerticalFovDeg);
    const Vec3d target = spec.target.value_or(box_centre(bounds));
    if (spec.eye) return camera_look_at(*spec.eye, target, spec.up.value_or(Vec3d{0, 0, 1}), fov);
    const Camera orbit = camera_orbit(target, spec.azimuth_deg.value_or(kDefaultAzimuthDeg),
                                      spec.elevation_deg.value_or(kDefaultElevationDeg),
                                      spec.distance ? *spec.distance : framing_distance(bounds, fov, aspect), fov);
    if (spec.distance || points.empty()) return orbit;
    return fit_camera_to_points(orbit, points, aspect, kFramingFill, spec.target);
}

namespace {

// A point in the camera's basis: (along right, along up, along forward), relative to the origin.
struct ViewCoordinates {
    double a = 0, b = 0, z = 0;
};

// One side of the image's extent: its screen coordinate and the point that makes it.
struct ExtremePoint {
    double screen = 0;
    double lateral = 0;  // the point's coordinate along the image axis
    double depth = 1;    // its distance in front of the eye along the view direction
};

// Where the eye must sit along the view direction (its forward coordinate) for every point to
// lie within `fill` of the image with the eye at lateral coordinates (ea, eb), and the points
// that bound the image there.
struct DepthFit {
    double eye_z = 0;
    ExtremePoint x_lo, x_hi, y_lo, y_hi;
};

DepthFit fit_depth(std::span<const ViewCoordinates> view, double ea, double eb, double tan_h, double tan_v, double fill,
                   double clearance) {
    DepthFit fit;
    fit.eye_z = std::numeric_limits<double>::infinity();
    for (const ViewCoordinates& p : view) {
        const double need = std::max(std::abs(p.a - ea) / (fill * tan_h), std::abs(p.b - eb) / (fill * tan_v));
        fit.eye_z = std::min(fit.eye_z, p.z - std::max(need, clearance));
    }
    constexpr double kInf = std::numeric_limits<double>::infinity();
    fit.x_lo.screen = fit.y_lo.screen = kInf;
    fit.x_hi.screen = fit.y_hi.screen = -kInf;
    for (const ViewCoordinates& p : view) {
        const double depth = p.z - fit.eye_z;
        const double x = (p.a - ea) / (depth * tan_h), y = (p.b - eb) / (depth * tan_v);
        if (x < fit.x_lo.screen) fit.x_lo = {x, p.a, depth};
        if (x > fit.x_hi.screen) fit.x_hi = {x, p.a, depth};
        if (y < fit.y_lo.screen) fit.y_lo = {y, p.b, depth};
        if (y > fit.y_hi.screen) fit.y_hi = {y, p.b, depth};
    }
    return fit;
}

// The lateral eye coordinate that puts the two extreme points symmetrically about the image
// centre, their depths held: (lo − e)/d_lo = −(hi − e)/d_hi.
double centred(const ExtremePoint& lo, const ExtremePoint& hi) {
    return (lo.lateral / lo.depth + hi.lateral / hi.depth) / (1.0 / lo.depth + 1.0 / hi.depth);
}

}  // namespace

Camera fit_camera_to_points(const Camera& oriented, std::span<const Vec3f> points, double aspect, double fill,
                            std::optional<Vec3d> keep_centre) {
    if (points.empty()) return oriented;
    check_fov(oriented.vertical_fov_deg);
    const double tan_v = std::tan(0.5 * oriented.vertical_fov_deg * kDegToRad), tan_h = tan_v * aspect;
    std::vector<ViewCoordinates> view;
    view.reserve(points.size());
    double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
    for (const Vec3f& q : points) {
        const Vec3d p{q.x, q.y, q.z};
        view.push_back({dot(p, oriented.right), dot(p, oriented.up), dot(p, oriented.forward)});
        z_lo = std::min(z_lo, view.back().z), z_hi = std::max(z_hi, view.back().z);
    }
    // The eye stays a little in front of the nearest point, even for a part that is a point.
    const double clearance = std::max(1e-3 * (z_hi - z_lo), 1e-9 * std::max(1.0, std::abs(z_lo)));
    const Vec3d start = keep_centre ? *keep_centre : oriented.eye;
    double ea = dot(start, oriented.right), eb = dot(start, oriented.up);
    DepthFit fit = fit_depth(view, ea, eb, tan_h, tan_v, fill, clearance);
    // Centring on the extreme points moves the depth fit and may change which points are
    // extreme, so it is repeated; a few rounds settle it to well under a pixel, and each depth
    // fit keeps every point inside.
    for (int round = 0; round < 16 && !keep_centre; ++round) {
        ea = centred(fit.x_lo, fit.x_hi);
        eb = centred(fit.y_lo, fit.y_hi);
        fit = fit_depth(view, ea, eb, tan_h, tan_v, fill, clearance);
    }
    Camera c = oriented;
    c.eye = ea * oriented.right + eb * oriented.up + fit.eye_z * oriented.forward;
    return c;
}

}  // namespace cylacc
