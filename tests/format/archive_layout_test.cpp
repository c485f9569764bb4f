// Pins format/archive/archive_layout.h, format/archive/section_kinds.* and the codes of format/archive/archive_validate.*
// to the tables of schemas/ARCHIVE.md, which the test reads and parses: the spec is the source,
// and a layout, kind or code that drifts from it fails here with the row that differs.
#include <catch2/catch.hpp>

#include <cstddef>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "format/archive/archive_layout.h"
#include "format/archive/archive_validate.h"
#include "format/geometry/cell_bounds.h"
#include "format/archive/section_kinds.h"
#include "tests/format/spec_tables.h"

using namespace cylacc;

using test::check_codes;
using test::check_layout;
using test::spec_table;
using Row = test::SpecRow;
#define FIELD CYLACC_SPEC_FIELD

TEST_CASE("header layout matches the spec table") {
    using H = archive::ArchiveHeader;
    check_layout("ArchiveHeader",
                 {FIELD(H, magic), FIELD(H, major), FIELD(H, minor), FIELD(H, section_entry_size),
                  FIELD(H, required_features), FIELD(H, optional_features), FIELD(H, file_size),
                  FIELD(H, section_table_offset), FIELD(H, section_count), FIELD(H, reserved0),
                  FIELD(H, axis_origin), FIELD(H, axis_e1), FIELD(H, axis_e2), FIELD(H, axis_e3),
                  FIELD(H, table_checksum), FIELD(H, reserved1), FIELD(H, header_checksum)},
                 sizeof(H));
}

TEST_CASE("section entry layout matches the spec table") {
    using E = archive::SectionEntry;
    check_layout("SectionEntry",
                 {FIELD(E, kind), FIELD(E, flags), FIELD(E, codec), FIELD(E, element_type), FIELD(E, stride),
                  FIELD(E, frame_id), FIELD(E, field_id), FIELD(E, reserved0), FIELD(E, count), FIELD(E, offset),
                  FIELD(E, stored_size), FIELD(E, uncompressed_size), FIELD(E, checksum), FIELD(E, reserved1)},
                 sizeof(E));
}

TEST_CASE("cell AABB record matches the spec table") {
    check_layout("CellAabb", {FIELD(AabbF, lo), FIELD(AabbF, hi)}, sizeof(AabbF));
}

TEST_CASE("element types match the spec table") {
    const auto rows = spec_table("ElementType");
    CHECK(rows.size() == 8);
    for (const Row& row : rows) {
        const auto value = static_cast<std::uint8_t>(std::stoul(row.at(0)));
        INFO("element type " << row.at(1));
        CHECK(archive::element_type_name(value) == row.at(1));
        CHECK(archive::element_type_size(value) == std::stoul(row.at(2)));
    }
}

TEST_CASE("section kind registry matches the spec table") {
    const auto rows = spec_table("SectionKinds");
    const auto kinds = section_kinds();
    REQUIRE(rows.size() == kinds.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Row& row = rows[i];
        const SectionKindInfo& k = kinds[i];
        INFO("kind " << row.at(1));
        CHECK(std::stoul(row.at(0), nullptr, 16) == static_cast<std::uint32_t>(k.kind));
        CHECK(row.at(1) == k.name);
        CHECK(row.at(2) == archive::element_type_name(static_cast<std::uint8_t>(k.element_type)));
        CHECK(std::stoul(row.at(3)) == k.stride);
        const char* storage = k.storage == SectionStorage::kGpu ? "gpu" : k.storage == SectionStorage::kCold ? "cold" : "any";
        CHECK(row.at(4) == storage);
        CHECK(row.at(5) == (k.per_field_frame ? "yes" : "no"));
        CHECK(row.at(6) == (k.required ? "yes" : "no"));
        const bool names_header = std::string(k.layout).find(".h") != std::string::npos;
        CHECK((!names_header || row.at(7).find(std::string(k.layout)) != std::string::npos));
    }
}

TEST_CASE("validation codes match the spec table") {
    check_codes("ValidationCodes", archive_finding_codes());
}

TEST_CASE("magic and version constants match the spec") {
    const auto rows = spec_table("ArchiveHeader");
    CHECK(rows.at(0).at(4).rfind("89 43 59 4C 0D 0A 1A 0A", 0) == 0);
    const std::array<std::uint8_t, 8> expected = {0x89, 0x43, 0x59, 0x4C, 0x0D, 0x0A, 0x1A, 0x0A};
    CHECK(archive::kMagic == expected);
    CHECK(rows.at(1).at(4) == "major version, " + std::to_string(archive::kMajorVersion));
    CHECK(rows.at(2).at(4) == "minor version, " + std::to_string(archive::kMinorVersion));
}
