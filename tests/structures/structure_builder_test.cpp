// Structures by kind: build_structure builds what the space-generic builders build, bit for bit;
// a BuiltStructure locates, counts and reports as its grid or BVH does; the table in
// format/archive/structure_kind.h gives every kind one row whose spellings parse back to it; and the
// structure parameters outside their ranges are refused.
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>

#include <catch2/catch.hpp>

#include "format/common/error.h"
#include "preprocess/structures/binned_sah_builder.h"
#include "preprocess/structures/structure_builder.h"
#include "preprocess/structures/two_level_grid_builder.h"
#include "structure_cases.h"

namespace cylacc::test {
namespace {

template <class T>
bool same_bytes(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}
template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_grid(const TwoLevelGrid& a, const TwoLevelGrid& b) {
    return same_bytes(a.header, b.header) && same_bytes(a.top, b.top) && same_bytes(a.leaves, b.leaves) &&
           a.refs == b.refs && a.source_cells == b.source_cells;
}
bool same_bvh(const Bvh& a, const Bvh& b) {
    return same_bytes(a.header, b.header) && same_bytes(a.nodes, b.nodes) && a.refs == b.refs &&
           a.source_cells == b.source_cells;
}

}  // namespace

TEST_CASE("build_structure builds each kind as its family's builder does in the kind's space") {
    const MeshCase c = make_case("seam annulus");
    // Parameters away from the defaults, so that dropping one on the way would show.
    const StructureParams params{.lambda1 = 0.3, .lambda2 = 2.5, .bvh_leaf_size = 3, .bvh_bins = 12, .threads = 2};
    for (StructureKind kind : kAllStructures) {
        INFO(structure_name(kind));
        const BuiltStructure s = build_structure(kind, c.bounds, params);
        CHECK(s.kind() == kind);
        CHECK(s.is_grid() == is_grid(kind));
        CHECK(std::string(s.name()) == structure_name(kind));
        if (is_grid(kind)) {
            const TwoLevelGrid expected = build_two_level_grid(c.bounds, structure_space(kind), params);
            CHECK(same_grid(s.grid(), expected));
            CHECK_FALSE(same_grid(s.grid(), build_two_level_grid(c.bounds, structure_space(kind))));
        } else {
            const Bvh expected = build_binned_sah_bvh(c.bounds, structure_space(kind), params);
            CHECK(same_bvh(s.bvh(), expected));
            CHECK_FALSE(same_bvh(s.bvh(), build_binned_sah_bvh(c.bounds, structure_space(kind))));
        }
    }
}

TEST_CASE("a built structure is of one family and refuses the other") {
    const MeshCase c = make_case("pipe");
    const BuiltStructure grid = build_structure(StructureKind::cyl_grid, c.bounds);
    const BuiltStructure bvh = build_structure(StructureKind::cart_bvh, c.bounds);
    CHECK_NOTHROW(grid.grid());
    CHECK_THROWS_AS(grid.bvh(), std::bad_variant_access);
    CHECK_NOTHROW(bvh.bvh());
    CHECK_THROWS_AS(bvh.grid(), std::bad_variant_access);
    CHECK_THROWS_AS(BuiltStructure(StructureKind::cart_bvh, grid.grid()), std::logic_error);
    CHECK_THROWS_AS(BuiltStructure(StructureKind::cyl_grid, bvh.bvh()), std::logic_error);
}

TEST_CASE("a built structure locates, counts and reports as its grid or BVH does") {
    const MeshCase c = make_case("twisted block");
    const CellMeshView mesh = c.mesh.view();
    for (StructureKind kind : kAllStructures) {
        INFO(structure_name(kind));
        const BuiltStructure s = build_structure(kind, c.bounds);
        LocateCounters through_kind, direct;
        std::size_t differ = 0;
        for (const Vec3f& p : c.queries) {
            const std::uint32_t a = s.locate(mesh, p, through_kind);
            const std::uint32_t b = is_grid(kind) ? locate(s.grid().view(), mesh, p, direct)
                                                  : locate(s.bvh().view(), mesh, p, direct);
            differ += a != b ? 1 : 0;
        }
        CHECK(differ == 0);
        CHECK(through_kind == direct);
        CHECK(through_kind.found > 0);

        const StructureStats stats = s.stats(mesh, c.bounds);
        const StructureStats expected =
            is_grid(kind) ? grid_stats(s.grid(), mesh, c.bounds) : bvh_stats(s.bvh(), mesh, c.bounds);
        CHECK(stats.kind == kind);
        CHECK(std::string(stats.name()) == structure_key(kind));
        CHECK(stats.to_json() == expected.to_json());
        CHECK(stats.to_json().at("space") == structure_space_name(structure_space(kind)));
        CHECK(s.bytes() == stats.structure_bytes);
        CHECK(s.build_seconds() == stats.build_seconds);
    }
}

TEST_CASE("the structure table gives every kind one row, and each spelling parses back to it") {
    std::set<std::string> spellings;
    for (StructureKind kind : kAllStructures) {
        const StructureInfo& row = structure_info(kind);
        INFO(row.name);
        CHECK(row.kind == kind);
        CHECK(parse_structure_name(row.name) == kind);
        CHECK(parse_structure_key(row.key) == kind);
        CHECK(structure_kind(row.space, row.family) == kind);
        CHECK(row.sections.refs.has_value() == is_grid(kind));  // grids store refs beside leaf ranges
        for (const char* spelling : {row.name, row.key, row.title}) CHECK(spellings.insert(spelling).second);
    }
    CHECK(spellings.size() == 3 * kAllStructures.size());
    CHECK_FALSE(parse_structure_name("cartesian_grid"));
    CHECK_FALSE(parse_structure_name("cartesian-grid"));
    CHECK_FALSE(parse_structure_key("cart-grid"));
    CHECK(structure_names(" or ") == "cart-grid, cyl-grid, cart-bvh or cyl-bvh");
    CHECK(structure_names(", ") == "cart-grid, cyl-grid, cart-bvh, cyl-bvh");
}

TEST_CASE("structure parameters outside their ranges are refused, naming the parameter") {
    CHECK_NOTHROW(check_structure_params(StructureParams{}, "scene"));
    CHECK_NOTHROW(check_structure_params({.lambda1 = StructureParams::kMaxLambda1,
                                          .lambda2 = StructureParams::kMaxLambda2,
                                          .bvh_leaf_size = StructureParams::kMaxBvhLeafSize},
                                         "scene"));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double lambda1 : {0.0, -1.0, nan, 64.5})
        CHECK_THROWS_WITH(check_structure_params({.lambda1 = lambda1}, "scene"),
                          Catch::Contains("lambda1 must be in (0, 64]"));
    for (double lambda2 : {0.0, 1024.5, std::numeric_limits<double>::infinity()})
        CHECK_THROWS_WITH(check_structure_params({.lambda2 = lambda2}, "scene"),
                          Catch::Contains("lambda2 must be in (0, 1024]"));
    for (std::uint32_t leaf : {0u, 65u})
        CHECK_THROWS_WITH(check_structure_params({.bvh_leaf_size = leaf}, "scene"),
                          Catch::Contains("leaf size must be in [1, 64]"));
    CHECK_THROWS_AS(check_structure_params({.lambda1 = 0.0}, "scene"), InputError);
}

}  // namespace cylacc::test
