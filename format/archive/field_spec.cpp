#include "format/archive/field_spec.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "format/common/error.h"

namespace cylacc {
namespace {

struct PartName {
    std::string_view name;
    FieldPart part;
    std::uint32_t components;  // the component count it applies to; 0: any
    std::uint32_t component;
};

// Symmetric tensors in VTK's order (xx, yy, zz, xy, yz, xz), full tensors in row order.
constexpr PartName kParts[] = {
    {"magnitude", FieldPart::kMagnitude, 0, 0},
    {"radial", FieldPart::kRadial, 3, 0},   {"tangential", FieldPart::kTangential, 3, 0},
    {"axial", FieldPart::kAxial, 3, 0},
    {"x", FieldPart::kComponent, 3, 0},     {"y", FieldPart::kComponent, 3, 1},
    {"z", FieldPart::kComponent, 3, 2},
    {"xx", FieldPart::kComponent, 9, 0},    {"xy", FieldPart::kComponent, 9, 1},
    {"xz", FieldPart::kComponent, 9, 2},    {"yx", FieldPart::kComponent, 9, 3},
    {"yy", FieldPart::kComponent, 9, 4},    {"yz", FieldPart::kComponent, 9, 5},
    {"zx", FieldPart::kComponent, 9, 6},    {"zy", FieldPart::kComponent, 9, 7},
    {"zz", FieldPart::kComponent, 9, 8},
    {"xx", FieldPart::kComponent, 6, 0},    {"yy", FieldPart::kComponent, 6, 1},
    {"zz", FieldPart::kComponent, 6, 2},    {"xy", FieldPart::kComponent, 6, 3},
    {"yz", FieldPart::kComponent, 6, 4},    {"xz", FieldPart::kComponent, 6, 5},
};

bool is_index(std::string_view s) {
    return !s.empty() && s.size() <= 2 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool known_suffix(std::string_view s) {
    return is_index(s) || std::any_of(std::begin(kParts), std::end(kParts), [&](const PartName& p) { return p.name == s; });
}

std::string choices(std::uint32_t components) {
    if (components == 1) return "a scalar field takes no part";
    std::string out = "magnitude, 0-" + std::to_string(components - 1);
    for (const PartName& p : kParts)
        if (p.components == components) out += ", " + std::string(p.name);
    return out;
}

// The unit vectors e_r, e_θ of the axis frame at axis-frame position q, in world coordinates.
std::array<Vec3d, 2> radial_basis(const AxisFrame& frame, const Vec3d& q) {
    const double theta = std::atan2(q.y, q.x);  // 0 on the axis itself
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * frame.e1 + s * frame.e2, -s * frame.e1 + c * frame.e2};
}

}  // namespace

FieldSpec parse_field_spec(std::string_view text, const std::string& option) {
    FieldSpec spec;
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) {
        spec.name = std::string(text);
    } else {
        spec.name = std::string(text.substr(0, colon));
        spec.suffix = std::string(text.substr(colon + 1));
        if (!known_suffix(spec.suffix))
            throw InputError(option, "unknown field part '" + spec.suffix + "' in '" + std::string(text) +
                                         "' (magnitude, x, y, z, radial, tangential, axial, xx ... zz or a component number)");
        if (spec.suffix == "magnitude") spec.part = FieldPart::kMagnitude;
        else if (spec.suffix == "radial") spec.part = FieldPart::kRadial;
        else if (spec.suffix == "tangential") spec.part = FieldPart::kTangential;
        else if (spec.suffix == "axial") spec.part = FieldPart::kAxial;
        else spec.part = FieldPart::kComponent;  // the component number needs the field's count
        if (is_index(spec.suffix)) spec.component = static_cast<std::uint32_t>(std::stoul(spec.suffix));
    }
    if (spec.name.empty()) throw InputError(option, "'" + std::string(text) + "' names no field");
    return spec;
}

FieldSpec resolve_field_spec(const SceneArchive& archive, std::string_view text, const std::string& option) {
    for (const FieldNameEntry& f : archive.fields())
        if (f.name == text) return FieldSpec{f.name, FieldPart::kDefault, 0, {}};
    FieldSpec spec = parse_field_spec(text, option);
    const FieldNameEntry* field = nullptr;
    std::string names;
    for (const FieldNameEntry& f : archive.fields()) {
        if (f.name == spec.name) field = &f;
        names += (names.empty() ? "" : ", ") + f.name;
    }
    if (!field)
        throw InputError(option, "the archive has no field '" + spec.name + "'; it has " +
                                     (names.empty() ? std::string("no fields") : names));
    const std::uint32_t n = field->components;
    if (spec.part == FieldPart::kDefault) return spec;
    const auto refuse = [&] {
        throw InputError(option, "field '" + spec.name + "' has " + std::to_string(n) + " component" +
                                     (n == 1 ? "" : "s") + "; '" + spec.suffix + "' is not one of its parts (" +
                                     choices(n) + ")");
    };
    if (n == 1) refuse();
    if (spec.part == FieldPart::kComponent && !is_index(spec.suffix)) {
        const auto it = std::find_if(std::begin(kParts), std::end(kParts),
                                     [&](const PartName& p) { return p.name == spec.suffix && p.components == n; });
        if (it == std::end(kParts)) refuse();
        spec.component = it->component;
    }
    if (spec.part == FieldPart::kComponent && spec.component >= n) refuse();
    if ((spec.part == FieldPart::kRadial || spec.part == FieldPart::kTangential || spec.part == FieldPart::kAxial) &&
        n != 3)
        refuse();
    return spec;
}

std::string field_spec_label(const FieldNameEntry& field, const FieldSpec& spec) {
    if (spec.part == FieldPart::kDefault) return field.components == 1 ? field.name : field.name + " (magnitude)";
    return field.name + ":" + spec.suffix;
}

std::vector<float> field_spec_scalars(const CellMeshView& mesh, const FieldNameEntry& field, const FieldSpec& spec,
                                      std::span<const float> values) {
    const std::size_t n = field.components;
    const std::size_t count = values.size() / n;
    std::vector<float> out(count);
    const bool symmetric = n == 6;  // off-diagonal entries stand for two
    const auto position = [&](std::size_t i) -> Vec3d {
        if (!field.per_cell()) {
            const Vec3f& p = mesh.positions[i];
            return {p.x, p.y, p.z};
        }
        Vec3d c{0, 0, 0};
        for (std::uint32_t v : mesh.hexes[i]) {
            const Vec3f& p = mesh.positions[v];
            c = c + Vec3d{p.x, p.y, p.z};
        }
        return (1.0 / 8.0) * c;
    };
    for (std::size_t i = 0; i < count; ++i) {
        const float* v = values.data() + i * n;
        double s = 0;
        switch (spec.part) {
        case FieldPart::kDefault:
        case FieldPart::kMagnitude:
            if (n == 1) {
                s = v[0];
                break;
            }
            for (std::size_t k = 0; k < n; ++k) s += (symmetric && k >= 3 ? 2.0 : 1.0) * double(v[k]) * double(v[k]);
            s = std::sqrt(s);
            break;
        case FieldPart::kComponent: s = v[spec.component]; break;
        case FieldPart::kRadial:
        case FieldPart::kTangential:
        case FieldPart::kAxial: {
            const Vec3d u{v[0], v[1], v[2]};
            if (spec.part == FieldPart::kAxial) {
                s = dot(u, mesh.frame.e3);
            } else {
                const std::array<Vec3d, 2> e = radial_basis(mesh.frame, position(i));
                s = dot(u, e[spec.part == FieldPart::kRadial ? 0 : 1]);
            }
            break;
        }
        }
        out[i] = static_cast<float>(s);
    }
    return out;
}

std::vector<float> average_cells_to_vertices(const CellMeshView& mesh, std::span<const float> cell_values,
                                             std::uint32_t components) {
    const std::size_t n = components;
    std::vector<double> sum(mesh.positions.size() * n, 0.0);
    std::vector<std::uint32_t> uses(mesh.positions.size(), 0);
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        for (std::uint32_t v : mesh.hexes[c]) {
            for (std::size_t k = 0; k < n; ++k) sum[v * n + k] += cell_values[c * n + k];
            ++uses[v];
        }
    std::vector<float> out(sum.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = uses[i / n] ? static_cast<float>(sum[i] / uses[i / n]) : 0.0f;
    return out;
}

namespace {

// The parts of a world component j of 3-vectors u (`components` = 3 per value) that turn with the
// copy: with u1 = u·e1, u2 = u·e2 in the axis frame, copy k's component is u_j + (cos kα − 1)·P +
// sin kα·Q, P = u1·e1_j + u2·e2_j and Q = u1·e2_j − u2·e1_j.
void add_turn_parts(const AxisFrame& frame, std::span<const float> vectors, std::uint32_t j, SampledField& out) {
    const std::size_t count = vectors.size() / 3;
    out.turn_cos_part.resize(count);
    out.turn_sin_part.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3d u{vectors[3 * i], vectors[3 * i + 1], vectors[3 * i + 2]};
        const double u1 = dot(u, frame.e1), u2 = dot(u, frame.e2);
        out.turn_cos_part[i] = static_cast<float>(u1 * frame.e1[int(j)] + u2 * frame.e2[int(j)]);
        out.turn_sin_part[i] = static_cast<float>(u1 * frame.e2[int(j)] - u2 * frame.e1[int(j)]);
    }
}

}  // namespace

SampledField sample_field(const SceneArchive& archive, const FieldNameEntry& field, const FieldSpec& spec,
                          std::uint32_t frame, Interpolation interpolation) {
    SampledField out = sample_field_of_sector(archive, field, spec, frame, interpolation);
    if (archive.periodic_turns().empty() || spec.part != FieldPart::kComponent) return out;
    if (field.components != 3)
        throw InputError("--field", "'" + field_spec_label(field, spec) + "' is a tensor component, which turns with "
                                        "each copy of this periodic archive; sample '" + field.name + "' (its magnitude)");
    const CellMeshView mesh = archive.mesh();
    const std::span<const float> stored = archive.field_values(field.name, frame);
    if (!field.per_cell() || out.per_cell) add_turn_parts(mesh.frame, stored, spec.component, out);
    else add_turn_parts(mesh.frame, average_cells_to_vertices(mesh, stored, 3), spec.component, out);
    return out;
}

SampledField sample_field_of_sector(const SceneArchive& archive, const FieldNameEntry& field, const FieldSpec& spec,
                                    std::uint32_t frame, Interpolation interpolation) {
    SampledField out;
    out.label = field_spec_label(field, spec);
    if (interpolation == Interpolation::kCellConstant && !field.per_cell())
        throw InputError("--interpolation", "'constant' samples a cell field; '" + field.name +
                                                "' holds point values (use trilinear or idw)");
    const std::span<const float> stored = archive.field_values(field.name, frame);
    if (field.components == 1 && !field.per_cell()) {
        out.mapped = stored;
        return out;
    }
    const CellMeshView mesh = archive.mesh();
    if (field.per_cell() && interpolation == Interpolation::kCellConstant) {
        out.per_cell = true;
        out.owned = field_spec_scalars(mesh, field, spec, stored);
        return out;
    }
    if (!field.per_cell()) {
        out.owned = field_spec_scalars(mesh, field, spec, stored);
        return out;
    }
    // Averaged as ParaView averages: every component to the vertices, then the part at each vertex.
    FieldNameEntry averaged = field;
    averaged.association = "point";
    out.owned = field_spec_scalars(mesh, averaged, spec, average_cells_to_vertices(mesh, stored, field.components));
    return out;
}

}  // namespace cylacc
