#pragma once
// The records of the content sections that have no layout header of their own (the structures
// have format/geometry/grid_layout.h and format/geometry/bvh_layout.h, the boundary surface
// format/archive/boundary_layout.h). schemas/ARCHIVE.md draws the same tables ("Cell bounds");
// tests/bake/content_layout_test.cpp compares them field by field.
//
//   cell_aabbs      AabbF[cells]            (24 B: lo.xyz, hi.xyz)
//   cell_cyl_boxes  CellCylBoxRecord[boxes] (32 B, two 16-byte rows)
//     row 0  r_min  r_max  theta_min  theta_max
//     row 1  h_min  h_max  cell (u32) flags (u32)
//   field_names, field_tuple_names  JSON (FieldNameEntry below is their parsed form, not a byte layout)
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "format/geometry/cell_bounds.h"

namespace cylacc {

// One cylindrical box of one cell. A cell crossing the θ seam has two with the same `cell`;
// every other cell has one; records are in ascending `cell` order, so box k of the archive is
// found without a search, and a cell's boxes are adjacent.
struct CellCylBoxRecord {
    CylBoxF box;
    std::uint32_t cell = 0;
    std::uint32_t flags = 0;  // CellFlags; bits 4 to 31 reserved, zero
    friend bool operator==(const CellCylBoxRecord&, const CellCylBoxRecord&) = default;
};
static_assert(sizeof(CylBoxF) == 24);
static_assert(sizeof(CellCylBoxRecord) == 32);
static_assert(offsetof(CellCylBoxRecord, box) == 0);
static_assert(offsetof(CellCylBoxRecord, cell) == 24);
static_assert(offsetof(CellCylBoxRecord, flags) == 28);
static_assert(sizeof(AabbF) == 24);

// The component counts a field may have: scalar, vector (x, y, z), symmetric tensor (VTK's order:
// xx, yy, zz, xy, yz, xz) and full tensor (row order: xx, xy, xz, yx, ..., zz).
inline constexpr std::uint32_t kFieldComponentCounts[] = {1, 3, 6, 9};

inline constexpr std::uint32_t kKnownCellFlags = kCellOnAxis | kCellCrossesSeam | kCellInverted | kCellDegenerate;

struct FieldFrame {
    std::uint32_t id = 0;  // the frame_id of its field_values section: the input's frame number
    double time = 0;       // the input's time value of the frame, or the frame number
    friend bool operator==(const FieldFrame&, const FieldFrame&) = default;
};
// One element of the field_names or field_tuple_names JSON array: field id = position in its array.
struct FieldNameEntry {
    std::string name;
    // "point": one value per vertex (the only association of field_names); "cell": one per cell,
    // as finite-volume solvers store them (field_tuple_names only).
    std::string association = "point";
    std::vector<FieldFrame> frames;   // ascending id
    std::uint32_t components = 1;     // 1 scalar, 3 vector, 6 symmetric tensor, 9 tensor (kFieldComponentCounts)
    bool per_cell() const { return association == "cell"; }
    friend bool operator==(const FieldNameEntry&, const FieldNameEntry&) = default;
};

}  // namespace cylacc
