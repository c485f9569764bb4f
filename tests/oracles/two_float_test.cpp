// Two-float positions against known answers: wall cells from 10⁻⁶ down to 10⁻⁹ m at 0.1 m from
// the axis, finer than float32's spacing there (7.5·10⁻⁹ m), and points whose cell is known
// because they were made in it: random parametric coordinates in [0.01, 0.99]³ mapped through a
// random cell by its trilinear map, in double. Every structure, with and without coherent
// location, must answer the point's own cell or a cell that contains it by the double predicate;
// the same mesh stored float32 must not manage that (so that the test can fail).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "format/geometry/cell_neighbours.h"
#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/structures/structure_builder.h"
#include "tests/bounds/wall_sector.h"

namespace cylacc {
namespace {

using test::KnownAnswers;
using test::known_answers;
using test::wall_sector_mesh;

struct Misses {
    std::size_t missed = 0;     // located in no cell
    std::size_t elsewhere = 0;  // in a cell that does not contain the point by the double predicate
};

// Locates the points through the `kinds` built on `stored`, with and without a walk.
std::vector<Misses> locate_known_answers(const CellMesh& stored, const KnownAnswers& k,
                                         std::span<const StructureKind> kinds = kAllStructures) {
    const CellMeshView mesh = stored.view();
    const std::vector<CellBounds<float>> bounds = compute_stored_bounds(mesh);
    const std::vector<CellNeighbourRow> rows = compute_face_neighbours(mesh);
    const std::span<const std::uint32_t> neighbours = flat_neighbours(rows);
    std::vector<Misses> out;
    for (StructureKind kind : kinds) {
        const BuiltStructure s = build_structure(kind, bounds, {});
        for (bool coherent : {false, true}) {
            INFO(structure_name(kind) << (coherent ? " coherent" : ""));
            std::vector<std::uint32_t> cells(k.points.size());
            LocateCounters counters;
            s.visit_view([&](const auto& view) {
                locate_batch(view, mesh, k.points, std::span<std::uint32_t>(cells), counters, 2,
                             coherent ? neighbours : std::span<const std::uint32_t>{});
            });
            CHECK(counters.invalid_references == 0);
            Misses m;
            for (std::size_t i = 0; i < cells.size(); ++i) {
                if (cells[i] == k.cells[i]) continue;
                if (cells[i] == kNoCell) {
                    ++m.missed;
                } else if (!locate_in_hex(stored_corners(mesh, cells[i]), k.exact[i]).inside) {
                    ++m.elsewhere;
                }
            }
            out.push_back(m);
        }
    }
    return out;
}

TEST_CASE("two-float positions locate known-answer points in wall cells down to 1e-9 m, which float32 loses") {
    for (double first : {1e-6, 1e-7, 1e-8, 1e-9}) {
        INFO("first cell " << first << " m");
        const HexMesh input = wall_sector_mesh(first);
        const CellMesh two_float = make_cell_mesh(input, AxisFrame{}, true);
        const CellMesh float32 = make_cell_mesh(input, AxisFrame{}, false);
        REQUIRE(two_float.residuals.size() == two_float.positions.size());
        REQUIRE(float32.residuals.empty());
        const KnownAnswers k = known_answers(two_float.view(), 100000, 17u);
        std::size_t float32_wrong = 0;
        for (const Misses& m : locate_known_answers(two_float, k)) {
            CHECK(m.missed == 0);
            CHECK(m.elsewhere == 0);
        }
        if (first == 1e-9) {  // 10^6 points through the cylindrical BVH, the finest mesh
            const KnownAnswers million = known_answers(two_float.view(), 1000000, 23u);
            const StructureKind bvh[] = {StructureKind::cyl_bvh};
            for (const Misses& m : locate_known_answers(two_float, million, bvh)) {
                CHECK(m.missed == 0);
                CHECK(m.elsewhere == 0);
            }
        }
        for (const Misses& m : locate_known_answers(float32, k)) float32_wrong += m.missed + m.elsewhere;
        // The float32 mesh loses the layers finer than its spacing: some points go to a wrong
        // cell or none. At 1e-6 m the float32 cells are ≈ 0.4% off and still hold most points.
        if (first <= 1e-8) CHECK(float32_wrong > 0);
        WARN("first cell " << first << " m: " << k.points.size() << " points, float32 storage misplaces "
                           << float32_wrong << " over 8 locators; two-float none");
    }
}

TEST_CASE("auto storage locates known-answer wall points with only the cells float32 loses and their neighbours "
          "in double") {
    for (double first : {1e-6, 1e-7, 1e-8, 1e-9}) {
        INFO("first cell " << first << " m");
        const HexMesh input = wall_sector_mesh(first);
        std::size_t in_double = 0;
        const CellMesh mixed = test::auto_stored_mesh(input, &in_double);
        const CellMeshView view = mixed.view();
        REQUIRE(view.two_float());
        REQUIRE(view.double_cells.size() == (view.hexes.size() + 31) / 32);
        // The set is what limit_two_float counted, and a cell outside it has zero residuals at
        // every corner (what the archive's reader requires, K066).
        std::size_t counted = 0, float_cells_with_residuals = 0;
        for (std::size_t c = 0; c < view.hexes.size(); ++c) {
            counted += view.cell_in_double(c);
            if (view.cell_in_double(c)) continue;
            for (std::uint32_t v : view.hexes[c]) float_cells_with_residuals += !(view.residuals[v] == Vec3f{});
        }
        CHECK(counted == in_double);
        CHECK(float_cells_with_residuals == 0);
        // The thinnest layers need double, the rest of the sector not: at 1e-6 m only the first
        // layers are beyond float's aspect ratio, at 1e-9 m every layer is.
        CHECK(in_double > 0);
        if (first >= 1e-7) CHECK(in_double < view.hexes.size() / 2);
        const KnownAnswers k = known_answers(view, 100000, 29u);
        for (const Misses& m : locate_known_answers(mixed, k)) {
            CHECK(m.missed == 0);
            CHECK(m.elsewhere == 0);
        }
        if (first == 1e-7) {  // 10^6 points through the cylindrical BVH, half the cells in double
            const KnownAnswers million = known_answers(view, 1000000, 31u);
            const StructureKind bvh[] = {StructureKind::cyl_bvh};
            for (const Misses& m : locate_known_answers(mixed, million, bvh)) {
                CHECK(m.missed == 0);
                CHECK(m.elsewhere == 0);
            }
        }
        WARN("first cell " << first << " m: " << in_double << " of " << view.hexes.size()
                           << " cells in double, none of " << k.points.size() << " points missed over 8 locators");
    }
}

}  // namespace
}  // namespace cylacc
