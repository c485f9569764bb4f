// The exact and oracle passes on a small baked archive, and their codes against the spec.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "preprocess/validate/archive_validator.h"
#include "preprocess/validate/validate_codes.h"
#include "tests/bake/bake_test_support.h"
#include "tests/format/spec_tables.h"

using namespace cylacc;
using namespace cylacc::test;


TEST_CASE("exact and oracle codes match the spec table") {
    check_codes("ExactOracleCodes", exact_oracle_finding_codes());
}

TEST_CASE("the report's details count the sections of the table as the header's section_count says") {
    const std::vector<std::byte> bytes = read_bytes(baked("full"));
    std::uint32_t section_count = 0;  // header offset 48, little-endian (schemas/ARCHIVE.md)
    for (int i = 3; i >= 0; --i) section_count = section_count << 8 | std::to_integer<std::uint32_t>(bytes.at(48 + i));
    REQUIRE(section_count > 0);
    const ValidateResult r = validate_scene_archive(baked("full"), {});
    CHECK(r.ok());
    CHECK(r.details["sections"] == section_count);
    CHECK(r.to_json()["details"]["sections"] == section_count);

    const auto truncated = test_dir() / "header-only-half.cylacc";
    write_bytes(truncated, std::span(bytes).first(128));
    const ValidateResult no_table = validate_scene_archive(truncated, {});
    CHECK_FALSE(no_table.ok());
    CHECK_FALSE(no_table.details.contains("sections"));
}

TEST_CASE("the exact pass finds no violation in a baked archive and reports its sample") {
    ValidateConfig config;
    config.exact = true;
    const ValidateResult all = validate_scene_archive(baked("full"), config);
    INFO(all.to_text());
    CHECK(all.ok());
    CHECK(all.report.passes().back() == "exact");
    CHECK(all.details["exact"]["violations"] == 0);
    CHECK(all.details["exact"]["cells_checked"] == all.details["exact"]["cells"]);
    CHECK_FALSE(all.report.has("X002"));
    config.exact_max_cells = 100;
    const ValidateResult sample = validate_scene_archive(baked("full"), config);
    CHECK(sample.report.has("X002"));
    CHECK(sample.details["exact"]["cells_checked"] == 100);
}

TEST_CASE("the oracle pass agrees with every stored structure and times them") {
    ValidateConfig config;
    config.oracle_points = 2000;
    const ValidateResult r = validate_scene_archive(baked("full"), config);
    INFO(r.to_text());
    CHECK(r.ok());
    // The four structures, then coherent location over each (the bake stores cell_neighbours).
    REQUIRE(r.details["oracle"]["structures"].size() == 8);
    CHECK(r.details["oracle"]["structures"][7]["structure"] == "cyl-bvh+walk");
    for (const auto& s : r.details["oracle"]["structures"]) {
        INFO(s["structure"]);
        CHECK(s["cell_mismatches"] == 0);
        CHECK(s["surface_mismatches"] == 0);
        CHECK(s["queries_per_second"].get<double>() > 0);
    }
    config.structure = StructureKind::cyl_bvh;
    const ValidateResult one = validate_scene_archive(baked("full"), config);
    REQUIRE(one.details["oracle"]["structures"].size() == 2);
    CHECK(one.details["oracle"]["structures"][1]["structure"] == "cyl-bvh+walk");
}

TEST_CASE("the oracle pass refuses a structure the archive lacks: O006") {
    BakeConfig bake;
    bake.structures = {StructureKind::cart_grid};
    bake.frames = std::vector<std::size_t>{0};
    ValidateConfig config;
    config.oracle_points = 100;
    config.structure = StructureKind::cyl_bvh;
    const ValidateResult r = validate_scene_archive(baked("cart-grid-only", bake), config);
    CHECK(r.report.has("O006"));
    CHECK_FALSE(r.ok());
}

TEST_CASE("the container-only run reads the header and table and nothing else") {
    ValidateConfig config;
    config.container_only = true;
    const ValidateResult r = validate_scene_archive(baked("full"), config);
    CHECK(r.ok());
    CHECK(r.report.passes() == std::vector<std::string>{"container"});
}
