#pragma once
// The registry of section kinds: what each kind of section holds, its element type and stride,
// and how it may be stored. schemas/ARCHIVE.md lists the same table (section "Section kinds");
// tests/format/archive_layout_test.cpp keeps the two equal. The container only checks shape
// (element type, stride, storage); what the bytes mean is checked by the content pass.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "format/archive/archive_layout.h"

namespace cylacc {

enum class SectionKind : std::uint32_t {
    kMetadata = 0x0001,         // axis frame and archive description, JSON
    kPositions = 0x0010,        // float32 x,y,z per vertex, in the axis frame
    kHexes = 0x0011,            // 8 u32 vertex indices per cell, VTK order
    kCellNeighbours = 0x0012,   // 6 u32 per cell: the cell across each face (format/geometry/cell_neighbours.h)
    kPeriodicTurns = 0x0013,    // one turn per copy of an N-fold periodic sector (format/geometry/periodic_fold.h); 1.3
    kPositionResiduals = 0x0014,  // float32 x,y,z per vertex: position − (float)position, two-float positions; 1.4
    kDoubleCells = 0x0015,      // u32 words, a bit per cell: the cells of two-float positions located in double; 1.5
    kCellAabbs = 0x0020,        // per cell: Cartesian box, float32 lo[3], hi[3]
    kCellCylBoxes = 0x0021,     // per box: cylindrical box, cell index, flags; seam cells twice
    kFieldValues = 0x0030,      // float32 per vertex of one (field, frame)
    kFieldNames = 0x0031,       // JSON table of field ids, names, frames
    kFieldTuples = 0x0032,      // float32 per vertex or cell, components adjacent, of one (field, frame); 1.2
    kFieldTupleNames = 0x0033,  // JSON table of those fields: association, components, frames; 1.2
    kCartGridHeader = 0x0100,
    kCartGridTopCells = 0x0101,
    kCartGridLeafRanges = 0x0102,
    kCartGridRefs = 0x0103,
    kCylGridHeader = 0x0110,
    kCylGridTopCells = 0x0111,
    kCylGridLeafRanges = 0x0112,
    kCylGridRefs = 0x0113,
    kCartBvhHeader = 0x0120,
    kCartBvhNodes = 0x0121,
    kCartBvhLeafRefs = 0x0122,
    kCylBvhHeader = 0x0130,
    kCylBvhNodes = 0x0131,
    kCylBvhLeafRefs = 0x0132,
    kBoundarySurface = 0x0200,  // cold: boundary triangles for display
    kBakeMetadata = 0x0300,     // tool version, input, parameters, JSON
};

// Where a kind's bytes may live.
enum class SectionStorage : std::uint8_t {
    kGpu,   // always uncompressed and GPU-bindable: mapped in place
    kCold,  // never bound on the GPU; zstd or none
    kAny,   // GPU-bindable when uncompressed (a rendered frame), zstd when cold
};

struct SectionKindInfo {
    SectionKind kind;
    std::string_view name;
    archive::ElementType element_type;
    std::uint32_t stride;         // bytes per element; for records sizeof the struct in `layout`
    SectionStorage storage;
    bool per_field_frame;         // frame_id and field_id meaningful; otherwise both must be 0
    bool required;                // the flag a writer sets: readers without the kind must refuse
    std::string_view layout;      // where the element layout is defined
};

std::span<const SectionKindInfo> section_kinds();
// nullopt for a kind this build does not know (see the version policy in schemas/ARCHIVE.md).
std::optional<SectionKindInfo> find_section_kind(std::uint32_t kind);
// "positions", or "kind 0x1234" for an unknown kind.
std::string section_kind_name(std::uint32_t kind);

}  // namespace cylacc
