#pragma once
// The four acceleration structures, one row each in kStructureTable: every spelling of a
// structure's name, its space, its family and the sections it is stored in are read from that
// row, so that a new kind is one new row (and its builder in preprocess/structures/).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "format/geometry/grid_layout.h"  // StructureSpace
#include "format/archive/section_kinds.h"

namespace cylacc {

enum class StructureKind { cart_grid, cyl_grid, cart_bvh, cyl_bvh };
enum class StructureFamily { kGrid, kBvh };

// The sections of one structure, in the order a writer adds them. Grids use all four
// (header, top cells, leaf ranges, refs); BVHs the first three (header, nodes, leaf refs).
struct StructureSections {
    SectionKind header;
    SectionKind nodes;   // grid: top cells; BVH: nodes
    SectionKind ranges;  // grid: leaf ranges; BVH: leaf refs
    std::optional<SectionKind> refs;  // grid only
};

struct StructureInfo {
    StructureKind kind;
    // "cart-grid": --structures, scene files, the archive metadata and every tool's report.
    const char* name;
    // "cartesian_grid": the paper's rows (cylacc-bake --stats, the bake metadata, benchmarks).
    const char* key;
    // "cartesian grid": prose, and the labels of the tests.
    const char* title;
    StructureSpace space;
    StructureFamily family;
    StructureSections sections;
};

inline constexpr StructureInfo kStructureTable[] = {
    {StructureKind::cart_grid, "cart-grid", "cartesian_grid", "cartesian grid", StructureSpace::kCartesian,
     StructureFamily::kGrid,
     {SectionKind::kCartGridHeader, SectionKind::kCartGridTopCells, SectionKind::kCartGridLeafRanges,
      SectionKind::kCartGridRefs}},
    {StructureKind::cyl_grid, "cyl-grid", "cylindrical_grid", "cylindrical grid", StructureSpace::kCylindrical,
     StructureFamily::kGrid,
     {SectionKind::kCylGridHeader, SectionKind::kCylGridTopCells, SectionKind::kCylGridLeafRanges,
      SectionKind::kCylGridRefs}},
    {StructureKind::cart_bvh, "cart-bvh", "cartesian_bvh", "cartesian bvh", StructureSpace::kCartesian,
     StructureFamily::kBvh,
     {SectionKind::kCartBvhHeader, SectionKind::kCartBvhNodes, SectionKind::kCartBvhLeafRefs, std::nullopt}},
    {StructureKind::cyl_bvh, "cyl-bvh", "cylindrical_bvh", "cylindrical bvh", StructureSpace::kCylindrical,
     StructureFamily::kBvh,
     {SectionKind::kCylBvhHeader, SectionKind::kCylBvhNodes, SectionKind::kCylBvhLeafRefs, std::nullopt}},
};

// Every kind, in the table's order: the order structures are built, stored and reported in.
inline constexpr auto kAllStructures = [] {
    std::array<StructureKind, std::size(kStructureTable)> kinds{};
    for (std::size_t i = 0; i < kinds.size(); ++i) kinds[i] = kStructureTable[i].kind;
    return kinds;
}();

constexpr const StructureInfo& structure_info(StructureKind kind) {
    return kStructureTable[static_cast<std::size_t>(kind)];
}
static_assert([] {
    for (std::size_t i = 0; i < std::size(kStructureTable); ++i)
        if (static_cast<std::size_t>(kStructureTable[i].kind) != i) return false;
    return true;
}(), "kStructureTable is indexed by StructureKind");

constexpr const char* structure_name(StructureKind kind) { return structure_info(kind).name; }
constexpr const char* structure_key(StructureKind kind) { return structure_info(kind).key; }
constexpr bool is_grid(StructureKind kind) { return structure_info(kind).family == StructureFamily::kGrid; }
constexpr StructureSpace structure_space(StructureKind kind) { return structure_info(kind).space; }
constexpr StructureSections structure_sections(StructureKind kind) { return structure_info(kind).sections; }

// The kind of the given space and family (a stored header's space and whether it is a grid).
constexpr StructureKind structure_kind(StructureSpace space, StructureFamily family) {
    for (const StructureInfo& row : kStructureTable)
        if (row.space == space && row.family == family) return row.kind;
    return StructureKind::cart_grid;
}

// "cartesian" or "cylindrical".
constexpr const char* structure_space_name(StructureSpace space) {
    return space == StructureSpace::kCylindrical ? "cylindrical" : "cartesian";
}

// The kind whose name (or, for the second, key) is `text`.
inline std::optional<StructureKind> parse_structure_name(std::string_view text) {
    for (const StructureInfo& row : kStructureTable)
        if (text == row.name) return row.kind;
    return std::nullopt;
}
inline std::optional<StructureKind> parse_structure_key(std::string_view text) {
    for (const StructureInfo& row : kStructureTable)
        if (text == row.key) return row.kind;
    return std::nullopt;
}

// The names for help texts and error messages: "cart-grid, cyl-grid, cart-bvh" + `last` +
// "cyl-bvh", with `last` " or " or ", ".
inline std::string structure_names(std::string_view last) {
    std::string out;
    for (std::size_t i = 0; i < std::size(kStructureTable); ++i) {
        if (i != 0) out += i + 1 == std::size(kStructureTable) ? last : std::string_view(", ");
        out += kStructureTable[i].name;
    }
    return out;
}

}  // namespace cylacc
