// Coherent location (format/geometry/hinted_walk.glsl through locate_hinted) and the neighbour table
// it walks (preprocess/mesh/face_neighbours.h), against independent answers: the face table
// against a pairwise comparison of every two cells' faces, the located cells against brute
// force over every cell, on the structure meshes, the corpus and the pump parts; and against
// hostile tables.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "format/geometry/cell_neighbours.h"
#include "format/geometry/locate.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/structures/structure_builder.h"
#include "tests/structures/structure_cases.h"

namespace cylacc::test {
namespace {

// The neighbour table the slow way: for each face the set of its four vertices; two cells are
// neighbours across a face when exactly they two have a face with that set and it has four
// distinct vertices.
std::vector<CellNeighbourRow> pairwise_neighbours(const CellMesh& m) {
    const std::size_t n = m.hexes.size();
    const auto face_set = [&](std::size_t c, std::size_t f) {
        std::set<std::uint32_t> s;
        for (int k : kHexFaces[f]) s.insert(m.hexes[c][static_cast<std::size_t>(k)]);
        return s;
    };
    CellNeighbourRow none;
    none.fill(kNoCell);
    std::vector<CellNeighbourRow> out(n, none);
    for (std::size_t c = 0; c < n; ++c)
        for (std::size_t f = 0; f < 6; ++f) {
            const std::set<std::uint32_t> mine = face_set(c, f);
            if (mine.size() != 4) continue;
            std::vector<std::uint32_t> others;
            for (std::size_t d = 0; d < n; ++d)
                for (std::size_t g = 0; g < 6; ++g)
                    if ((d != c || g != f) && face_set(d, g) == mine) others.push_back(static_cast<std::uint32_t>(d));
            if (others.size() == 1 && others[0] != c) out[c][f] = others[0];
        }
    return out;
}

// Points along random straight segments through the mesh's box, a few per cell size: the
// sequence a ray's samples make.
std::vector<Vec3f> ray_points(const CellMesh& m, std::size_t rays, std::size_t per_ray, unsigned seed) {
    Vec3f lo = m.positions[0], hi = lo;
    for (const Vec3f& p : m.positions)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Vec3f> out;
    for (std::size_t r = 0; r < rays; ++r) {
        Vec3f a, b;
        for (int k = 0; k < 3; ++k) {
            a[k] = lo[k] + unit(rng) * (hi[k] - lo[k]);
            b[k] = lo[k] + unit(rng) * (hi[k] - lo[k]);
        }
        for (std::size_t i = 0; i < per_ray; ++i) {
            const float t = (float(i) + 0.5f) / float(per_ray);
            out.push_back(a + t * (b - a));
        }
    }
    return out;
}

struct WalkTally {
    std::size_t points = 0, found = 0, mismatches = 0;
    LocateCounters counters;
};

// Locates `points` in order, each from the previous answer (or from `hints` where given), and
// checks every answer against brute force: none exactly when brute force finds none, else a
// cell the predicate accepts.
template <class View>
WalkTally check_hinted(const View& view, const CellMeshView& mesh, std::span<const std::uint32_t> neighbours,
                       const std::vector<Vec3f>& points, const std::vector<std::uint32_t>* hints = nullptr) {
    WalkTally t;
    std::uint32_t previous = kNoCell;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3f p = points[i];
        LocateCounters brute;
        const std::uint32_t expected = locate_brute_force(mesh, p, brute);
        const std::uint32_t hint = hints ? (*hints)[i % hints->size()] : previous;
        const std::uint32_t got = locate_hinted(view, mesh, neighbours, p, hint, t.counters);
        previous = got;
        ++t.points;
        LocateCounters scratch;
        const bool ok = expected == kNoCell ? got == kNoCell : got != kNoCell && locate_test_cell(mesh, got, p, scratch);
        if (expected != kNoCell) ++t.found;
        if (!ok && ++t.mismatches <= 5)
            UNSCOPED_INFO("point " << i << " (" << p.x << ", " << p.y << ", " << p.z << ") hint " << hint
                                   << ": brute force " << expected << ", coherent " << got);
    }
    return t;
}

const std::vector<std::string> kCases = {"pipe",
                                         "twisted pipe",
                                         "seam annulus",
                                         "twisted block",
                                         "corpus axis inside",
                                         "corpus axis face",
                                         "corpus c-shaped",
                                         "corpus twisted",
                                         "corpus needle pancake",
                                         "corpus degenerate inverted",
                                         "corpus jittered pipe",
                                         "corpus axis block",
                                         "pump inlet",
                                         "pump rotor",
                                         "pump diffuser"};

}  // namespace

TEST_CASE("the face neighbour table equals a pairwise comparison of the cells' faces") {
    for (const char* name : {"pipe", "twisted pipe", "seam annulus", "twisted block", "corpus axis inside",
                                    "corpus axis face", "corpus jittered pipe", "corpus axis block", "corpus twisted"}) {
        const MeshCase c = make_case(name);
        const std::vector<CellNeighbourRow> fast = compute_face_neighbours(c.mesh.view());
        const std::vector<CellNeighbourRow> slow = pairwise_neighbours(c.mesh);
        INFO(name << ": " << c.mesh.hexes.size() << " cells, " << count_linked_faces(fast) << " linked faces");
        CHECK(fast == slow);
        // Symmetric, and never the cell itself.
        for (std::size_t cell = 0; cell < fast.size(); ++cell)
            for (std::size_t f = 0; f < 6; ++f) {
                const std::uint32_t other = fast[cell][f];
                if (other == kNoCell) continue;
                CHECK(other != cell);
                const auto& back = fast[other];
                CHECK(std::count(back.begin(), back.end(), static_cast<std::uint32_t>(cell)) >= 1);
            }
    }
}

TEST_CASE("faces split by hanging nodes, collapsed faces and faces of three cells get no neighbour") {
    // Three unit cubes in a row along x (cells 0, 1, 2), then cell 1's +x face split: cell 2 is
    // replaced by a cube whose -x face has a fifth vertex in its middle (a hanging node), so its
    // face and cell 1's share three corners only.
    CellMesh m;
    for (int x = 0; x <= 3; ++x)
        for (int z = 0; z <= 1; ++z)
            for (int y = 0; y <= 1; ++y) m.positions.push_back({float(x), float(y), float(z)});
    const auto v = [](int x, int y, int z) { return static_cast<std::uint32_t>(x * 4 + z * 2 + y); };
    const auto cube = [&](int x) {
        return Hex{v(x, 0, 0), v(x + 1, 0, 0), v(x + 1, 1, 0), v(x, 1, 0), v(x, 0, 1), v(x + 1, 0, 1), v(x + 1, 1, 1), v(x, 1, 1)};
    };
    m.hexes = {cube(0), cube(1), cube(2)};
    // Faces 4 and 5 are u = 0 and u = 1 (kHexFaces).
    std::vector<CellNeighbourRow> n = compute_face_neighbours(m.view());
    CHECK(n[0][5] == 1u);
    CHECK(n[1][4] == 0u);
    CHECK(n[1][5] == 2u);
    CHECK(n[2][4] == 1u);
    CHECK(n[0][4] == kNoCell);  // the boundary
    CHECK(count_linked_faces(n) == 4);

    Hex hanging = cube(2);
    m.positions.push_back({2.0f, 0.5f, 0.5f});
    hanging[0] = static_cast<std::uint32_t>(m.positions.size() - 1);  // its -x face no longer matches
    m.hexes[2] = hanging;
    n = compute_face_neighbours(m.view());
    CHECK(n[1][5] == kNoCell);
    CHECK(n[2][4] == kNoCell);
    CHECK(n[0][5] == 1u);

    // A third cell on the face between 0 and 1 (a duplicate of cell 1): the face is not one
    // cell's neighbour any more.
    m.hexes[2] = cube(1);
    n = compute_face_neighbours(m.view());
    CHECK(n[0][5] == kNoCell);
    CHECK(n[1][4] == kNoCell);

    // A collapsed face (corners 1 and 2 merged, so the u = 1 face has three vertices): no
    // neighbour even where another cell repeats it.
    Hex wedge = cube(0);
    wedge[2] = wedge[1];
    m.hexes = {wedge, wedge};
    n = compute_face_neighbours(m.view());
    CHECK(n[0][5] == kNoCell);
}

TEST_CASE("the exit face is the coordinate furthest outside the unit cube") {
    // Faces as kHexFaces numbers them: w = 0, w = 1, v = 0, v = 1, u = 0, u = 1.
    CHECK(gpu::hex_exit_face({-0.2f, 0.5f, 0.5f}) == 4u);
    CHECK(gpu::hex_exit_face({1.3f, 0.5f, 0.5f}) == 5u);
    CHECK(gpu::hex_exit_face({0.5f, -0.01f, 0.5f}) == 2u);
    CHECK(gpu::hex_exit_face({0.5f, 1.01f, 1.005f}) == 3u);
    CHECK(gpu::hex_exit_face({0.5f, 0.5f, -0.5f}) == 0u);
    CHECK(gpu::hex_exit_face({1.2f, 0.5f, 1.4f}) == 1u);
    CHECK(gpu::hex_exit_face({0.5f, 0.5f, 0.5f}) == gpu::kWalkLost);
    CHECK(gpu::hex_exit_face({1.0f, 0.0f, 1.0f}) == gpu::kWalkLost);  // on the cube: no face is beyond
}

TEST_CASE("a walk steps to the neighbour across the face the point lies beyond") {
    const MeshCase c = make_case("twisted block");
    const CellMeshView mesh = c.mesh.view();
    const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mesh);
    const std::span<const std::uint32_t> neighbours = flat_neighbours(rows);
    const BuiltStructure s = build_structure(StructureKind::cart_grid, c.bounds);
    std::size_t checked = 0;
    for (std::uint32_t cell = 0; cell < rows.size(); ++cell)
        for (std::uint32_t f = 0; f < 6; ++f) {
            const std::uint32_t other = rows[cell][f];
            if (other == kNoCell) continue;
            // The centre of the neighbour: one stride from `cell`, where the first test is made.
            const Vec3f p = to_float(trilinear(c.mesh, other, 0.5, 0.5, 0.5));
            LocateCounters counters;
            const std::uint32_t got = s.visit_view(
                [&](const auto& view) { return locate_hinted(view, mesh, neighbours, p, cell, counters); });
            CHECK(got == other);
            CHECK(counters.walk_steps == 1);
            CHECK(counters.fallbacks == 0);
            CHECK(counters.cells_tested == 1);
            ++checked;
        }
    CHECK(checked > 100);
}

// Unit cubes in a row along x, cell k from x = k to k + 1; with `rotate_odd` the odd cells list
// their corners turned a quarter about z, so that their u axis is y and their faces are numbered
// otherwise than their neighbours'.
CellMesh cube_row(int cells, bool rotate_odd) {
    CellMesh m;
    for (int x = 0; x <= cells; ++x)
        for (int z = 0; z <= 1; ++z)
            for (int y = 0; y <= 1; ++y) m.positions.push_back({float(x), float(y), float(z)});
    const auto v = [](int x, int y, int z) { return static_cast<std::uint32_t>(x * 4 + z * 2 + y); };
    for (int x = 0; x < cells; ++x) {
        const Hex h{v(x, 0, 0), v(x + 1, 0, 0), v(x + 1, 1, 0), v(x, 1, 0), v(x, 0, 1), v(x + 1, 0, 1), v(x + 1, 1, 1), v(x, 1, 1)};
        m.hexes.push_back(rotate_odd && x % 2 == 1 ? Hex{h[1], h[2], h[3], h[0], h[5], h[6], h[7], h[4]} : h);
    }
    return m;
}

TEST_CASE("a stride crosses the cells a point lies beyond and tests only where it lands") {
    CHECK(gpu::stride_cells(0.5f) == 0);
    CHECK(gpu::stride_cells(1.0f) == 1);
    CHECK(gpu::stride_cells(2.7f) == 2);
    CHECK(gpu::stride_cells(-0.1f) == -1);
    CHECK(gpu::stride_cells(-1.5f) == -2);
    CHECK(gpu::stride_cells(1e30f) == kWalkMaxStride);
    CHECK(gpu::stride_cells(-1e30f) == -kWalkMaxStride);
    CHECK(gpu::stride_cells(std::numeric_limits<float>::quiet_NaN()) == 0);

    for (const bool rotate_odd : {false, true}) {
        CAPTURE(rotate_odd);
        const CellMesh m = cube_row(6, rotate_odd);
        const CellMeshView mesh = m.view();
        const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mesh);
        const BuiltStructure s = build_structure(StructureKind::cart_bvh, compute_stored_bounds(mesh));
        for (int target = 0; target < 6; ++target) {
            CAPTURE(target);
            const Vec3f p{float(target) + 0.5f, 0.4f, 0.6f};
            LocateCounters counters;
            const std::uint32_t got = s.visit_view([&](const auto& view) {
                return locate_hinted(view, mesh, flat_neighbours(rows), p, 0u, counters);
            });
            CHECK(got == static_cast<std::uint32_t>(target));
            CHECK(counters.fallbacks == 0);
            // The estimate is exact in a cube: strides of up to kWalkMaxStride faces each reach
            // the target, a turned cell keeping the direction, and the target is the one cell
            // tested; one estimate per stride and one in the target.
            CHECK(counters.walk_steps == static_cast<std::uint64_t>(target));
            CHECK(counters.cells_tested == 1);
            const int strides = (target + kWalkMaxStride - 1) / kWalkMaxStride;
            CHECK(counters.walk_estimates == static_cast<std::uint64_t>(strides + 1));
        }
        // Beyond the last cell the stride meets the boundary and leaves the point to the structure
        // without a test on the way.
        LocateCounters counters;
        const Vec3f beyond{7.5f, 0.4f, 0.6f};
        const std::uint32_t got = s.visit_view(
            [&](const auto& view) { return locate_hinted(view, mesh, flat_neighbours(rows), beyond, 5u, counters); });
        CHECK(got == kNoCell);
        CHECK(counters.fallbacks == 1);
    }
}

TEST_CASE("coherent location finds a containing cell exactly where brute force finds one") {
    for (const std::string& name : kCases) {
        const MeshCase c = make_case(name);
        const CellMeshView mesh = c.mesh.view();
        const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mesh);
        std::vector<Vec3f> points = ray_points(c.mesh, 40, 60, 99u);
        points.insert(points.end(), c.queries.begin(), c.queries.end());
        for (StructureKind kind : kAllStructures) {
            const BuiltStructure s = build_structure(kind, c.bounds);
            const WalkTally t = s.visit_view(
                [&](const auto& view) { return check_hinted(view, mesh, flat_neighbours(rows), points); });
            INFO(name << " " << structure_name(kind) << ": " << t.points << " points, " << t.found << " inside, "
                      << t.counters.hint_hits << " hint hits, " << t.counters.walk_steps << " steps, "
                      << t.counters.fallbacks << " fallbacks of " << t.counters.walks << " walks");
            CHECK(t.mismatches == 0);
            CHECK(t.counters.found == t.found);
            CHECK(t.counters.queries == t.points);
            CHECK(t.counters.invalid_references == 0);
            CHECK(t.counters.hint_hits > 0);
            CHECK(t.counters.hint_hits + t.counters.fallbacks <= t.counters.walks);
        }
    }
}

TEST_CASE("coherent location along rays tests fewer cells than the structure alone") {
    for (const char* name : {"twisted pipe", "corpus jittered pipe", "pump rotor", "pump diffuser"}) {
        const MeshCase c = make_case(name);
        const CellMeshView mesh = c.mesh.view();
        const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mesh);
        const std::vector<Vec3f> points = ray_points(c.mesh, 100, 200, 7u);
        for (StructureKind kind : kAllStructures) {
            const BuiltStructure s = build_structure(kind, c.bounds);
            std::vector<std::uint32_t> plain(points.size()), coherent(points.size());
            LocateCounters plain_work, coherent_work;
            s.visit_view([&](const auto& view) {
                locate_batch(view, mesh, points, plain, plain_work, 1);
                locate_batch(view, mesh, points, coherent, coherent_work, 1, flat_neighbours(rows));
            });
            INFO(name << " " << structure_name(kind) << ": cells tested " << coherent_work.cells_tested << " coherent vs "
                      << plain_work.cells_tested << "; " << coherent_work.hint_hits << " hint hits");
            CHECK(coherent_work.found == plain_work.found);
            for (std::size_t i = 0; i < points.size(); ++i) CHECK((coherent[i] == kNoCell) == (plain[i] == kNoCell));
            CHECK(coherent_work.cells_tested < plain_work.cells_tested);
            CHECK(coherent_work.internal_nodes_visited + coherent_work.leaf_nodes_visited <=
                  plain_work.internal_nodes_visited + plain_work.leaf_nodes_visited);
        }
    }
}

TEST_CASE("a hostile neighbour table neither hangs, nor reads out of range, nor changes the answer") {
    const MeshCase c = make_case("pump rotor");
    const CellMeshView mesh = c.mesh.view();
    const std::uint32_t cells = static_cast<std::uint32_t>(mesh.hexes.size());
    std::mt19937 rng(2024u);
    std::vector<std::uint32_t> garbage(std::size_t{cells} * 6);
    for (std::uint32_t& v : garbage) v = static_cast<std::uint32_t>(rng());  // mostly out of range
    std::vector<std::uint32_t> cycles(std::size_t{cells} * 6);
    for (std::size_t i = 0; i < cycles.size(); ++i) cycles[i] = static_cast<std::uint32_t>(i / 6) ^ 1u;  // pairs pointing at each other
    std::vector<std::uint32_t> selves(std::size_t{cells} * 6);
    for (std::size_t i = 0; i < selves.size(); ++i) selves[i] = static_cast<std::uint32_t>(i / 6);
    std::vector<std::uint32_t> shuffled(std::size_t{cells} * 6);
    std::uniform_int_distribution<std::uint32_t> any_cell(0, cells - 1);
    for (std::uint32_t& v : shuffled) v = any_cell(rng);
    const std::vector<std::uint32_t> truncated(7, 0u);  // shorter than the mesh

    // Hints too: out of range, the last cell, none.
    const std::vector<std::uint32_t> hints = {cells + 5, kNoCell, cells - 1, 0u, 0x7fffffffu};
    const std::vector<Vec3f> points = ray_points(c.mesh, 20, 50, 3u);
    const BuiltStructure s = build_structure(StructureKind::cyl_bvh, c.bounds);
    for (const std::vector<std::uint32_t>* table : std::vector<const std::vector<std::uint32_t>*>{&garbage, &cycles, &selves, &shuffled, &truncated}) {
        const std::span<const std::uint32_t> n(*table);
        for (const bool given_hints : {false, true}) {
            const WalkTally t = s.visit_view(
                [&](const auto& view) { return check_hinted(view, mesh, n, points, given_hints ? &hints : nullptr); });
            CHECK(t.mismatches == 0);
            CHECK(t.counters.cells_tested <= t.points * (kWalkMaxCells + 200));
        }
    }
    // The garbage table names cells out of range: counted, not read.
    const WalkTally t =
        s.visit_view([&](const auto& view) { return check_hinted(view, mesh, std::span<const std::uint32_t>(garbage), points); });
    CHECK(t.counters.invalid_references > 0);
}

TEST_CASE("batch location backs off walking on points that are not coherent") {
    CoherenceBackoff backoff;
    CHECK(backoff.walk_next());
    backoff.walked(false);  // gave up: the next point skips the walk
    CHECK(!backoff.walk_next());
    CHECK(backoff.walk_next());
    backoff.walked(false);  // again: three skip
    for (int i = 0; i < 3; ++i) CHECK(!backoff.walk_next());
    CHECK(backoff.walk_next());
    backoff.walked(true);  // found: walk every point again
    CHECK(backoff.walk_next());
    for (int i = 0; i < 20; ++i) backoff.walked(false);
    std::uint32_t skipped = 0;
    while (!backoff.walk_next()) ++skipped;
    CHECK(skipped == CoherenceBackoff::kMaxSkipped);

    // Shuffled points: most walks fail, and the backoff keeps the batch within twice the structure's
    // work (walking every point would test some four cells more per point).
    const MeshCase c = make_case("pump diffuser");
    const CellMeshView mesh = c.mesh.view();
    const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mesh);
    std::vector<Vec3f> points = ray_points(c.mesh, 50, 100, 21u);
    std::shuffle(points.begin(), points.end(), std::mt19937(4u));
    const BuiltStructure s = build_structure(StructureKind::cyl_bvh, c.bounds);
    std::vector<std::uint32_t> plain(points.size()), coherent(points.size());
    LocateCounters plain_work, coherent_work;
    s.visit_view([&](const auto& view) {
        locate_batch(view, mesh, points, plain, plain_work, 1);
        locate_batch(view, mesh, points, coherent, coherent_work, 1, flat_neighbours(rows));
    });
    INFO("cells tested " << coherent_work.cells_tested << " coherent vs " << plain_work.cells_tested << "; "
                         << coherent_work.walks << " walks for " << points.size() << " points");
    CHECK(coherent_work.found == plain_work.found);
    CHECK(coherent_work.walks < points.size() / 4);
    CHECK(coherent_work.cells_tested < plain_work.cells_tested * 2);
}

}  // namespace cylacc::test
