// The four acceleration structures against the oracles on every mesh of the stiff and extreme
// corpus (tests/bounds/corpus.h), each its own case: the structures share no code with the
// oracles, so agreement here is independent evidence that no sample is lost on the geometry
// the bounds are hardest on. Most corpus meshes are collections of separate, overlapping cells
// (several variants of one hard case in one place); ray parity against their faces means nothing
// there, so the surface oracle is held to its verdicts only on the conforming meshes (the pipe
// and the block), while the Embree cell oracle, which is exact for any set of cells, judges all.
// An inverted cell folds its trilinear map, so "inside" has more than one preimage and the float
// and double predicates may each find another: there the contract is only the conservative
// bounds (docs/DESIGN.md §1.5), and a disagreement confined to inverted cells is listed, not failed.
#include <catch2/catch.hpp>

#include <functional>
#include <iostream>

#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/oracles/agreement.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/cell_oracle.h"
#include "preprocess/oracles/surface_oracle.h"
#include "oracle_test_meshes.h"
#include "tests/bounds/corpus.h"

using namespace cylacc;
using cylacc::oracle_test::FourStructures;

namespace {

enum class Surface { judged, not_applicable };

void check_agreement(const std::string& name, const CellMesh& mesh, Surface surface_check = Surface::not_applicable) {
    const CellMeshView view = mesh.view();
    const std::vector<CellBounds<float>> bounds = compute_stored_bounds(view);
    const FourStructures structures(bounds);
    const BoundarySurface surface = extract_boundary_surface(view);
    const CellOracle cells(view);
    const SurfaceOracle rays(view, surface);
    const std::vector<NamedLocator> locators = structures.locators(view);
    AgreementConfig config;
    config.points = 4000;
    config.max_listed = 4000;  // every mismatch, to see which cells it involves
    const auto points = draw_agreement_points(view, surface, config);
    const AgreementReport r = run_agreement(cells, rays, points, locators, config);
    std::cout << "== corpus " << name << ", " << mesh.hexes.size() << " cells\n" << format_agreement_report(r);
    INFO(name);
    std::uint64_t located = 0;
    for (const LocatorReport& lr : r.locators) {
        INFO(lr.name);
        std::uint64_t outside_inverted = 0;
        for (const Mismatch& m : lr.listed) {
            if (m.surface) continue;
            bool inverted_only = !m.oracle_cells.empty() || m.located;
            for (std::uint32_t c : m.oracle_cells) inverted_only &= (bounds[c].flags & kCellInverted) != 0;
            if (m.located) inverted_only &= (bounds[*m.located].flags & kCellInverted) != 0;
            outside_inverted += !inverted_only;
        }
        CHECK(lr.listed.size() < config.max_listed);
        CHECK(outside_inverted == 0);
        if (surface_check == Surface::judged) CHECK(lr.surface_mismatch_total() == 0);
        located += lr.count(Outcome::same_cell) + lr.count(Outcome::other_containing);
    }
    if (surface_check == Surface::judged) CHECK(r.oracle_disagreements == 0);
    CHECK(located > 0);  // the points reach the cells: the check is not vacuous
}

}  // namespace

TEST_CASE("corpus agreement: axis through the interior") { check_agreement("axis inside", corpus::axis_inside_cells()); }
TEST_CASE("corpus agreement: axis touching a vertex") { check_agreement("axis vertex", corpus::axis_vertex_cells()); }
TEST_CASE("corpus agreement: axis along or through an edge") { check_agreement("axis edge", corpus::axis_edge_cells()); }
TEST_CASE("corpus agreement: axis in a face") { check_agreement("axis face", corpus::axis_face_cells()); }
TEST_CASE("corpus agreement: straddling the seam by a hair") { check_agreement("seam hair", corpus::seam_hair_cells()); }
TEST_CASE("corpus agreement: C-shaped cells") { check_agreement("C-shaped", corpus::c_shaped_cells()); }
TEST_CASE("corpus agreement: twisted cells near the axis") { check_agreement("twisted", corpus::twisted_cells(64, 7)); }
TEST_CASE("corpus agreement: needle and pancake cells") { check_agreement("needle pancake", corpus::needle_pancake_cells()); }
TEST_CASE("corpus agreement: tiny cells far from the axis") { check_agreement("tiny far", corpus::tiny_far_cells()); }
TEST_CASE("corpus agreement: nearly degenerate and inverted cells") {
    check_agreement("degenerate inverted", corpus::degenerate_inverted_cells());
}
TEST_CASE("corpus agreement: huge coordinates") { check_agreement("huge", corpus::huge_cells()); }
TEST_CASE("corpus agreement: jittered pipe around the axis") {
    check_agreement("pipe", corpus::pipe_mesh(3, 24, 3, 0.2, 11).mesh, Surface::judged);
}
TEST_CASE("corpus agreement: jittered block through the axis") {
    check_agreement("axis block", corpus::axis_block_mesh(4, 3, 0.2, 13).mesh, Surface::judged);
}
