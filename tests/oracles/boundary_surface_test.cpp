// Pins preprocess/oracles/boundary_surface.* and boundary_surface_mesh.*: counts from first
// principles on hand-built meshes, topology (Euler characteristic) of the pump parts from their
// documented shapes, volume by the divergence theorem against the cells, and the .ply/.obj
// round trip through OpenMesh's own reader.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "format/common/error.h"
#include "format/geometry/hex.h"
#include "oracle_test_meshes.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/boundary_surface_mesh.h"

using namespace cylacc;
using namespace cylacc::oracle_test;

namespace {

Vec3d dbl(Vec3f p) { return {p.x, p.y, p.z}; }

// Six times the signed volume enclosed by triangles, by the divergence theorem.
double six_volume(const std::vector<Vec3d>& pos, const std::vector<std::array<std::uint32_t, 3>>& tris) {
    double v = 0;
    for (const auto& t : tris) v += dot(pos[t[0]], cross(pos[t[1]], pos[t[2]]));
    return v;
}

// Each cell's own closed surface, its faces split by the same lowest-vertex-id rule: summed
// over cells, the interior faces cancel exactly, leaving the boundary's volume.
double cells_six_volume(const CellMesh& mesh) {
    double v = 0;
    for (const Hex& h : mesh.hexes)
        for (const auto& f : kHexFaces) {
            std::array<std::uint32_t, 4> c;
            for (std::size_t k = 0; k < 4; ++k) c[k] = h[static_cast<std::size_t>(f[k])];
            std::size_t m = 0;
            for (std::size_t k = 1; k < 4; ++k)
                if (c[k] < c[m]) m = k;
            const Vec3d a = dbl(mesh.positions[c[m]]), b = dbl(mesh.positions[c[(m + 1) % 4]]),
                        cc = dbl(mesh.positions[c[(m + 2) % 4]]), d = dbl(mesh.positions[c[(m + 3) % 4]]);
            v += dot(a, cross(b, cc)) + dot(a, cross(cc, d));
        }
    return v;
}

double surface_six_volume(const BoundarySurface& s) {
    std::vector<Vec3d> pos;
    for (const Vec3f& p : s.positions) pos.push_back(dbl(p));
    return six_volume(pos, s.triangles());
}

std::filesystem::path temp_path(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("cylacc-oracles-" + std::to_string(::getpid()) + "-" + name);
}

}  // namespace

TEST_CASE("boundary of a structured block has 2(kl+lm+km) quads and is a closed manifold sphere") {
    for (auto [k, l, m] : {std::array<int, 3>{1, 1, 1}, {3, 4, 5}, {6, 2, 1}}) {
        const CellMesh mesh = structured_block(k, l, m, {0, 0, 0}, {double(k), double(l), double(m)});
        const BoundarySurface s = extract_boundary_surface(mesh.view());
        INFO(k << "x" << l << "x" << m);
        CHECK(s.stats.boundary_quads == std::size_t(2 * (k * l + l * m + k * m)));
        CHECK(s.stats.interior_faces == std::size_t((k - 1) * l * m + k * (l - 1) * m + k * l * (m - 1)));
        CHECK(s.stats.surface_vertices ==
              std::size_t((k + 1) * (l + 1) * (m + 1) - (k - 1) * (l - 1) * (m - 1)));
        CHECK(s.stats.closed());
        CHECK(s.stats.manifold());
        CHECK(s.stats.components == 1);
        CHECK(s.stats.euler_characteristic == 2);
        CHECK(s.stats.misoriented_interior_faces == 0);
        // Outward orientation: the enclosed volume is positive and equals the block's.
        CHECK(surface_six_volume(s) / 6 == Approx(double(k * l * m)).epsilon(1e-12));
        CHECK(s.triangles().size() == 2 * s.quads.size());
    }
}

TEST_CASE("boundary of a jittered block encloses exactly the cells' triangulated volume") {
    const CellMesh mesh = cube_grid();
    const BoundarySurface s = extract_boundary_surface(mesh.view());
    CHECK(s.stats.manifold());
    const double cells = cells_six_volume(mesh);
    CHECK(cells > 0);
    CHECK(surface_six_volume(s) == Approx(cells).epsilon(1e-12));
}

TEST_CASE("boundary of a pipe around the axis is a torus, of a sector across the seam a sphere") {
    const CellMesh pipe = pipe_around_axis();  // 3 × 24 × 4 cells
    const BoundarySurface sp = extract_boundary_surface(pipe.view());
    CHECK(sp.stats.boundary_quads == std::size_t(2 * 24 * 4 + 2 * 3 * 24));
    CHECK(sp.stats.manifold());
    CHECK(sp.stats.euler_characteristic == 0);
    CHECK(surface_six_volume(sp) == Approx(cells_six_volume(pipe)).epsilon(1e-12));

    const CellMesh sector = annulus_across_seam();  // 3 × 7 × 2 cells
    const BoundarySurface ss = extract_boundary_surface(sector.view());
    CHECK(ss.stats.boundary_quads == std::size_t(2 * (3 * 7 + 7 * 2 + 3 * 2)));
    CHECK(ss.stats.manifold());
    CHECK(ss.stats.euler_characteristic == 2);
}

TEST_CASE("boundary problems are counted: shared edge, shared vertex, overused face") {
    // Two unit cubes meeting along one edge: that edge has four boundary quads.
    CellMesh edge;
    edge.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                      {2, 1, 0}, {2, 2, 0}, {1, 2, 0}, {2, 1, 1}, {2, 2, 1}, {1, 2, 1}};
    edge.hexes = {{0, 1, 2, 3, 4, 5, 6, 7}, {2, 8, 9, 10, 6, 11, 12, 13}};
    const BoundarySurface se = extract_boundary_surface(edge.view());
    CHECK(se.stats.boundary_quads == 12);
    CHECK(se.stats.nonmanifold_edges == 1);
    CHECK(se.stats.open_edges == 0);
    CHECK_FALSE(se.stats.closed());

    // Two unit cubes meeting at one vertex: two fans there.
    CellMesh vertex;
    vertex.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                        {2, 1, 1}, {2, 2, 1}, {1, 2, 1}, {1, 1, 2}, {2, 1, 2}, {2, 2, 2}, {1, 2, 2}};
    vertex.hexes = {{0, 1, 2, 3, 4, 5, 6, 7}, {6, 8, 9, 10, 11, 12, 13, 14}};
    const BoundarySurface sv = extract_boundary_surface(vertex.view());
    CHECK(sv.stats.nonmanifold_vertices == 1);
    CHECK(sv.stats.nonmanifold_edges == 0);
    CHECK(sv.stats.closed());
    CHECK_FALSE(sv.stats.manifold());
    CHECK(sv.stats.components == 2);

    // A cell B next to A, and a copy of B: the A–B face has three users, B's and its copy's other
    // faces pair up, and what is left is A's five other faces, an open box with a square hole.
    CellMesh twice = structured_block(2, 1, 1, {0, 0, 0}, {2, 1, 1});
    twice.hexes.push_back(twice.hexes[1]);
    const BoundarySurface st = extract_boundary_surface(twice.view());
    CHECK(st.stats.overused_faces == 1);
    CHECK(st.stats.boundary_quads == 5);
    CHECK(st.stats.open_edges == 4);

    // An inverted cell (mirrored corner order) shows as misoriented faces.
    CellMesh flipped = structured_block(2, 1, 1, {0, 0, 0}, {2, 1, 1});
    Hex& h = flipped.hexes[1];
    h = {h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]};
    const BoundarySurface sf = extract_boundary_surface(flipped.view());
    CHECK(sf.stats.misoriented_interior_faces == 1);
    CHECK(sf.stats.misoriented_edges > 0);
}

TEST_CASE("quad split is the diagonal through the lowest mesh vertex id") {
    const CellMesh mesh = structured_block(2, 2, 2, {0, 0, 0}, {1, 1, 1}, 0.1, 3);
    const BoundarySurface s = extract_boundary_surface(mesh.view());
    std::vector<std::uint32_t> from;
    const auto tris = s.triangles(&from);
    REQUIRE(tris.size() == 2 * s.quads.size());
    for (std::size_t t = 0; t < tris.size(); ++t) {
        const BoundaryQuad& q = s.quads[from[t]];
        std::uint32_t lowest = q.corners[0];
        for (std::uint32_t c : q.corners)
            if (s.mesh_vertex[c] < s.mesh_vertex[lowest]) lowest = c;
        // Both triangles of a quad contain its lowest corner and the corner opposite it.
        CHECK(std::find(tris[t].begin(), tris[t].end(), lowest) != tris[t].end());
    }
    // Raw arrays mirror the structured ones.
    CHECK(s.position_array().size() == 3 * s.positions.size());
    CHECK(s.triangle_index_array().size() == 3 * tris.size());
}

TEST_CASE("boundary of each small pump part is closed, with the genus its blades give") {
    // Documented shapes (synthetic_pump.h): the inlet is a bent pipe, a solid cylinder (a sphere's
    // topology, χ = 2); the rotor and diffuser are full rings (solid tori) pierced hub to shroud
    // by 7 blades and 12 vanes: genus 1 + 7 and 1 + 12, χ = 2 − 2g.
    const std::map<PumpPart, long long> chi = {{PumpPart::inlet, 2}, {PumpPart::rotor, 2 - 2 * 8},
                                              {PumpPart::diffuser, 2 - 2 * 13}};
    for (const PumpCase& pc : kPumpCases) {
        const CellMesh& mesh = pump_mesh(pc.part, pc.scale);
        const BoundarySurface s = extract_boundary_surface(mesh.view());
        const BoundarySurfaceStats& st = s.stats;
        INFO(pump_part_name(pc.part));
        std::cout << "boundary " << pump_part_name(pc.part) << " scale " << pc.scale << ": " << mesh.hexes.size()
                  << " cells, " << st.boundary_quads << " quads, " << st.surface_vertices << " vertices, "
                  << st.surface_edges << " edges, open " << st.open_edges << ", non-manifold edges "
                  << st.nonmanifold_edges << ", vertices " << st.nonmanifold_vertices << ", misoriented "
                  << st.misoriented_edges << ", components " << st.components << ", chi "
                  << st.euler_characteristic << '\n';
        CHECK(st.boundary_quads > 0);
        CHECK(st.closed());
        CHECK(st.manifold());
        CHECK(st.overused_faces == 0);
        CHECK(st.misoriented_interior_faces == 0);
        CHECK(st.components == 1);
        CHECK(st.euler_characteristic == chi.at(pc.part));
        CHECK(surface_six_volume(s) > 0);
        CHECK(surface_six_volume(s) == Approx(cells_six_volume(mesh)).epsilon(1e-9));
    }
}

TEST_CASE("exported .ply and .obj of a pump part read back with OpenMesh with the same counts") {
    const CellMesh& mesh = pump_mesh(PumpPart::rotor, 0.001);
    const BoundarySurface s = extract_boundary_surface(mesh.view());
    struct Case {
        const char* name;
        SurfaceWriteConfig config;
    };
    for (const Case& c : {Case{"quads.ply", {SurfaceFaces::quads, true}}, Case{"tris.ply", {SurfaceFaces::triangles, true}},
                          Case{"quads-text.ply", {SurfaceFaces::quads, false}}, Case{"quads.obj", {SurfaceFaces::quads, false}}}) {
        INFO(c.name);
        const std::filesystem::path path = temp_path(c.name);
        write_boundary_surface(s, path, c.config);
        SurfacePolyMesh back;
        OpenMesh::IO::Options options;
        REQUIRE(OpenMesh::IO::read_mesh(back, path.string(), options));
        const std::size_t faces = c.config.faces == SurfaceFaces::quads ? s.quads.size() : s.triangles().size();
        CHECK(back.n_vertices() == s.positions.size());
        CHECK(back.n_faces() == faces);
        // A triangle mesh has each quad's diagonal as an extra edge.
        const std::size_t edges = s.stats.surface_edges + (c.config.faces == SurfaceFaces::quads ? 0 : s.quads.size());
        CHECK(back.n_edges() == edges);
        std::size_t moved = 0;
        for (std::size_t v = 0; v < std::min<std::size_t>(back.n_vertices(), s.positions.size()); ++v) {
            const auto p = back.point(OpenMesh::VertexHandle(static_cast<int>(v)));
            moved += (p[0] != s.positions[v].x || p[1] != s.positions[v].y || p[2] != s.positions[v].z) ? 1 : 0;
        }
        CHECK(moved == 0);  // binary PLY keeps float32 exactly, 9 digits of text round-trip it
        for (auto f : back.faces()) {
            if (c.config.faces == SurfaceFaces::quads) CHECK(back.valence(f) == 4);
        }
        std::filesystem::remove(path);
        // Nothing but the target was left beside it.
        for (const auto& e : std::filesystem::directory_iterator(path.parent_path()))
            CHECK(e.path().filename().string().find(path.filename().string() + ".tmp") == std::string::npos);
    }
    CHECK_THROWS_AS(write_boundary_surface(s, temp_path("surface.stl")), InputError);
}
