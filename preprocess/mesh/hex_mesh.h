#pragma once
// The in-memory mesh every importer produces and every bake step consumes.
//
// Geometry is shared by all time steps (as in the pump data: 80 frames, one topology), so a
// mesh is one vertex array, one hexahedron array, and per-vertex scalar fields that each hold
// a number of frames. Frames are produced on demand through Field::read so that an 80-frame
// field of a multi-million-vertex mesh never has to sit in memory at once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/hex.h"
#include "format/geometry/vec3.h"

namespace cylacc {

// Where a field's values sit: at the mesh vertices (interpolated inside a cell), or one per
// cell, as finite-volume solvers store them (constant inside the cell, or averaged to the
// vertices at render time).
enum class FieldCentre : std::uint8_t { vertex = 0, cell = 1 };

struct Field {
    std::string name;
    std::size_t frame_count = 0;
    // Writes frame `frame` (< frame_count) into `out`, which has value_count() slots: one per
    // mesh vertex (or cell), times `components`, the components of one value side by side
    // (x, y, z of a vector; a tensor's nine in row order).
    // Throws InputError if the data cannot be produced (a frame file went missing, say).
    std::function<void(std::size_t frame, std::span<float> out)> read;
    FieldCentre centre = FieldCentre::vertex;
    std::uint32_t components = 1;  // 1 scalar, 3 vector, 6 symmetric tensor, 9 tensor

    // Floats in one frame of this field on a mesh of `vertex_count` vertices, `cell_count` cells.
    std::size_t value_count(std::size_t vertex_count, std::size_t cell_count) const {
        return (centre == FieldCentre::cell ? cell_count : vertex_count) * components;
    }
    std::vector<float> frame(std::size_t k, std::size_t vertex_count, std::size_t cell_count = 0) const {
        std::vector<float> values(value_count(vertex_count, cell_count));
        read(k, values);
        return values;
    }
};

// VTK cell type ids the importers know by name (vtkCellType.h).
enum VtkCellType : int {
    kVtkVertex = 1, kVtkLine = 3, kVtkTriangle = 5, kVtkQuad = 9, kVtkTetra = 10,
    kVtkVoxel = 11, kVtkHexahedron = 12, kVtkWedge = 13, kVtkPyramid = 14,
};

// A periodic connection a mesh declares, as its source states it: a CGNS zone's GridConnectivity
// with a Periodic_t property, or a synthetic passage part (connection "passage", the zone its
// own donor). The rotation about `rotation_centre` by `rotation_angle` (one angle per axis, in
// the file's angle unit, radians unless it says otherwise; the synthetic parts' are radians)
// and the translation carry the zone's interface onto its donor's.
struct DeclaredPeriodicity {
    std::string zone, connection, donor;
    std::array<double, 3> rotation_centre{}, rotation_angle{}, translation{};
};

// An array a reader saw and did not turn into a field, and why ("integer cell ids", "4
// components"): the bake lists them, so that nothing in the input is dropped silently.
struct SkippedArray {
    std::string name;
    std::string reason;
    friend bool operator==(const SkippedArray&, const SkippedArray&) = default;
};

struct HexMesh {
    std::string name;                  // "rotor", or the input file's stem
    std::vector<Vec3d> vertices;       // world coordinates, double
    std::vector<Hex> hexes;            // indices into `vertices`
    std::vector<Field> fields;         // vertex and cell fields, scalars and vectors
    std::vector<double> frame_times;   // one per frame when the input is a time series; may be empty

    // Cells the importer saw, by VTK type id, before any --skip-non-hex filtering.
    // VTK_VOXEL cells are counted under 11 and appear in `hexes` reordered.
    std::map<int, std::size_t> input_cell_types;
    std::size_t skipped_cells = 0;     // non-hexahedral cells dropped by --skip-non-hex
    // As declared: reported by the dry run and the bake, and what rotational periodicity
    // folds θ by at locate and render time, so one period stands for the whole wheel.
    std::vector<DeclaredPeriodicity> periodicity;
    std::vector<SkippedArray> skipped_arrays;  // input arrays not read as fields

    const Field* find_field(const std::string& field_name) const {
        for (const Field& f : fields)
            if (f.name == field_name) return &f;
        return nullptr;
    }
};

// Throws InputError(subject, ...) unless every coordinate is finite, every index is in range,
// every field has the same frame count, and the mesh has at least one cell.
void check_mesh(const HexMesh& mesh, const std::string& subject);

}  // namespace cylacc
