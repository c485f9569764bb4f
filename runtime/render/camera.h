#pragma once
// The perspective pinhole camera and its per-pixel rays. Everything is in the archive's axis
// frame (format/geometry/axis_frame.h): the part's AABB, the camera and the sample positions share it, so
// "azimuth" turns about the axis e3 (local z, 0° looking from +e1 towards the target, 90° from
// +e2) and "elevation" is measured from the e1-e2 plane (+90° looks down the axis from +e3).
//
// The camera itself is double. A frame's rays come from a RayGenerator<T>: the few constants a
// shader receives (eye, forward, and the right and up vectors scaled to the image-plane extent),
// rounded once to T. generate_ray() is then the same arithmetic in double and in float and the
// GLSL port repeats it term by term; the Vulkan spec allows division and sqrt a few ulp, so the
// float path matches the shader closely, not bit for bit.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/vec3.h"

namespace cylacc {

inline constexpr double kDefaultVerticalFovDeg = 30.0;
inline constexpr double kDefaultAzimuthDeg = 30.0;
inline constexpr double kDefaultElevationDeg = 25.0;

struct Camera {
    Vec3d eye{0, 0, 0};
    Vec3d forward{0, 0, -1};  // unit, towards the scene
    Vec3d right{1, 0, 0};     // unit, image +x
    Vec3d up{0, 1, 0};        // unit, image −row (row 0 is the top of the image)
    double vertical_fov_deg = kDefaultVerticalFovDeg;
};

// Looks from `eye` at `target`. When `up_hint` is (nearly) parallel to the view direction (a view
// along the axis with the default up e3), the axis-frame basis vector least aligned with the view
// is used instead, so the basis is always orthonormal. Throws InputError("--camera", ...) when
// eye == target, a vector is not finite, or the field of view is not in (0°, 180°).
Camera camera_look_at(Vec3d eye, Vec3d target, Vec3d up_hint = {0, 0, 1},
                      double vertical_fov_deg = kDefaultVerticalFovDeg);

// Orbits `target` at `distance`: eye = target + distance·(cos el·cos az, cos el·sin az, sin el).
// Up is the direction of increasing elevation, which is never parallel to the view, so ±90° (views
// along the axis) are as well defined as any other. Throws InputError("--camera", ...) on a
// non-positive distance, an elevation outside [−90°, 90°] or a non-finite value.
Camera camera_orbit(Vec3d target, double azimuth_deg, double elevation_deg, double distance,
                    double vertical_fov_deg = kDefaultVerticalFovDeg);

// The distance at which the bounding sphere of `bounds` just fills the narrower of the two fields
// of view (aspect = width / height).
double framing_distance(const AabbD& bounds, double vertical_fov_deg, double aspect);

// Azimuth 30°, elevation 25°, looking at the box centre from framing_distance().
Camera default_camera_for(const AabbD& bounds, double aspect = 1.0,
                          double vertical_fov_deg = kDefaultVerticalFovDeg);

// The fraction of the image's narrower-filled side a fitted part spans: a small margin each side.
inline constexpr double kFramingFill = 0.94;

// Moves `oriented` (its direction, up and field of view are kept) so that the perspective
// image of `points` is centred and spans `fill` of the image's width or height, whichever
// binds first (aspect = width / height), with no point outside [−fill, fill] on either axis and
// every point in front of the eye. A flat part seen edge-on fills its long side. With
// `keep_centre`, the eye stays on the line through `centre` along the view direction and only
// the distance is fitted. Empty `points`: `oriented` unchanged.
Camera fit_camera_to_points(const Camera& oriented, std::span<const Vec3f> points, double aspect,
                            double fill = kFramingFill, std::optional<Vec3d> keep_centre = std::nullopt);

// The --camera option, parsed but not yet resolved against a part: either
//   eye=x,y,z[:target=x,y,z][:up=x,y,z][:fov=deg]
// or
//   azimuth=deg:elevation=deg[:distance=d][:target=x,y,z][:fov=deg]
// (a missing target is the box centre, a missing distance the framing distance, a missing
// azimuth or elevation the default view's).
struct CameraSpec {
    std::optional<Vec3d> eye, target, up;
    std::optional<double> azimuth_deg, elevation_deg, distance, fov_deg;
};

// Throws InputError(option, ...) naming the offending key or value.
CameraSpec parse_camera_option(const std::string& text, const std::string& option = "--camera");

// The camera a spec describes for a part with axis-frame bounds `bounds`. An orbit without a
// distance (the default view included) is fitted to `points`, the part's vertices, when they are
// given (fit_camera_to_points, about the target when the spec names one), else set at the
// bounding sphere's framing distance; an eye=... spec is taken as it is.
Camera resolve_camera(const CameraSpec& spec, const AabbD& bounds, double aspect = 1.0,
                      std::span<const Vec3f> points = {});

template <class T>
struct Ray {
    Vec3<T> origin;
    Vec3<T> direction;  // unit length: t along the ray is distance from the eye
};

template <class T>
struct RayGenerator {
    Vec3<T> eye;
    Vec3<T> forward;
    Vec3<T> right_extent;  // right · tan(horizontal fov / 2)
    Vec3<T> up_extent;     // up · tan(vertical fov / 2)
    T inv_width = 0;
    T inv_height = 0;
};

// The constants are computed in double and rounded to T once.
template <class T>
RayGenerator<T> make_ray_generator(const Camera& camera, std::uint32_t width, std::uint32_t height) {
    const double tan_half_v = std::tan(camera.vertical_fov_deg * (std::numbers::pi / 360.0));
    const double tan_half_h = tan_half_v * static_cast<double>(width) / static_cast<double>(height);
    const auto cast = [](Vec3d v) { return Vec3<T>{static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)}; };
    RayGenerator<T> g;
    g.eye = cast(camera.eye);
    g.forward = cast(camera.forward);
    g.right_extent = cast(tan_half_h * camera.right);
    g.up_extent = cast(tan_half_v * camera.up);
    g.inv_width = static_cast<T>(1.0 / static_cast<double>(width));
    g.inv_height = static_cast<T>(1.0 / static_cast<double>(height));
    return g;
}

// The ray through the centre of pixel (px, py); py = 0 is the top row.
template <class T>
Ray<T> generate_ray(const RayGenerator<T>& g, std::uint32_t px, std::uint32_t py) {
    const T sx = T(2) * ((static_cast<T>(px) + T(0.5)) * g.inv_width) - T(1);
    const T sy = T(1) - T(2) * ((static_cast<T>(py) + T(0.5)) * g.inv_height);
    const Vec3<T> d = g.forward + sx * g.right_extent + sy * g.up_extent;
    const T inv_len = T(1) / std::sqrt(dot(d, d));
    return {g.eye, d * inv_len};
}

}  // namespace cylacc
