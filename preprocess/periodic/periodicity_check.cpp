#include "preprocess/periodic/periodicity_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/hex.h"
#include "format/geometry/periodic_fold.h"
#include "preprocess/mesh/face_neighbours.h"

namespace cylacc {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kDegrees = 180 / std::numbers::pi;

std::string number_text(double v, const char* format = "%.3g") {
    char text[64];
    std::snprintf(text, sizeof text, format, v);
    return text;
}

std::string point_text(Vec3d p) {
    return "(" + number_text(p.x, "%.9g") + ", " + number_text(p.y, "%.9g") + ", " + number_text(p.z, "%.9g") + ")";
}

// "1,600"
std::string count_text(std::size_t n) {
    std::string digits = std::to_string(n), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i != 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

Vec3d turn_local(Vec3d q, double c, double s) { return {c * q.x - s * q.y, s * q.x + c * q.y, q.z}; }

struct BoundaryFace {
    std::array<Vec3d, 4> corners;  // axis frame
    Vec3d centroid;
    Vec3d normal;  // outward (kHexFaces winds each face counter-clockwise seen from outside), by the diagonals
    double diameter = 0;
};

// The widest arc of the circle no cell covers: its width and middle. A cell covers the shortest
// arc holding its vertices' θ (vertices on the axis have none and are left out), so a whole wheel
// leaves no gap however coarse its angular spacing, and a sector leaves the arc it does not span.
struct EmptyArc {
    double width = 0, middle = 0;
    bool any_vertex = false;
};

EmptyArc widest_empty_arc(const std::vector<Vec3d>& local, const std::vector<Hex>& hexes, double r_max) {
    std::vector<double> theta(local.size(), -1);
    for (std::size_t v = 0; v < local.size(); ++v) {
        if (std::hypot(local[v].x, local[v].y) <= 1e-12 * r_max) continue;
        const double t = std::atan2(local[v].y, local[v].x);
        theta[v] = t < 0 ? t + kTwoPi : t;
    }
    std::vector<std::pair<double, double>> arcs;  // [start, end] with start ≤ end; a wrapping arc split in two
    for (const Hex& h : hexes) {
        std::vector<double> t;
        for (std::uint32_t v : h)
            if (theta[v] >= 0) t.push_back(theta[v]);
        if (t.empty()) continue;
        std::sort(t.begin(), t.end());
        // The cell's arc is the circle less its widest gap between consecutive vertex angles.
        std::size_t after_gap = 0;
        double gap = t.front() + kTwoPi - t.back();
        for (std::size_t i = 1; i < t.size(); ++i)
            if (t[i] - t[i - 1] > gap) {
                gap = t[i] - t[i - 1];
                after_gap = i;
            }
        const double start = t[after_gap], end = after_gap == 0 ? t.back() : t[after_gap - 1];
        if (start <= end) {
            arcs.emplace_back(start, end);
        } else {
            arcs.emplace_back(start, kTwoPi);
            arcs.emplace_back(0.0, end);
        }
    }
    EmptyArc arc;
    if (arcs.empty()) return arc;
    arc.any_vertex = true;
    std::sort(arcs.begin(), arcs.end());
    double covered_to = arcs.front().second, start = 0;
    for (std::size_t i = 1; i < arcs.size(); ++i) {
        if (arcs[i].first - covered_to > arc.width) {
            arc.width = arcs[i].first - covered_to;
            start = covered_to;
        }
        covered_to = std::max(covered_to, arcs[i].second);
    }
    const double wrap = arcs.front().first + kTwoPi - covered_to;
    if (wrap > arc.width) {
        arc.width = wrap;
        start = covered_to;
    }
    arc.middle = std::fmod(start + arc.width / 2, kTwoPi);
    return arc;
}

}  // namespace

std::string PeriodicityCheck::summary() const {
    return std::to_string(copies) + " copies of " + number_text(360.0 / copies, "%.6g") + "°: " +
           count_text(face_pairs) + " face pairs, worst mismatch " + number_text(worst_mismatch, "%.2e") +
           " m (tolerance " + number_text(tolerance, "%.2e") + " m), sector " + number_text(extent * kDegrees, "%.6g") +
           "°";
}

nlohmann::json PeriodicityCheck::to_json() const {
    return {{"copies", copies},
            {"sector_angle_deg", 360.0 / copies},
            {"extent_deg", extent * kDegrees},
            {"boundary_faces", boundary_faces},
            {"face_pairs", face_pairs},
            {"reach", reach},
            {"worst_mismatch_m", worst_mismatch},
            {"tolerance_m", tolerance},
            {"ok", ok()},
            {"problem", problem}};
}

PeriodicityCheck check_periodicity(const HexMesh& mesh, const AxisFrame& axis, std::uint32_t copies, double tolerance) {
    PeriodicityCheck out;
    out.copies = copies;
    const double alpha = kTwoPi / copies;
    const std::string period = "360°/" + std::to_string(copies) + " = " + number_text(alpha * kDegrees, "%.6g") + "°";

    std::vector<Vec3d> local(mesh.vertices.size());
    double r_max = 0;
    for (std::size_t i = 0; i < local.size(); ++i) {
        local[i] = axis.to_local(mesh.vertices[i]);
        r_max = std::max(r_max, std::hypot(local[i].x, local[i].y));
    }
    out.tolerance = tolerance > 0 ? tolerance : kDefaultPeriodicTolerance * r_max;
    const EmptyArc arc = widest_empty_arc(local, mesh.hexes, r_max);
    if (!arc.any_vertex) {
        out.problem = "every vertex lies on the axis: there is no sector to fold";
        return out;
    }
    out.extent = kTwoPi - arc.width;
    out.gap_middle = arc.middle;
    if (arc.width < 1e-3) {
        out.problem = "the mesh covers the whole circle (no empty arc): there is no sector to fold";
        return out;
    }
    // Vertices on a periodic boundary may be rounded by the tolerance in any direction.
    const double slack = r_max > 0 ? out.tolerance / r_max : 0;
    if (out.extent < alpha - slack - 1e-12) {
        out.problem = "the mesh spans " + number_text(out.extent * kDegrees, "%.6g") + "°, less than " + period +
                      ": " + std::to_string(copies) + " copies would leave gaps";
        return out;
    }
    out.reach = periodic_reach(out.extent, copies);
    if (out.reach > kPeriodicMaxReach) {
        out.problem = "the mesh spans " + number_text(out.extent * kDegrees, "%.6g") + "°, more than " +
                      std::to_string(2 * kPeriodicMaxReach + 1) + " periods of " + period +
                      ", farther than the fold reaches";
        return out;
    }

    // The boundary faces: faces no other cell shares by vertex indices.
    const CellMeshView topology{AxisFrame{}, {}, mesh.hexes, {}, {}};
    const std::vector<CellNeighbourRow> neighbours = compute_face_neighbours(topology);
    std::vector<BoundaryFace> faces;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        for (std::size_t f = 0; f < kHexFaceCount; ++f) {
            if (neighbours[c][f] != kNoCell) continue;
            BoundaryFace face;
            face.centroid = {0, 0, 0};
            for (std::size_t k = 0; k < 4; ++k) {
                face.corners[k] = local[mesh.hexes[c][static_cast<std::size_t>(kHexFaces[f][k])]];
                face.centroid += 0.25 * face.corners[k];
            }
            face.normal = cross(face.corners[2] - face.corners[0], face.corners[3] - face.corners[1]);
            for (std::size_t a = 0; a < 4; ++a)
                for (std::size_t b = a + 1; b < 4; ++b)
                    face.diameter = std::max(face.diameter, length(face.corners[a] - face.corners[b]));
            faces.push_back(face);
        }
    out.boundary_faces = faces.size();
    std::sort(faces.begin(), faces.end(),
              [](const BoundaryFace& a, const BoundaryFace& b) { return a.centroid.x < b.centroid.x; });
    double max_diameter = 0;
    for (const BoundaryFace& f : faces) max_diameter = std::max(max_diameter, f.diameter);

    const double c = std::cos(alpha), s = std::sin(alpha);
    for (const BoundaryFace& face : faces) {
        const Vec3d target = turn_local(face.centroid, c, s);
        const Vec3d normal = turn_local(face.normal, c, s);
        const double radius = 0.25 * face.diameter;
        // Centroids within `radius` of the target: those whose x lies in [x − radius, x + radius].
        const auto first = std::lower_bound(faces.begin(), faces.end(), target.x - radius,
                                            [](const BoundaryFace& f, double x) { return f.centroid.x < x; });
        const BoundaryFace* nearest = nullptr;
        double nearest_distance = radius;
        for (auto it = first; it != faces.end() && it->centroid.x <= target.x + radius; ++it) {
            // A periodic boundary's turned face meets the other boundary from outside: their
            // outward normals oppose (within 25°). A face of a surface of revolution (hub, shroud,
            // an end wall) turned lands on its own surface, normals alike, and is no pair; nor is
            // one that lands where two such surfaces meet at an angle.
            const double d = length(it->centroid - target);
            const bool opposed = dot(normal, it->normal) < -0.9 * length(normal) * length(it->normal);
            if (opposed && d <= nearest_distance && &*it != &face) {
                nearest_distance = d;
                nearest = &*it;
            }
        }
        if (nearest == nullptr) continue;
        ++out.face_pairs;
        for (const Vec3d& corner : face.corners) {
            const Vec3d turned = turn_local(corner, c, s);
            double d = std::numeric_limits<double>::infinity();
            for (const Vec3d& other : nearest->corners) d = std::min(d, length(other - turned));
            if (d > out.worst_mismatch) {
                out.worst_mismatch = d;
                out.worst_at = axis.to_world(corner);
            }
        }
    }
    if (out.face_pairs == 0) {
        out.problem = "no boundary face lands on another when turned by " + period +
                      " about the axis: the mesh (spanning " + number_text(out.extent * kDegrees, "%.6g") +
                      "°) is not one of " + std::to_string(copies) + " copies";
        return out;
    }
    if (out.worst_mismatch > out.tolerance) {
        out.problem = "the periodic boundaries do not match: turned by " + period + ", the vertex at " +
                      point_text(out.worst_at) + " lies " + number_text(out.worst_mismatch, "%.3g") +
                      " m from its counterpart, more than the tolerance of " + number_text(out.tolerance, "%.3g") +
                      " m (--periodic-tolerance)";
    }
    return out;
}

std::string RequestedPeriodicity::refusal() const {
    const std::string n = std::to_string(check.copies);
    return (declared_by_input ? "the input declares " + n +
                                    "-fold periodicity, which the mesh contradicts (--periodic none bakes it whole): "
                              : "--periodic " + n + ": ") +
           check.problem;
}

std::uint32_t requested_copies(const HexMesh& mesh, const AxisFrame& axis, std::uint32_t periodic) {
    const std::uint32_t copies = periodic == kPeriodicAuto ? declared_periodic_copies(mesh, axis) : periodic;
    return copies >= kPeriodicMinCopies ? copies : 0;
}

std::optional<RequestedPeriodicity> requested_periodicity(const HexMesh& mesh, const AxisFrame& axis,
                                                         std::uint32_t periodic, double tolerance) {
    const std::uint32_t copies = requested_copies(mesh, axis, periodic);
    if (copies == 0) return std::nullopt;
    return RequestedPeriodicity{check_periodicity(mesh, axis, copies, tolerance), periodic == kPeriodicAuto};
}

std::uint32_t declared_periodic_copies(const HexMesh& mesh, const AxisFrame& axis) {
    std::uint32_t found = 0;
    for (const DeclaredPeriodicity& d : mesh.periodicity) {
        // A zone periodic onto itself: the connection between two zones of one file may be an
        // interface inside the sector rather than the sector's periodic boundary.
        if (d.zone != d.donor) continue;
        const Vec3d angle{d.rotation_angle[0], d.rotation_angle[1], d.rotation_angle[2]};
        const double turn = length(angle);
        if (!(turn > 0) || length(Vec3d{d.translation[0], d.translation[1], d.translation[2]}) != 0) continue;
        if (std::abs(std::abs(dot(angle, axis.e3)) - turn) > 1e-9 * turn) continue;  // not about e3
        const Vec3d centre = axis.to_local({d.rotation_centre[0], d.rotation_centre[1], d.rotation_centre[2]});
        if (std::hypot(centre.x, centre.y) > 1e-9 * (1 + length(axis.origin))) continue;  // not on the axis
        const double n = kTwoPi / turn;
        const double rounded = std::round(n);
        if (rounded < kPeriodicMinCopies || rounded > kPeriodicMaxCopies || std::abs(n - rounded) > 1e-6 * rounded) continue;
        if (found != 0 && found != std::uint32_t(rounded)) return 0;  // contradictory declarations: none
        found = static_cast<std::uint32_t>(rounded);
    }
    return found;
}

}  // namespace cylacc
