// Cell and vertex counts of the synthetic pump against the paper's Table 1, and how they scale.
#include <catch2/catch.hpp>

#include "format/common/error.h"
#include "preprocess/synthetic/synthetic_pump.h"
#include "tests/synthetic/pump_meshes.h"

namespace cylacc {
namespace {

// The paper's Table 1: vertices and hexahedra of the contest data set's three parts.
struct TableRow {
    PumpPart part;
    double vertices, cells;
};
constexpr TableRow kTable1[] = {{PumpPart::diffuser, 3551244, 3444324},
                                {PumpPart::inlet, 892086, 856492},
                                {PumpPart::rotor, 2247800, 2147855}};

TEST_CASE("pump part counts at scale 1 are within 5% of the paper's Table 1") {
    for (const TableRow& row : kTable1) {
        INFO(pump_part_name(row.part));
        const double cells = static_cast<double>(pump_part_cell_count(row.part, 1.0));
        const double vertices = static_cast<double>(pump_part_vertex_count(row.part, 1.0));
        CHECK(cells == Approx(row.cells).epsilon(0.05));
        CHECK(vertices == Approx(row.vertices).epsilon(0.05));
    }
}

TEST_CASE("pump part counts computed without building equal the built mesh") {
    for (PumpPart part : test::kEveryPart)
        for (double scale : {0.001, 0.004, 0.01, 0.03}) {
            INFO(pump_part_name(part) << " at scale " << scale);
            const HexMesh& mesh = test::pump_mesh(part, scale);
            CHECK(mesh.hexes.size() == pump_part_cell_count(part, scale));
            CHECK(mesh.vertices.size() == pump_part_vertex_count(part, scale));
        }
}

TEST_CASE("pump part cell counts are proportional to the scale") {
    // Each direction is rounded separately, so small scales drift further from the ideal.
    for (const TableRow& row : kTable1) {
        for (const auto& [scale, tolerance] : {std::pair{0.5, 0.05}, {0.1, 0.08}, {0.01, 0.15}, {0.001, 0.35}}) {
            INFO(pump_part_name(row.part) << " at scale " << scale);
            const double cells = static_cast<double>(pump_part_cell_count(row.part, scale));
            CHECK(cells / (scale * row.cells) == Approx(1.0).margin(tolerance));
        }
    }
}

TEST_CASE("pump parts at scale 0.001 are small but whole meshes") {
    for (PumpPart part : test::kAllParts) {
        INFO(pump_part_name(part));
        const HexMesh& mesh = test::pump_mesh(part, 0.001);
        CHECK(mesh.hexes.size() >= 500);
        CHECK(mesh.hexes.size() <= 5000);
        CHECK_NOTHROW(check_mesh(mesh, "synthetic"));
        CHECK(mesh.name == pump_part_name(part));
        CHECK(mesh.input_cell_types.at(kVtkHexahedron) == mesh.hexes.size());
    }
}

TEST_CASE("pump part names parse and print") {
    for (PumpPart part : test::kEveryPart) CHECK(parse_pump_part(pump_part_name(part)) == part);
    CHECK(pump_part_name(PumpPart::diffuser) == "diffuser");
    CHECK(pump_part_name(PumpPart::inlet) == "inlet");
    CHECK(pump_part_name(PumpPart::rotor) == "rotor");
    CHECK(pump_part_name(PumpPart::rotor_passage) == "rotor-passage");
    CHECK(pump_part_name(PumpPart::diffuser_passage) == "diffuser-passage");
    CHECK_FALSE(parse_pump_part("rotor-passag").has_value());
    CHECK_FALSE(parse_pump_part("inlet-passage").has_value());
    CHECK_FALSE(parse_pump_part("rotor_passage").has_value());
    CHECK_FALSE(parse_pump_part("Rotor").has_value());
    CHECK_FALSE(parse_pump_part("").has_value());
    CHECK_FALSE(parse_pump_part("rotor ").has_value());
}

TEST_CASE("pump part rejects impossible configurations") {
    CHECK_THROWS_AS(make_pump_part(PumpPart::rotor, {.scale = 0}), InputError);
    CHECK_THROWS_AS(make_pump_part(PumpPart::rotor, {.scale = -1}), InputError);
    CHECK_THROWS_AS(make_pump_part(PumpPart::rotor, {.scale = std::nan("")}), InputError);
    CHECK_THROWS_AS(make_pump_part(PumpPart::inlet, {.scale = 1e9}), InputError);
    CHECK_THROWS_AS(make_pump_part(PumpPart::diffuser, {.scale = 0.001, .frame_count = 0}), InputError);
    try {
        make_pump_part(PumpPart::diffuser, {.scale = -2});
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(e.subject() == "synthetic:diffuser");
    }
}

TEST_CASE("pump part generation reports progress up to completion") {
    std::vector<double> seen;
    make_pump_part(PumpPart::rotor, {.scale = 0.01, .threads = 2}, [&](double f) { seen.push_back(f); });
    REQUIRE(seen.size() >= 5);
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.front() >= 0.0);
    CHECK(seen.back() == 1.0);
}

}  // namespace
}  // namespace cylacc
