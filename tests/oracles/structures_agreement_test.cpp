// The four acceleration structures (format/geometry/locate.h over preprocess/structures) against both
// oracles and brute force on the small pump parts and on a real OpenFOAM mesh, on the same
// points: the agreement run the oracles exist for.
#include <catch2/catch.hpp>

#include <filesystem>
#include <iostream>
#include <string>

#include "format/geometry/locate.h"
#include "oracle_test_meshes.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/oracles/agreement.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/brute_force_locator.h"
#include "preprocess/oracles/cell_oracle.h"
#include "preprocess/oracles/surface_oracle.h"

using namespace cylacc;
using namespace cylacc::oracle_test;


namespace {

// Both oracles and brute force against the four structures on the same points of `mesh`.
void check_four_structures(const std::string& name, const CellMesh& mesh) {
    const CellMeshView view = mesh.view();
    const FourStructures structures(compute_stored_bounds(view));
    const BoundarySurface surface = extract_boundary_surface(view);
    const CellOracle cells(view);
    const SurfaceOracle rays(view, surface);
    const BruteForceLocator brute(view);
    std::vector<NamedLocator> locators = {{"brute force (double)", [&](Vec3f p) { return brute(p); }}};
    for (NamedLocator& l : structures.locators(view)) locators.push_back(std::move(l));
    AgreementConfig config;
    config.points = 4000;
    const auto points = draw_agreement_points(view, surface, config);
    const AgreementReport r = run_agreement(cells, rays, points, locators, config);
    std::cout << "== " << name << ", " << mesh.hexes.size() << " cells\n" << format_agreement_report(r);
    INFO(name);
    CHECK(r.oracle_disagreements == 0);
    std::uint64_t located = 0;
    for (const LocatorReport& lr : r.locators) {
        INFO(lr.name);
        CHECK(lr.mismatches() == 0);
        located += lr.count(Outcome::same_cell) + lr.count(Outcome::other_containing);
    }
    CHECK(located > 0);  // the points reach the cells: the check is not vacuous
}

}  // namespace

TEST_CASE("agreement run with the four structures on small pump parts reports zero mismatches") {
    for (const PumpCase& pc : kPumpCases)
        check_four_structures(std::string(pump_part_name(pc.part)) + " scale " + std::to_string(pc.scale),
                              pump_mesh(pc.part, pc.scale));
}

// A real-world mesh: OpenFOAM's SRFSimpleFoam mixer tutorial, a 90° sector about the z axis
// whose cells lie on both sides of the seam plane θ = 0 (tests/mesh/data/make_openfoam_mixer.sh).
TEST_CASE("agreement run with the four structures on the OpenFOAM mixer reports zero mismatches") {
    const std::filesystem::path file = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data/openfoam_mixer.vtu";
    const CellMesh mesh = make_cell_mesh(read_mesh(file), AxisFrame{});
    REQUIRE(mesh.hexes.size() == 33600);
    check_four_structures("OpenFOAM mixer", mesh);
}
