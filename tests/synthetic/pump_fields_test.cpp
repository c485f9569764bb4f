// The pump's pressure and velocity fields: lazily computed frames that look like a pump's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>

#include "preprocess/synthetic/pump_dimensions.h"
#include "tests/synthetic/mesh_checks.h"
#include "tests/synthetic/pump_meshes.h"

namespace cylacc {
namespace {

constexpr double kScale = 0.01;

std::vector<float> frame_of(const HexMesh& mesh, const std::string& name, std::size_t k) {
    const Field* f = mesh.find_field(name);
    REQUIRE(f != nullptr);
    return f->frame(k, mesh.vertices.size());
}

TEST_CASE("pump parts carry pressure and velocity over 80 frames") {
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        REQUIRE(mesh.fields.size() == 2);
        for (const Field& f : mesh.fields) CHECK(f.frame_count == 80);
        CHECK(mesh.frame_times.size() == 80);
        CHECK(std::is_sorted(mesh.frame_times.begin(), mesh.frame_times.end()));
        for (const char* name : {"pressure", "velocity"}) {
            const auto values = frame_of(mesh, name, 79);
            CHECK(std::all_of(values.begin(), values.end(), [](float x) { return std::isfinite(x) && x >= 0; }));
        }
        CHECK_THROWS(mesh.fields.front().frame(80, mesh.vertices.size()));
    }
    const HexMesh bare = make_pump_part(PumpPart::inlet, {.scale = 0.001, .frame_count = 5, .fields = false});
    CHECK(bare.fields.empty());
    const HexMesh short_run = make_pump_part(PumpPart::inlet, {.scale = 0.001, .frame_count = 5});
    CHECK(short_run.fields.front().frame_count == 5);
}

TEST_CASE("pump pressure rises with radius in every part") {
    for (PumpPart part : test::kAllParts) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        const auto p = frame_of(mesh, "pressure", 0);
        double r_lo = INFINITY, r_hi = 0;
        for (const Vec3d& v : mesh.vertices) {
            r_lo = std::min(r_lo, test::radius(v));
            r_hi = std::max(r_hi, test::radius(v));
        }
        constexpr int kBins = 4;
        std::vector<double> sum(kBins, 0), count(kBins, 0);
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
            const int b = std::min(kBins - 1, static_cast<int>((test::radius(mesh.vertices[v]) - r_lo) / (r_hi - r_lo) * kBins));
            sum[static_cast<std::size_t>(b)] += p[v];
            count[static_cast<std::size_t>(b)] += 1;
        }
        for (int b = 1; b < kBins; ++b) {
            const auto i = static_cast<std::size_t>(b);
            CHECK(sum[i] / count[i] > sum[i - 1] / count[i - 1]);
        }
    }
}

// Mean pressure per θ bin over the vertices with r in [r0, r1], less its mean.
std::vector<double> angular_profile(const HexMesh& mesh, const std::vector<float>& p, double r0, double r1, int bins) {
    std::vector<double> sum(static_cast<std::size_t>(bins), 0), count(static_cast<std::size_t>(bins), 0);
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        const double r = test::radius(mesh.vertices[v]);
        if (r < r0 || r > r1) continue;
        const auto b = static_cast<std::size_t>(test::angle(mesh.vertices[v]) / (2 * std::numbers::pi) * bins) % sum.size();
        sum[b] += p[v];
        count[b] += 1;
    }
    double total = 0, n = 0;
    for (std::size_t b = 0; b < sum.size(); ++b)
        if (count[b] > 0) {
            sum[b] /= count[b];
            total += sum[b];
            n += 1;
        }
    for (std::size_t b = 0; b < sum.size(); ++b) sum[b] = count[b] > 0 ? sum[b] - total / n : 0;
    return sum;
}

// The shift s (in bins, |s| < limit) that best maps profile a onto b: b(θ + s) ≈ a(θ).
int best_shift(const std::vector<double>& a, const std::vector<double>& b, int limit) {
    const int n = static_cast<int>(a.size());
    int best = 0;
    double best_score = -INFINITY;
    for (int s = -limit; s <= limit; ++s) {
        double score = 0;
        for (int i = 0; i < n; ++i) score += a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(((i + s) % n + n) % n)];
        if (score > best_score) {
            best_score = score;
            best = s;
        }
    }
    return best;
}

TEST_CASE("pump blade wakes turn with the impeller from frame to frame") {
    struct Band {
        PumpPart part;
        double r0, r1;
    };
    for (const Band band : {Band{PumpPart::rotor, 0.150, 0.160}, Band{PumpPart::diffuser, 0.190, 0.200}}) {
        INFO(pump_part_name(band.part));
        const HexMesh& mesh = test::pump_mesh(band.part, 0.05);
        constexpr int kBins = 360;
        const auto p0 = frame_of(mesh, "pressure", 0);
        const auto p0_again = frame_of(mesh, "pressure", 0);
        CHECK(p0 == p0_again);
        const auto a = angular_profile(mesh, p0, band.r0, band.r1, kBins);
        for (std::size_t k : {2u, 4u}) {
            const auto pk = frame_of(mesh, "pressure", k);
            CHECK(pk != p0);
            const auto b = angular_profile(mesh, pk, band.r0, band.r1, kBins);
            // Half a blade pitch bounds the shift that can be told apart from the next blade.
            const int shift = best_shift(a, b, kBins / pump::kRotorBlades / 2);
            const double expected = pump_rotor_angle(k, {}) / (2 * std::numbers::pi) * kBins;
            INFO("frame " << k << ": wake moved " << shift << " bins, impeller " << expected);
            CHECK(shift > 0);  // with the rotation, +θ
            CHECK(std::abs(shift - expected) <= 2.0);
        }
    }
}

TEST_CASE("pump velocity peaks near the impeller tip and vanishes on the walls") {
    const HexMesh& rotor = test::pump_mesh(PumpPart::rotor, kScale);
    const auto u = frame_of(rotor, "velocity", 0);
    const auto fastest = static_cast<std::size_t>(std::max_element(u.begin(), u.end()) - u.begin());
    CHECK(test::radius(rotor.vertices[fastest]) > 0.8 * pump::kBladeTrailRadius);

    // Vertices on blade surfaces against the mean of all vertices.
    std::vector<char> on_blade(rotor.vertices.size(), 0);
    for (const auto& [cell, face] : test::boundary_faces(test::sorted_faces(rotor))) {
        const auto q = test::face_corners(rotor, cell, face);
        const Vec3d c = test::face_centre(q);
        const double r = test::radius(c);
        if (r < pump::kBladeLeadRadius + 1e-3 || r > pump::kBladeTrailRadius - 1e-3) continue;
        if (std::abs(test::face_normal(q).z) < 0.5)
            for (int i = 0; i < 4; ++i) on_blade[rotor.hexes[cell][static_cast<std::size_t>(test::kFaces[face][i])]] = 1;
    }
    double wall_sum = 0, wall_n = 0, all_sum = 0;
    for (std::size_t v = 0; v < u.size(); ++v) {
        all_sum += u[v];
        if (on_blade[v]) {
            wall_sum += u[v];
            wall_n += 1;
        }
    }
    REQUIRE(wall_n > 0);
    CHECK(wall_sum / wall_n < 0.1 * all_sum / static_cast<double>(u.size()));

    // Beyond the tip the diffuser slows the flow down.
    const HexMesh& diffuser = test::pump_mesh(PumpPart::diffuser, kScale);
    const auto ud = frame_of(diffuser, "velocity", 0);
    CHECK(*std::max_element(ud.begin(), ud.end()) < *std::max_element(u.begin(), u.end()));
}

}  // namespace
}  // namespace cylacc
