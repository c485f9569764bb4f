#pragma once
// Which scalar of a stored field a render or a probe samples, one parser and one evaluation for
// cylacc-render, cylacc-probe and the Python module:
//
//   NAME              a scalar field; a vector's or tensor's magnitude
//   NAME:magnitude    Euclidean norm of a vector, Frobenius norm of a tensor
//   NAME:x|y|z        a vector's component; NAME:xx ... NAME:zz a tensor's
//   NAME:K            component K (0-based) of any field
//   NAME:radial|tangential|axial
//                     a vector's component along e_r, e_θ and e3 of the archive's axis frame,
//                     at the vertex (a point field) or at the cell's centroid (a cell field)
//
// A name holding ':' is taken whole when the archive has a field of that whole name.
//
// The scalar is evaluated per stored value, in double and rounded once to float: per vertex for
// a point field; per cell for a cell field, which is then either sampled as it is (piecewise
// constant, Interpolation::kCellConstant) or averaged to the vertices first: each vertex gets the
// mean over the cells that use it, component by component, ParaView's "Cell Data to Point Data"
// (vtkCellDataToPointData), the part is taken at the vertex, and it is interpolated like any
// point field. Vector values are stored in world coordinates, as
// the input held them; the axis-frame components rotate them at evaluation.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "format/archive/scene_archive.h"
#include "format/geometry/interpolation.h"

namespace cylacc {

enum class FieldPart : std::uint8_t { kDefault, kMagnitude, kComponent, kRadial, kTangential, kAxial };

struct FieldSpec {
    std::string name;   // the stored field
    FieldPart part = FieldPart::kDefault;
    std::uint32_t component = 0;  // with kComponent
    std::string suffix;  // as written after ':' ("x", "radial"); empty for kDefault
};

// Splits "U:x" into name and part; throws InputError(option, ...) on an unknown part.
FieldSpec parse_field_spec(std::string_view text, const std::string& option = "--field");

// `spec` resolved against the archive: the field it names exists and the part suits its
// components (InputError(option, ...) naming the choices otherwise). A ':' inside a stored name
// wins over a part.
FieldSpec resolve_field_spec(const SceneArchive& archive, std::string_view text, const std::string& option = "--field");

// "U:x", "U (magnitude)" for a vector's default, "p" for a scalar: what reports and legends show.
std::string field_spec_label(const FieldNameEntry& field, const FieldSpec& spec);

// The spec's scalar of one stored frame `values` of `field`: one float per stored value (vertex
// or cell). The mesh gives the positions for the axis-frame components.
std::vector<float> field_spec_scalars(const CellMeshView& mesh, const FieldNameEntry& field, const FieldSpec& spec,
                                      std::span<const float> values);

// Each vertex's mean over the cells that use it, component by component (`components` values
// per cell, adjacent), summed in double and rounded once: vtkCellDataToPointData's average.
std::vector<float> average_cells_to_vertices(const CellMeshView& mesh, std::span<const float> cell_values,
                                             std::uint32_t components = 1);

// A field frame ready to sample: the archive's mapping for a stored point scalar (no copy), else
// the evaluated scalars it owns. `per_cell` (one value per cell) with Interpolation::kCellConstant
// only; otherwise one value per vertex.
//
// In an N-fold periodic archive (SceneArchive::periodic_turns) copy k's vectors are the sector's
// turned by k·2π/N: a scalar, a magnitude and the radial, tangential and axial parts are the same
// in every copy, but a world component x, y or z is not. For those, value_k = value +
// (cos kα − 1)·turn_cos_part + sin kα·turn_sin_part, each interpolated like the value (all three
// are linear in the vector); both parts are empty where the value does not depend on the copy.
struct SampledField {
    std::string label;   // field_spec_label
    bool per_cell = false;
    std::span<const float> mapped;
    std::vector<float> owned;
    std::vector<float> turn_cos_part, turn_sin_part;
    bool turns_with_copy() const { return !turn_cos_part.empty(); }
    std::span<const float> values() const { return owned.empty() ? mapped : std::span<const float>(owned); }
};

// Throws InputError("--interpolation", ...) when `interpolation` is kCellConstant and the field
// is a point field (it has no cell values), and InputError("--field", ...) for a tensor's
// component in a periodic archive (turned as R·T·Rᵀ, which no path evaluates: use its magnitude).
SampledField sample_field(const SceneArchive& archive, const FieldNameEntry& field, const FieldSpec& spec,
                          std::uint32_t frame, Interpolation interpolation);
// The same without the turn parts: the values as the stored sector holds them.
SampledField sample_field_of_sector(const SceneArchive& archive, const FieldNameEntry& field, const FieldSpec& spec,
                                    std::uint32_t frame, Interpolation interpolation);

}  // namespace cylacc
