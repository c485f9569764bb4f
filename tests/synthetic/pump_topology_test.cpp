// The synthetic pump parts are conforming, valid hexahedral meshes: faces shared by vertex
// index, no duplicate vertices, a closed boundary (no hanging nodes), positive cells.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>

#include "tests/synthetic/mesh_checks.h"
#include "tests/synthetic/pump_meshes.h"

namespace cylacc {
namespace {

constexpr double kScale = 0.01;

TEST_CASE("pump part faces are shared by at most two cells") {
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        const auto faces = test::sorted_faces(mesh);
        std::map<std::size_t, std::size_t> multiplicity;  // cells per face -> faces
        std::size_t degenerate = 0;
        for (std::size_t i = 0; i < faces.size();) {
            std::size_t j = i;
            while (j < faces.size() && faces[j].key == faces[i].key) ++j;
            ++multiplicity[j - i];
            const auto& k = faces[i].key;
            if (k[0] == k[1] || k[1] == k[2] || k[2] == k[3]) ++degenerate;
            i = j;
        }
        CHECK(degenerate == 0);
        CHECK(multiplicity.size() == 2);
        CHECK(multiplicity[1] > 0);
        CHECK(multiplicity[2] > multiplicity[1]);  // mostly interior faces
    }
}

TEST_CASE("pump part boundary is closed, so no face has a hanging node") {
    // A hanging node leaves a boundary-face edge that only one boundary face uses; a closed
    // boundary surface has every boundary edge in exactly two boundary faces.
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        const auto boundary = test::boundary_faces(test::sorted_faces(mesh));
        std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
        for (const auto& [cell, face] : boundary)
            for (int i = 0; i < 4; ++i) {
                std::uint32_t a = mesh.hexes[cell][static_cast<std::size_t>(test::kFaces[face][i])];
                std::uint32_t b = mesh.hexes[cell][static_cast<std::size_t>(test::kFaces[face][(i + 1) % 4])];
                edges.emplace_back(std::min(a, b), std::max(a, b));
            }
        std::sort(edges.begin(), edges.end());
        std::size_t bad = 0;
        for (std::size_t i = 0; i < edges.size();) {
            std::size_t j = i;
            while (j < edges.size() && edges[j] == edges[i]) ++j;
            if (j - i != 2) ++bad;
            i = j;
        }
        CHECK(bad == 0);
    }
}

TEST_CASE("pump part vertices are distinct and all used") {
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        std::vector<std::size_t> order(mesh.vertices.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mesh.vertices[a].x < mesh.vertices[b].x; });
        constexpr double kTooClose = 1e-9;  // metres; the thinnest cells here are ~1e-5
        std::size_t close_pairs = 0;
        for (std::size_t i = 0; i < order.size(); ++i)
            for (std::size_t j = i + 1; j < order.size() && mesh.vertices[order[j]].x - mesh.vertices[order[i]].x < kTooClose; ++j)
                if (length(mesh.vertices[order[j]] - mesh.vertices[order[i]]) < kTooClose) ++close_pairs;
        CHECK(close_pairs == 0);

        std::vector<char> used(mesh.vertices.size(), 0);
        for (const Hex& h : mesh.hexes)
            for (std::uint32_t v : h) used[v] = 1;
        CHECK(std::count(used.begin(), used.end(), 0) == 0);
    }
}

TEST_CASE("pump part cells have positive Jacobians at corners and centre") {
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, kScale);
        std::size_t bad = 0;
        for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
            if (!(test::min_jacobian(test::corners(mesh, c)) > 0)) ++bad;
        CHECK(bad == 0);
    }
}

TEST_CASE("pump part cells stay valid at the smallest and a larger scale") {
    for (PumpPart part : test::kEveryPart)
        for (double scale : {0.001, 0.05}) {
            INFO(pump_part_name(part) << " at scale " << scale);
            const HexMesh& mesh = test::pump_mesh(part, scale);
            std::size_t bad = 0;
            for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
                if (!(test::min_jacobian(test::corners(mesh, c)) > 0)) ++bad;
            CHECK(bad == 0);
        }
}

TEST_CASE("pump part generation is deterministic whatever the thread count") {
    for (PumpPart part : test::kEveryPart) {
        INFO(pump_part_name(part));
        const HexMesh a = make_pump_part(part, {.scale = kScale, .threads = 1});
        const HexMesh b = make_pump_part(part, {.scale = kScale, .threads = 2});
        const HexMesh c = make_pump_part(part, {.scale = kScale, .threads = 3});
        REQUIRE(a.vertices.size() == b.vertices.size());
        REQUIRE(a.vertices.size() == c.vertices.size());
        const std::size_t bytes = a.vertices.size() * sizeof(Vec3d);
        CHECK(std::memcmp(a.vertices.data(), b.vertices.data(), bytes) == 0);
        CHECK(std::memcmp(a.vertices.data(), c.vertices.data(), bytes) == 0);
        CHECK(a.hexes == b.hexes);
        CHECK(a.hexes == c.hexes);
        REQUIRE(a.fields.size() == b.fields.size());
        for (std::size_t f = 0; f < a.fields.size(); ++f) {
            const auto fa = a.fields[f].frame(7, a.vertices.size());
            const auto fb = b.fields[f].frame(7, b.vertices.size());
            CHECK(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(float)) == 0);
        }
    }
}

}  // namespace
}  // namespace cylacc
