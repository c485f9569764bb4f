// Every structure answers every query as brute force does (testing every cell with the float
// predicate): the grids give the same lowest-numbered containing cell, the BVHs a containing
// cell exactly when brute force finds one.
#include <catch2/catch.hpp>

#include "structure_cases.h"

namespace cylacc::test {
namespace {

void check_agreement(StructureKind kind, const std::string& mesh_name, std::uint32_t leaf_size = 1) {
    const MeshCase c = make_case(mesh_name);
    const CellMeshView mesh = c.mesh.view();
    const BuiltStructure s = build_structure(kind, c.bounds, {.bvh_leaf_size = leaf_size});
    LocateCounters brute_counters, counters;
    std::size_t found = 0, mismatches = 0;
    for (std::size_t i = 0; i < c.queries.size(); ++i) {
        const Vec3f p = c.queries[i];
        const std::uint32_t expected = locate_brute_force(mesh, p, brute_counters);
        const std::uint32_t got = s.locate(mesh, p, counters);
        if (expected != kNoCell) ++found;
        bool ok;
        if (is_grid(kind)) {
            ok = got == expected;
        } else {
            LocateCounters scratch;
            ok = (expected == kNoCell) ? got == kNoCell : (got != kNoCell && locate_test_cell(mesh, got, p, scratch));
        }
        if (!ok) {
            ++mismatches;
            if (mismatches <= 5)
                UNSCOPED_INFO("query " << i << " (" << p.x << ", " << p.y << ", " << p.z << "): brute force "
                                       << expected << ", structure " << got);
        }
    }
    INFO(mesh_name << ": " << c.mesh.hexes.size() << " cells, " << c.queries.size() << " queries, " << found
                   << " inside; cells tested " << counters.cells_tested << " vs brute force "
                   << brute_counters.cells_tested);
    CHECK(mismatches == 0);
    CHECK(counters.invalid_references == 0);
    CHECK(counters.found == found);
    // The set must exercise both answers, and on meshes of some size the structure must save work.
    CHECK(found > 0);
    CHECK(found < c.queries.size());
    if (c.mesh.hexes.size() >= 100) {
        CHECK(found > c.queries.size() / 5);
        CHECK(counters.cells_tested * 4 < brute_counters.cells_tested);
    }
}

}  // namespace

#define CYLACC_AGREEMENT_CASES(KIND, LABEL)                                                       \
    TEST_CASE(LABEL " agrees with brute force: pipe through the axis") {                          \
        check_agreement(StructureKind::KIND, "pipe");                                             \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force: twisted O-grid pipe") {                            \
        check_agreement(StructureKind::KIND, "twisted pipe");                                     \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force: annulus straddling the seam") {                    \
        check_agreement(StructureKind::KIND, "seam annulus");                                     \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force: jittered twisted block on the axis") {             \
        check_agreement(StructureKind::KIND, "twisted block");                                    \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force: small pump inlet") {                               \
        check_agreement(StructureKind::KIND, "pump inlet");                                       \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force: small pump rotor") {                               \
        check_agreement(StructureKind::KIND, "pump rotor");                                       \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force: small pump diffuser") {                            \
        check_agreement(StructureKind::KIND, "pump diffuser");                                    \
    }

#define CYLACC_CORPUS_CASES(KIND, LABEL)                                                          \
    TEST_CASE(LABEL " agrees with brute force on the corpus: axis cases") {                       \
        for (const char* m : {"corpus axis inside", "corpus axis vertex", "corpus axis edge", "corpus axis face"}) \
            check_agreement(StructureKind::KIND, m);                                              \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force on the corpus: seam hair and C-shaped cells") {     \
        check_agreement(StructureKind::KIND, "corpus seam hair");                                 \
        check_agreement(StructureKind::KIND, "corpus c-shaped");                                  \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force on the corpus: twisted cells") {                    \
        check_agreement(StructureKind::KIND, "corpus twisted");                                   \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force on the corpus: needles, tiny, huge, degenerate") {  \
        for (const char* m : {"corpus needle pancake", "corpus tiny far", "corpus huge", "corpus degenerate inverted"}) \
            check_agreement(StructureKind::KIND, m);                                              \
    }                                                                                             \
    TEST_CASE(LABEL " agrees with brute force on the corpus: jittered pipe and axis block") {     \
        check_agreement(StructureKind::KIND, "corpus jittered pipe");                             \
        check_agreement(StructureKind::KIND, "corpus axis block");                                \
    }

CYLACC_CORPUS_CASES(cart_grid, "cartesian grid")
CYLACC_CORPUS_CASES(cyl_grid, "cylindrical grid")
CYLACC_CORPUS_CASES(cart_bvh, "cartesian bvh")
CYLACC_CORPUS_CASES(cyl_bvh, "cylindrical bvh")

CYLACC_AGREEMENT_CASES(cart_grid, "cartesian grid")
CYLACC_AGREEMENT_CASES(cyl_grid, "cylindrical grid")
CYLACC_AGREEMENT_CASES(cart_bvh, "cartesian bvh")
CYLACC_AGREEMENT_CASES(cyl_bvh, "cylindrical bvh")

TEST_CASE("cartesian bvh with four cells per leaf agrees with brute force") {
    check_agreement(StructureKind::cart_bvh, "twisted pipe", 4);
}
TEST_CASE("cylindrical bvh with four boxes per leaf agrees with brute force") {
    check_agreement(StructureKind::cyl_bvh, "twisted pipe", 4);
}

TEST_CASE("locate_batch gives the answers and counters of one-by-one queries") {
    const MeshCase c = make_case("twisted block");
    const CellMeshView mesh = c.mesh.view();
    for (StructureKind kind : {StructureKind::cyl_grid, StructureKind::cyl_bvh}) {
        const BuiltStructure s = build_structure(kind, c.bounds);
        LocateCounters one, batch;
        std::vector<std::uint32_t> expected, got(c.queries.size());
        for (const Vec3f& p : c.queries) expected.push_back(s.locate(mesh, p, one));
        if (is_grid(kind)) locate_batch(s.grid().view(), mesh, c.queries, got, batch, 2);
        else locate_batch(s.bvh().view(), mesh, c.queries, got, batch, 2);
        CHECK(got == expected);
        CHECK(batch == one);
    }
}

}  // namespace cylacc::test
