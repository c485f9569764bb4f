#pragma once
// The four acceleration structures by name, as the command lines, the scene file and the
// archive reader know them, and the section kinds each one is stored in.
#include <cstdint>
#include <optional>
#include <string_view>

#include "format/grid_layout.h"  // StructureSpace
#include "format/section_kinds.h"

namespace cylacc {

enum class StructureKind { cart_grid, cyl_grid, cart_bvh, cyl_bvh };
inline constexpr StructureKind kAllStructures[] = {StructureKind::cart_grid, StructureKind::cyl_grid,
                                                   StructureKind::cart_bvh, StructureKind::cyl_bvh};

// "cart-grid", "cyl-grid", "cart-bvh", "cyl-bvh": the names of --structures and of scene files.
constexpr const char* structure_name(StructureKind kind) {
    switch (kind) {
    case StructureKind::cart_grid: return "cart-grid";
    case StructureKind::cyl_grid: return "cyl-grid";
    case StructureKind::cart_bvh: return "cart-bvh";
    case StructureKind::cyl_bvh: return "cyl-bvh";
    }
    return "?";
}

inline std::optional<StructureKind> parse_structure_name(std::string_view name) {
    for (StructureKind k : kAllStructures)
        if (name == structure_name(k)) return k;
    return std::nullopt;
}

constexpr bool is_grid(StructureKind kind) {
    return kind == StructureKind::cart_grid || kind == StructureKind::cyl_grid;
}

constexpr StructureSpace structure_space(StructureKind kind) {
    return kind == StructureKind::cart_grid || kind == StructureKind::cart_bvh ? StructureSpace::kCartesian
                                                                               : StructureSpace::kCylindrical;
}

// The sections of one structure, in the order a writer adds them. Grids use all four
// (header, top cells, leaf ranges, refs); BVHs the first three (header, nodes, leaf refs).
struct StructureSections {
    SectionKind header;
    SectionKind nodes;   // grid: top cells; BVH: nodes
    SectionKind ranges;  // grid: leaf ranges; BVH: leaf refs
    std::optional<SectionKind> refs;  // grid only
};

constexpr StructureSections structure_sections(StructureKind kind) {
    using K = SectionKind;
    switch (kind) {
    case StructureKind::cart_grid: return {K::kCartGridHeader, K::kCartGridTopCells, K::kCartGridLeafRanges, K::kCartGridRefs};
    case StructureKind::cyl_grid: return {K::kCylGridHeader, K::kCylGridTopCells, K::kCylGridLeafRanges, K::kCylGridRefs};
    case StructureKind::cart_bvh: return {K::kCartBvhHeader, K::kCartBvhNodes, K::kCartBvhLeafRefs, std::nullopt};
    case StructureKind::cyl_bvh: return {K::kCylBvhHeader, K::kCylBvhNodes, K::kCylBvhLeafRefs, std::nullopt};
    }
    return {K::kCartGridHeader, K::kCartGridTopCells, K::kCartGridLeafRanges, K::kCartGridRefs};
}

}  // namespace cylacc
