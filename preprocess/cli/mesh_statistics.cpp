#include "preprocess/cli/mesh_statistics.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numbers>
#include <sstream>

#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/bounds/seam_placement.h"
#include "preprocess/cli/field_storage.h"
#include "preprocess/mesh/vtk_cell_types.h"

namespace cylacc {

namespace {

// VTK's name of a cell type (preprocess/mesh/vtk_cell_types.h), or "VTK type N" for an id VTK does not define.
std::string cell_type_label(int type) {
    const std::string name = vtk_cell_type_name(type);
    return name.empty() ? "VTK type " + std::to_string(type) : name;
}

}  // namespace

MeshStatistics compute_mesh_statistics(const HexMesh& mesh, const AxisFrame& frame) {
    const auto start = std::chrono::steady_clock::now();
    MeshStatistics s;
    s.name = mesh.name;
    s.vertices = mesh.vertices.size();
    s.hexahedra = mesh.hexes.size();
    s.input_cell_types = mesh.input_cell_types;
    s.skipped_cells = mesh.skipped_cells;
    for (const Field& f : mesh.fields)
        s.fields.push_back({f.name, f.frame_count, f.centre == FieldCentre::cell, f.components});
    s.skipped_arrays = mesh.skipped_arrays;
    s.periodicity = mesh.periodicity;

    std::vector<bool> used(mesh.vertices.size(), false);
    for (const Hex& h : mesh.hexes)
        for (std::uint32_t v : h) used[v] = true;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    s.world_bounds = {{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        if (!used[i]) {
            ++s.unused_vertices;
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            s.world_bounds.lo[a] = std::min(s.world_bounds.lo[a], mesh.vertices[i][a]);
            s.world_bounds.hi[a] = std::max(s.world_bounds.hi[a], mesh.vertices[i][a]);
        }
    }

    // The frame the bake stores: θ = 0 turned into the widest empty arc, if the cells leave one.
    std::vector<CellBounds<float>> bounds = compute_stored_bounds(make_cell_mesh(mesh, frame).view());
    const SeamPlacement seam = place_seam(bounds, frame);
    const CellMesh stored = make_cell_mesh(mesh, seam.frame);
    if (seam.turn != 0) bounds = compute_stored_bounds(stored.view());
    // The validity classes of the cells as stored: the bounds flag every cell not certified valid
    // (kCellInverted), and only those are classed again, to tell invalid from undecided.
    s.valid_cells = stored.hexes.size();
    for (std::size_t c = 0; c < bounds.size(); ++c) {
        if (!(bounds[c].flags & kCellInverted)) continue;
        const CellQuality q = assess_cell(stored_corners(stored.view(), c));
        --s.valid_cells;
        s.invalid_cells += q.validity == CellValidity::kInvalid;
        s.undecided_cells += q.validity == CellValidity::kUndecided;
        s.nine_point_only += q.nine_point_valid;
    }
    s.storage_rounding = check_storage_rounding(mesh, seam.frame, bounds);
    s.seam_turn = seam.turn;
    s.cylindrical_extent = {kInf, -kInf, kInf, -kInf, kInf, -kInf};
    for (const CellBounds<float>& b : bounds) {
        s.axis_cells += (b.flags & kCellOnAxis) != 0;
        s.seam_cells += (b.flags & kCellCrossesSeam) != 0;
        s.inverted_cells += (b.flags & kCellInverted) != 0;
        s.degenerate_cells += (b.flags & kCellDegenerate) != 0;
        for (std::uint8_t k = 0; k < b.cyl_count; ++k) {
            CylBoxD& e = s.cylindrical_extent;
            const CylBoxF& c = b.cyl[k];
            e.r_min = std::min(e.r_min, double(c.r_min));
            e.r_max = std::max(e.r_max, double(c.r_max));
            e.theta_min = std::min(e.theta_min, double(c.theta_min));
            e.theta_max = std::max(e.theta_max, double(c.theta_max));
            e.h_min = std::min(e.h_min, double(c.h_min));
            e.h_max = std::max(e.h_max, double(c.h_max));
        }
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
}

nlohmann::json to_json(const MeshStatistics& s) {
    nlohmann::json types = nlohmann::json::object();
    for (const auto& [type, count] : s.input_cell_types) types[cell_type_label(type)] = count;
    nlohmann::json fields = nlohmann::json::array();
    for (const auto& f : s.fields)
        fields.push_back({{"name", f.name}, {"frames", f.frames}, {"association", f.per_cell ? "cell" : "point"},
                          {"components", f.components}});
    nlohmann::json skipped = nlohmann::json::array();
    for (const SkippedArray& a : s.skipped_arrays) skipped.push_back({{"array", a.name}, {"reason", a.reason}});
    const auto vec = [](const Vec3d& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    const CylBoxD& c = s.cylindrical_extent;
    return {
        {"name", s.name},
        {"vertices", s.vertices},
        {"unused_vertices", s.unused_vertices},
        {"hexahedra", s.hexahedra},
        {"bounding_box", {{"min", vec(s.world_bounds.lo)}, {"max", vec(s.world_bounds.hi)}}},
        {"cylindrical_extent",
         {{"r", {c.r_min, c.r_max}}, {"theta", {c.theta_min, c.theta_max}}, {"h", {c.h_min, c.h_max}}}},
        {"input_cell_types", types},
        {"skipped_cells", s.skipped_cells},
        {"inverted_cells", s.inverted_cells},
        {"float32_storage", s.storage_rounding.to_json()},
        {"validity",
         {{"valid", s.valid_cells},
          {"invalid", s.invalid_cells},
          {"undecided", s.undecided_cells},
          {"valid_at_corners_and_centre_only", s.nine_point_only}}},
        {"degenerate_cells", s.degenerate_cells},
        {"axis_cells", s.axis_cells},
        {"seam_cells", s.seam_cells},
        {"seam_turn_degrees", s.seam_turn * 180 / std::numbers::pi},
        {"fields", fields},
        {"periodicity", periodicity_json(s.periodicity)},
        {"skipped_arrays", skipped},
        {"seconds", s.seconds},
    };
}

std::string to_text(const MeshStatistics& s) {
    std::ostringstream out;
    const CylBoxD& c = s.cylindrical_extent;
    out << s.name << ": " << s.hexahedra << " hexahedra, " << s.vertices << " vertices";
    if (s.unused_vertices) out << " (" << s.unused_vertices << " unused)";
    out << "\n  bounding box   [" << s.world_bounds.lo.x << ", " << s.world_bounds.hi.x << "] x [" << s.world_bounds.lo.y
        << ", " << s.world_bounds.hi.y << "] x [" << s.world_bounds.lo.z << ", " << s.world_bounds.hi.z << "]\n"
        << "  cylindrical    r [" << c.r_min << ", " << c.r_max << "], theta [" << c.theta_min << ", " << c.theta_max
        << "], h [" << c.h_min << ", " << c.h_max << "]\n  cell types    ";
    for (const auto& [type, count] : s.input_cell_types) out << ' ' << cell_type_label(type) << ' ' << count;
    if (s.skipped_cells) out << " (" << s.skipped_cells << " skipped)";
    out << "\n  axis cells     " << s.axis_cells << "\n  seam cells     " << s.seam_cells;
    if (s.seam_turn != 0) out << " (θ = 0 turned by " << s.seam_turn * 180 / std::numbers::pi << "° into an empty arc)";
    out << "\n  validity       " << s.valid_cells << " valid, " << s.invalid_cells << " invalid, " << s.undecided_cells
        << " undecided (certified";
    if (s.nine_point_only) out << "; " << s.nine_point_only << " of the others pass the corners-and-centre test";
    out << ")\n  float32        ";
    if (!s.storage_rounding.needs_two_float()) out << "every cell keeps its class when stored";
    else if (s.storage_rounding.cells != 0) out << "warning: " << s.storage_rounding.summary();
    else out << s.storage_rounding.two_float_reason();
    if (s.storage_rounding.needs_two_float()) out << " (--positions auto stores two-float positions)";
    out << "\n  inverted       " << s.inverted_cells << " (flagged: not certified valid)\n  degenerate     "
        << s.degenerate_cells << "\n  fields        ";
    if (s.fields.empty()) out << " none";
    for (const auto& f : s.fields) {
        out << ' ' << f.name << " (" << (f.per_cell ? "cell, " : "");
        if (f.components != 1) out << f.components << " components, ";
        out << f.frames << " frames)";
    }
    out << "\n" << periodicity_text(s.periodicity);
    for (const SkippedArray& a : s.skipped_arrays) out << "  skipped        " << a.name << ": " << a.reason << "\n";
    return out.str();
}

}  // namespace cylacc
