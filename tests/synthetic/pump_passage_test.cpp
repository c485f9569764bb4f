// The one-passage parts are exactly one period of their whole part: rotated by k·2π/B about z
// (k = 0 .. B − 1) they give the whole part's vertices and each of its cells once, their field
// values are the whole part's at the same nodes, and they declare that rotation. Everything is
// measured against the whole part as make_pump_part builds it, matching nodes by position.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>
#include <vector>

#include "format/common/error.h"
#include "tests/synthetic/mesh_checks.h"
#include "tests/synthetic/pump_meshes.h"

namespace cylacc {
namespace {

constexpr double kScale = 0.01;
constexpr double kSameNode = 1e-12;  // metres: a rotated node against the whole part's node

struct PassageCase {
    PumpPart passage, whole;
    int blades;
};
constexpr PassageCase kCases[] = {{PumpPart::rotor_passage, PumpPart::rotor, 7},
                                  {PumpPart::diffuser_passage, PumpPart::diffuser, 12}};

double pitch(const PassageCase& c) { return 2 * std::numbers::pi / c.blades; }

Vec3d rotated(Vec3d p, double angle) {
    const double cs = std::cos(angle), sn = std::sin(angle);
    return {cs * p.x - sn * p.y, sn * p.x + cs * p.y, p.z};
}

// Nodes bucketed on a 1e-7 m lattice; a query looks in the 27 buckets around its own, so a point
// within kSameNode of a node finds it whichever side of a bucket edge either lies.
class NodeFinder {
public:
    explicit NodeFinder(const std::vector<Vec3d>& nodes) : nodes_(nodes) {
        for (std::size_t i = 0; i < nodes.size(); ++i) buckets_[key(cell_of(nodes[i]))].push_back(static_cast<std::uint32_t>(i));
    }
    // Every node within `tolerance` of p.
    std::vector<std::uint32_t> near(Vec3d p, double tolerance) const {
        std::vector<std::uint32_t> found;
        const auto c = cell_of(p);
        for (long dx = -1; dx <= 1; ++dx)
            for (long dy = -1; dy <= 1; ++dy)
                for (long dz = -1; dz <= 1; ++dz) {
                    const auto it = buckets_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
                    if (it == buckets_.end()) continue;
                    for (std::uint32_t i : it->second)
                        if (length(nodes_[i] - p) <= tolerance) found.push_back(i);
                }
        return found;
    }

private:
    static constexpr double kBucket = 1e-7;
    static std::array<long, 3> cell_of(Vec3d p) {
        return {std::lround(std::floor(p.x / kBucket)), std::lround(std::floor(p.y / kBucket)),
                std::lround(std::floor(p.z / kBucket))};
    }
    static std::uint64_t key(const std::array<long, 3>& c) {
        const auto u = [](long v) { return static_cast<std::uint64_t>(v) & 0x1fffffu; };
        return u(c[0]) | u(c[1]) << 21 | u(c[2]) << 42;
    }
    const std::vector<Vec3d>& nodes_;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets_;
};

// image[k][v]: the whole part's node at the passage's vertex v rotated by k pitches, or none.
constexpr std::uint32_t kNone = UINT32_MAX;
std::vector<std::vector<std::uint32_t>> images(const HexMesh& passage, const HexMesh& whole, const PassageCase& c) {
    const NodeFinder finder(whole.vertices);
    std::vector<std::vector<std::uint32_t>> image(static_cast<std::size_t>(c.blades));
    for (int k = 0; k < c.blades; ++k) {
        auto& out = image[static_cast<std::size_t>(k)];
        out.reserve(passage.vertices.size());
        for (const Vec3d& p : passage.vertices) {
            const auto found = finder.near(rotated(p, k * pitch(c)), kSameNode);
            out.push_back(found.size() == 1 ? found.front() : kNone);
        }
    }
    return image;
}

TEST_CASE("a passage rotated by every pitch gives its whole part's vertices and each of its cells once") {
    for (const PassageCase& c : kCases) {
        INFO(pump_part_name(c.passage));
        const HexMesh& passage = test::pump_mesh(c.passage, kScale);
        const HexMesh& whole = test::pump_mesh(c.whole, kScale);
        REQUIRE(passage.hexes.size() * static_cast<std::size_t>(c.blades) == whole.hexes.size());
        const auto image = images(passage, whole, c);

        // Every rotated vertex is one node of the whole part, and every node is reached.
        std::vector<char> reached(whole.vertices.size(), 0);
        std::size_t unmatched = 0;
        for (const auto& per_rotation : image)
            for (std::uint32_t m : per_rotation) {
                if (m == kNone) ++unmatched;
                else reached[m] = 1;
            }
        CHECK(unmatched == 0);
        CHECK(std::count(reached.begin(), reached.end(), 0) == 0);
        // Only the cut columns are reached twice: B passages hold the whole's nodes plus one cut each.
        const std::size_t total = passage.vertices.size() * static_cast<std::size_t>(c.blades);
        CHECK(total > whole.vertices.size());
        CHECK((total - whole.vertices.size()) % static_cast<std::size_t>(c.blades) == 0);

        // Each rotated cell is a whole part's cell, corner for corner in VTK order, and each once.
        std::map<Hex, std::size_t> whole_cells;
        for (std::size_t i = 0; i < whole.hexes.size(); ++i) whole_cells.emplace(whole.hexes[i], i);
        REQUIRE(whole_cells.size() == whole.hexes.size());
        std::vector<int> hits(whole.hexes.size(), 0);
        std::size_t strays = 0;
        for (const auto& per_rotation : image)
            for (const Hex& h : passage.hexes) {
                Hex mapped{};
                for (std::size_t corner = 0; corner < 8; ++corner) mapped[corner] = per_rotation[h[corner]];
                const auto it = whole_cells.find(mapped);
                if (it == whole_cells.end()) ++strays;
                else ++hits[it->second];
            }
        CHECK(strays == 0);
        CHECK(std::count(hits.begin(), hits.end(), 1) == static_cast<std::ptrdiff_t>(hits.size()));
    }
}

TEST_CASE("a passage's vertices and field values are its whole part's, bit for bit") {
    for (const PassageCase& c : kCases) {
        INFO(pump_part_name(c.passage));
        const HexMesh& passage = test::pump_mesh(c.passage, kScale);
        const HexMesh& whole = test::pump_mesh(c.whole, kScale);
        const auto same = images(passage, whole, c).front();  // no rotation
        REQUIRE(std::count(same.begin(), same.end(), kNone) == 0);
        std::size_t moved = 0;
        for (std::size_t v = 0; v < same.size(); ++v)
            if (std::memcmp(&passage.vertices[v], &whole.vertices[same[v]], sizeof(Vec3d)) != 0) ++moved;
        CHECK(moved == 0);

        REQUIRE(passage.fields.size() == whole.fields.size());
        CHECK(passage.frame_times == whole.frame_times);
        for (const Field& f : passage.fields) {
            const Field* g = whole.find_field(f.name);
            REQUIRE(g != nullptr);
            CHECK(f.frame_count == g->frame_count);
            for (std::size_t frame : {std::size_t{0}, std::size_t{37}}) {
                INFO(f.name << " frame " << frame);
                const auto mine = f.frame(frame, passage.vertices.size());
                const auto theirs = g->frame(frame, whole.vertices.size());
                std::size_t different = 0;
                for (std::size_t v = 0; v < mine.size(); ++v)
                    if (std::memcmp(&mine[v], &theirs[same[v]], sizeof(float)) != 0) ++different;
                CHECK(different == 0);
            }
        }
    }
}

TEST_CASE("a rotor passage's fields are one period of the rotor's, a diffuser passage's are not periodic") {
    // The wakes turn with the 7 blades: a rotor node k pitches on carries the value of the
    // passage node it came from, to the float rounding of the stored θ. The diffuser has 12
    // vanes under those 7 wakes, so its fields differ from one vane passage to the next.
    for (const PassageCase& c : kCases) {
        INFO(pump_part_name(c.passage));
        const HexMesh& passage = test::pump_mesh(c.passage, kScale);
        const HexMesh& whole = test::pump_mesh(c.whole, kScale);
        const auto image = images(passage, whole, c);
        const auto mine = passage.find_field("pressure")->frame(5, passage.vertices.size());
        const auto theirs = whole.find_field("pressure")->frame(5, whole.vertices.size());
        double worst = 0;
        for (std::size_t k = 1; k < image.size(); ++k)
            for (std::size_t v = 0; v < mine.size(); ++v)
                worst = std::max(worst, std::abs(double(theirs[image[k][v]]) - double(mine[v])) / double(mine[v]));
        if (c.passage == PumpPart::rotor_passage) CHECK(worst < 1e-5);
        else CHECK(worst > 1e-3);
    }
}

TEST_CASE("a passage declares its rotation by one pitch about z, the whole parts none") {
    for (const PassageCase& c : kCases) {
        INFO(pump_part_name(c.passage));
        const HexMesh& passage = test::pump_mesh(c.passage, kScale);
        CHECK(passage.name == pump_part_name(c.passage));
        REQUIRE(passage.periodicity.size() == 1);
        const DeclaredPeriodicity& p = passage.periodicity.front();
        CHECK(p.zone == pump_part_name(c.passage));
        CHECK(p.connection == "passage");
        CHECK(p.donor == p.zone);
        CHECK(p.rotation_centre == std::array<double, 3>{0, 0, 0});
        CHECK(p.rotation_angle[0] == 0);
        CHECK(p.rotation_angle[1] == 0);
        CHECK(p.rotation_angle[2] == Approx(pitch(c)).epsilon(1e-15));
        CHECK(p.translation == std::array<double, 3>{0, 0, 0});
        CHECK(test::pump_mesh(c.whole, kScale).periodicity.empty());
    }
    CHECK(test::pump_mesh(PumpPart::inlet, kScale).periodicity.empty());
}

TEST_CASE("a passage's periodic boundaries are twisted surfaces carried onto each other by the pitch") {
    for (const PassageCase& c : kCases) {
        INFO(pump_part_name(c.passage));
        const HexMesh& passage = test::pump_mesh(c.passage, kScale);
        // The cut the rotation carries onto the passage's own other cut: vertices whose image
        // under one pitch is a vertex of the passage again.
        const NodeFinder finder(passage.vertices);
        std::vector<std::uint32_t> from, to;
        for (std::uint32_t v = 0; v < passage.vertices.size(); ++v) {
            const auto found = finder.near(rotated(passage.vertices[v], pitch(c)), kSameNode);
            if (found.empty()) continue;
            REQUIRE(found.size() == 1);
            from.push_back(v);
            to.push_back(found.front());
        }
        const HexMesh& whole = test::pump_mesh(c.whole, kScale);
        const std::size_t cut = (passage.vertices.size() * static_cast<std::size_t>(c.blades) - whole.vertices.size()) /
                                static_cast<std::size_t>(c.blades);
        CHECK(from.size() == cut);
        CHECK(std::set<std::uint32_t>(to.begin(), to.end()).size() == cut);

        // Both cuts lie on the boundary: every cut vertex is a corner of a boundary face.
        std::set<std::uint32_t> on_boundary;
        for (const auto& [cell, face] : test::boundary_faces(test::sorted_faces(passage)))
            for (int i = 0; i < 4; ++i) on_boundary.insert(passage.hexes[cell][static_cast<std::size_t>(test::kFaces[face][i])]);
        CHECK(std::all_of(from.begin(), from.end(), [&](std::uint32_t v) { return on_boundary.contains(v); }));
        CHECK(std::all_of(to.begin(), to.end(), [&](std::uint32_t v) { return on_boundary.contains(v); }));

        // θ along a cut, unwrapped about its first vertex: far from one value, since the cut
        // follows the camber line's wrap, the lean and the height-varying sweep.
        for (const auto* side : {&from, &to}) {
            const double theta0 = test::angle(passage.vertices[side->front()]);
            double lo = 0, hi = 0;
            for (std::uint32_t v : *side) {
                const double d = std::remainder(test::angle(passage.vertices[v]) - theta0, 2 * std::numbers::pi);
                lo = std::min(lo, d);
                hi = std::max(hi, d);
            }
            CHECK(hi - lo > 0.05);
        }
        // Also at one radius, across the height alone (the twist, not the wrap).
        // A node column keeps its radius from hub to shroud, so rounding to 10 nm groups it.
        double best_spread = 0;
        std::map<long long, std::pair<double, double>> by_radius;  // radius in 10 nm -> θ range
        for (std::uint32_t v : from) {
            const long long r = std::llround(test::radius(passage.vertices[v]) * 1e8);
            const double t = test::angle(passage.vertices[v]);
            auto& range = by_radius.try_emplace(r, t, t).first->second;
            range = {std::min(range.first, t), std::max(range.second, t)};
            best_spread = std::max(best_spread, range.second - range.first);
        }
        CHECK(by_radius.size() < from.size() / 3);
        CHECK(best_spread > 0.005);
    }
}

TEST_CASE("a passage holds exactly one blade: its boundary is a surface of genus 1") {
    // χ = V − E + F of the boundary surface: 2 for a ball, 0 for a solid torus. The whole rotor
    // (the bore and 7 blades through it) has genus 8; one pitch of it, cut mid-passage, is a
    // block with the one blade's hole through it from hub to shroud.
    for (PumpPart part : test::kPassageParts) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        const auto boundary = test::boundary_faces(test::sorted_faces(mesh));
        std::set<std::uint32_t> vertices;
        std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
        for (const auto& [cell, face] : boundary)
            for (int i = 0; i < 4; ++i) {
                const std::uint32_t a = mesh.hexes[cell][static_cast<std::size_t>(test::kFaces[face][i])];
                const std::uint32_t b = mesh.hexes[cell][static_cast<std::size_t>(test::kFaces[face][(i + 1) % 4])];
                vertices.insert(a);
                edges.emplace(std::min(a, b), std::max(a, b));
            }
        const long long chi = static_cast<long long>(vertices.size()) - static_cast<long long>(edges.size()) +
                              static_cast<long long>(boundary.size());
        CHECK(chi == 0);
    }
}

TEST_CASE("a passage has 1/B of its whole part's cells at every scale, and the same floors") {
    for (const PassageCase& c : kCases)
        for (double scale : {1e-6, 0.001, 0.01, 0.3, 1.0, 8.0}) {
            INFO(pump_part_name(c.passage) << " at scale " << scale);
            CHECK(pump_part_cell_count(c.passage, scale) * static_cast<std::size_t>(c.blades) ==
                  pump_part_cell_count(c.whole, scale));
            CHECK(pump_part_vertex_count(c.passage, scale) * static_cast<std::size_t>(c.blades) >
                  pump_part_vertex_count(c.whole, scale));
        }
    CHECK(pump_part_cell_count(PumpPart::rotor_passage, 1.0) == 2143232 / 7);
    CHECK(pump_part_cell_count(PumpPart::diffuser_passage, 1.0) == 3438720 / 12);
    for (const PassageCase& c : kCases) {
        CHECK(pump_whole_part(c.passage) == c.whole);
        CHECK(pump_whole_part(c.whole) == c.whole);
        const HexMesh& tiny = test::pump_mesh(c.passage, 0.001);
        CHECK_NOTHROW(check_mesh(tiny, "synthetic"));
        CHECK(tiny.input_cell_types.at(kVtkHexahedron) == tiny.hexes.size());
    }
    CHECK(pump_whole_part(PumpPart::inlet) == PumpPart::inlet);
    CHECK_THROWS_AS(make_pump_part(PumpPart::rotor_passage, {.scale = 0}), InputError);
}

}  // namespace
}  // namespace cylacc
