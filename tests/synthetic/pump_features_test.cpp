// The features of the paper's pump that the acceleration structures must cope with: cells on
// and around the axis (inlet), cells across the seam θ = 0, tiny stretched boundary-layer
// cells beside large passage cells (rotor), a part far from the axis (diffuser), twisted faces.
#include <catch2/catch.hpp>

#include <algorithm>
#include <complex>

#include "preprocess/synthetic/pump_dimensions.h"
#include "tests/synthetic/mesh_checks.h"
#include "tests/synthetic/pump_meshes.h"

namespace cylacc {
namespace {

constexpr double kScale = 0.01;

// Signed distances of point (0, 0) from the four edges of a counter-clockwise quad in XY;
// all positive means the point is strictly inside.
double axis_margin(const std::array<Vec3d, 8>& p) {
    double margin = INFINITY;
    for (int i = 0; i < 4; ++i) {
        const Vec3d a = p[static_cast<std::size_t>(i)], b = p[static_cast<std::size_t>((i + 1) % 4)];
        const double ex = b.x - a.x, ey = b.y - a.y;
        margin = std::min(margin, (ex * (0 - a.y) - ey * (0 - a.x)) / std::hypot(ex, ey));
    }
    return margin;
}

TEST_CASE("inlet has cells containing the axis and cells touching it") {
    const HexMesh& mesh = test::pump_mesh(PumpPart::inlet, kScale);
    double best_margin = -INFINITY;
    std::size_t touching = 0;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const auto p = test::corners(mesh, c);
        best_margin = std::max(best_margin, std::min(axis_margin(p), axis_margin({p[4], p[5], p[6], p[7]})));
        if (std::any_of(p.begin(), p.end(), [](Vec3d q) { return test::radius(q) < 1e-12; })) ++touching;
    }
    CHECK(best_margin > 1e-4);  // metres: well inside, not on an edge
    CHECK(touching >= 4);
}

TEST_CASE("every pump part has a column of cells straddling the seam") {
    for (PumpPart part : test::kAllParts) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        std::size_t straddling = 0;
        for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
            const auto p = test::corners(mesh, c);
            const bool right = std::all_of(p.begin(), p.end(), [](Vec3d q) { return q.x > 0; });
            const auto [lo, hi] = std::minmax_element(p.begin(), p.end(), [](Vec3d a, Vec3d b) { return a.y < b.y; });
            if (right && lo->y < 0 && hi->y > 0) ++straddling;
        }
        CHECK(straddling >= 10);
    }
}

TEST_CASE("diffuser stays clear of the axis") {
    const HexMesh& mesh = test::pump_mesh(PumpPart::diffuser, kScale);
    double r_min = INFINITY, r_max = 0;
    for (const Vec3d& v : mesh.vertices) {
        r_min = std::min(r_min, test::radius(v));
        r_max = std::max(r_max, test::radius(v));
    }
    CHECK(r_min > 0.15);
    CHECK(r_max < 0.5);
    CHECK(r_max - r_min > 0.1);
}

// Boundary faces on a blade or vane: inside the bladed radii and not on hub or shroud. (A
// swept blade's normal leans toward the radial direction by the blade angle's complement.)
std::vector<std::pair<std::uint32_t, int>> blade_faces(const HexMesh& mesh, double r_lead, double r_trail) {
    std::vector<std::pair<std::uint32_t, int>> out;
    for (const auto& [cell, face] : test::boundary_faces(test::sorted_faces(mesh))) {
        const auto q = test::face_corners(mesh, cell, face);
        const Vec3d c = test::face_centre(q);
        const double r = test::radius(c);
        if (r < r_lead + 1e-3 || r > r_trail - 1e-3) continue;
        if (std::abs(test::face_normal(q).z) < 0.5) out.emplace_back(cell, face);
    }
    return out;
}

TEST_CASE("rotor cells beside the blades are far smaller and flatter than mid-passage cells") {
    const HexMesh& mesh = test::pump_mesh(PumpPart::rotor, kScale);
    const auto faces = blade_faces(mesh, pump::kBladeLeadRadius, pump::kBladeTrailRadius);
    REQUIRE(faces.size() > 100);
    constexpr int kBins = 6;
    const double width = (pump::kBladeTrailRadius - pump::kBladeLeadRadius) / kBins;
    const auto bin_of = [&](Vec3d p) {
        return static_cast<int>(std::floor((test::radius(p) - pump::kBladeLeadRadius) / width));
    };
    std::vector<std::vector<double>> wall(kBins);
    std::vector<double> largest(kBins, 0);
    for (const auto& [cell, face] : faces) {
        const auto p = test::corners(mesh, cell);
        const int b = bin_of(test::face_centre(test::face_corners(mesh, cell, face)));
        if (b >= 0 && b < kBins) wall[static_cast<std::size_t>(b)].push_back(test::volume(p));
    }
    double worst_aspect = 0;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) {
        const auto p = test::corners(mesh, c);
        worst_aspect = std::max(worst_aspect, test::aspect_ratio(p));
        Vec3d centre{};
        for (const Vec3d& q : p) centre += 0.125 * q;
        const int b = bin_of(centre);
        if (b >= 0 && b < kBins) largest[static_cast<std::size_t>(b)] = std::max(largest[static_cast<std::size_t>(b)], test::volume(p));
    }
    for (int b = 0; b < kBins; ++b) {
        auto& v = wall[static_cast<std::size_t>(b)];
        REQUIRE(!v.empty());
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        const double ratio = largest[static_cast<std::size_t>(b)] / v[v.size() / 2];
        INFO("radial bin " << b << ": largest cell / median blade-wall cell = " << ratio);
        CHECK(ratio >= 100);
    }
    CHECK(worst_aspect > 50);
}

// The blade phase at each radius: the B-fold circular mean of the blade faces' angles.
std::vector<double> blade_phase(const HexMesh& mesh, int blades, double r_lead, double r_trail, int bins) {
    const auto faces = blade_faces(mesh, r_lead, r_trail);
    std::vector<std::complex<double>> sum(static_cast<std::size_t>(bins));
    for (const auto& [cell, face] : faces) {
        const Vec3d c = test::face_centre(test::face_corners(mesh, cell, face));
        const int b = static_cast<int>((test::radius(c) - r_lead) / (r_trail - r_lead) * bins);
        if (b >= 0 && b < bins) sum[static_cast<std::size_t>(b)] += std::polar(1.0, blades * test::angle(c));
    }
    std::vector<double> phase;
    for (const auto& s : sum) phase.push_back(std::arg(s) / blades);
    // Unwrap: steps between neighbouring bins are far below half a pitch.
    const double pitch = 2 * std::numbers::pi / blades;
    for (std::size_t i = 1; i < phase.size(); ++i)
        while (phase[i] - phase[i - 1] > pitch / 2) phase[i] -= pitch;
    for (std::size_t i = 1; i < phase.size(); ++i)
        while (phase[i] - phase[i - 1] < -pitch / 2) phase[i] += pitch;
    return phase;
}

TEST_CASE("rotor blades are swept backward and diffuser vanes forward") {
    // The impeller turns in +θ (pump_rotor_angle grows; the fields test checks the wakes do);
    // backward-swept blades fall behind, θ decreasing with radius.
    const auto rotor = blade_phase(test::pump_mesh(PumpPart::rotor, kScale), pump::kRotorBlades,
                                   pump::kBladeLeadRadius, pump::kBladeTrailRadius, 24);
    for (std::size_t i = 1; i < rotor.size(); ++i) CHECK(rotor[i] < rotor[i - 1]);
    const double wrap = rotor.front() - rotor.back();
    INFO("blade wrap " << wrap << " rad");
    CHECK(wrap > 0.8);  // radians over the blade: a real spiral, not a radial blade
    CHECK(wrap < 3.0);
    CHECK(pump_rotor_angle(1, {}) > 0);

    const auto vanes = blade_phase(test::pump_mesh(PumpPart::diffuser, kScale), pump::kDiffuserVanes,
                                   pump::kVaneLeadRadius, pump::kVaneTrailRadius, 24);
    for (std::size_t i = 1; i < vanes.size(); ++i) CHECK(vanes[i] > vanes[i - 1]);
}

TEST_CASE("every pump part has twisted, non-planar faces") {
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        std::size_t twisted = 0;
        for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
            for (int f = 0; f < 6; ++f)
                if (test::non_planarity(test::face_corners(mesh, static_cast<std::uint32_t>(c), f)) > 1e-3) ++twisted;
        INFO(twisted << " of " << 6 * mesh.hexes.size() << " faces");
        CHECK(twisted > mesh.hexes.size() / 10);
    }
}

}  // namespace
}  // namespace cylacc
