#include "format/archive/section_kinds.h"

#include <array>
#include <cstdio>
#include <string>

#include "format/geometry/bvh_layout.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/periodic_fold.h"

namespace cylacc {
namespace {

using archive::ElementType;
using S = SectionStorage;
using K = SectionKind;
constexpr std::string_view kGrid = "format/geometry/grid_layout.h";
constexpr std::string_view kBvh = "format/geometry/bvh_layout.h";

static_assert(sizeof(AabbF) == 24);

// Keep in the order of schemas/ARCHIVE.md; ids never change meaning once released.
constexpr std::array kKinds = {
    SectionKindInfo{K::kMetadata, "metadata", ElementType::kU8, 1, S::kCold, false, true, "JSON, schemas/ARCHIVE.md"},
    SectionKindInfo{K::kPositions, "positions", ElementType::kF32, 12, S::kGpu, false, true, "format/geometry/cell_mesh.h"},
    SectionKindInfo{K::kHexes, "hexes", ElementType::kU32, 32, S::kGpu, false, true, "format/geometry/hex.h"},
    SectionKindInfo{K::kCellNeighbours, "cell_neighbours", ElementType::kU32, 24, S::kGpu, false, false, "format/geometry/cell_neighbours.h"},
    SectionKindInfo{K::kPeriodicTurns, "periodic_turns", ElementType::kRecord, sizeof(PeriodicTurn), S::kGpu, false, true, "format/geometry/periodic_fold.h"},
    SectionKindInfo{K::kPositionResiduals, "position_residuals", ElementType::kF32, 12, S::kGpu, false, true, "format/geometry/cell_mesh.h"},
    SectionKindInfo{K::kDoubleCells, "double_cells", ElementType::kU32, 4, S::kGpu, false, true, "format/geometry/cell_mesh.h"},
    SectionKindInfo{K::kCellAabbs, "cell_aabbs", ElementType::kRecord, sizeof(AabbF), S::kGpu, false, true, "schemas/ARCHIVE.md"},
    SectionKindInfo{K::kCellCylBoxes, "cell_cyl_boxes", ElementType::kRecord, 32, S::kGpu, false, true, "schemas/ARCHIVE.md"},
    SectionKindInfo{K::kFieldValues, "field_values", ElementType::kF32, 4, S::kAny, true, false, "schemas/ARCHIVE.md"},
    SectionKindInfo{K::kFieldNames, "field_names", ElementType::kU8, 1, S::kCold, false, false, "JSON, schemas/ARCHIVE.md"},
    SectionKindInfo{K::kFieldTuples, "field_tuples", ElementType::kF32, 4, S::kAny, true, false, "schemas/ARCHIVE.md"},
    SectionKindInfo{K::kFieldTupleNames, "field_tuple_names", ElementType::kU8, 1, S::kCold, false, false, "JSON, schemas/ARCHIVE.md"},
    SectionKindInfo{K::kCartGridHeader, "cart_grid_header", ElementType::kRecord, sizeof(GridHeader), S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCartGridTopCells, "cart_grid_top_cells", ElementType::kRecord, sizeof(GridTopCell), S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCartGridLeafRanges, "cart_grid_leaf_ranges", ElementType::kRecord, sizeof(GridLeaf), S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCartGridRefs, "cart_grid_refs", ElementType::kU32, 4, S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCylGridHeader, "cyl_grid_header", ElementType::kRecord, sizeof(GridHeader), S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCylGridTopCells, "cyl_grid_top_cells", ElementType::kRecord, sizeof(GridTopCell), S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCylGridLeafRanges, "cyl_grid_leaf_ranges", ElementType::kRecord, sizeof(GridLeaf), S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCylGridRefs, "cyl_grid_refs", ElementType::kU32, 4, S::kGpu, false, false, kGrid},
    SectionKindInfo{K::kCartBvhHeader, "cart_bvh_header", ElementType::kRecord, sizeof(BvhHeader), S::kGpu, false, false, kBvh},
    SectionKindInfo{K::kCartBvhNodes, "cart_bvh_nodes", ElementType::kRecord, sizeof(BvhNode), S::kGpu, false, false, kBvh},
    SectionKindInfo{K::kCartBvhLeafRefs, "cart_bvh_leaf_refs", ElementType::kU32, 4, S::kGpu, false, false, kBvh},
    SectionKindInfo{K::kCylBvhHeader, "cyl_bvh_header", ElementType::kRecord, sizeof(BvhHeader), S::kGpu, false, false, kBvh},
    SectionKindInfo{K::kCylBvhNodes, "cyl_bvh_nodes", ElementType::kRecord, sizeof(BvhNode), S::kGpu, false, false, kBvh},
    SectionKindInfo{K::kCylBvhLeafRefs, "cyl_bvh_leaf_refs", ElementType::kU32, 4, S::kGpu, false, false, kBvh},
    SectionKindInfo{K::kBoundarySurface, "boundary_surface", ElementType::kU8, 1, S::kCold, false, false, "format/archive/boundary_layout.h"},
    SectionKindInfo{K::kBakeMetadata, "bake_metadata", ElementType::kU8, 1, S::kCold, false, false, "JSON, schemas/ARCHIVE.md"},
};

}  // namespace

std::span<const SectionKindInfo> section_kinds() { return kKinds; }

std::optional<SectionKindInfo> find_section_kind(std::uint32_t kind) {
    for (const SectionKindInfo& info : kKinds)
        if (static_cast<std::uint32_t>(info.kind) == kind) return info;
    return std::nullopt;
}

std::string section_kind_name(std::uint32_t kind) {
    if (auto info = find_section_kind(kind)) return std::string(info->name);
    char text[32];
    std::snprintf(text, sizeof text, "kind 0x%04x", kind);
    return text;
}

}  // namespace cylacc
