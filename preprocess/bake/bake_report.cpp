// BakeReport (preprocess/bake/archive_baker.h): what cylacc-bake prints after a bake, as text
// or JSON.
#include "preprocess/bake/archive_baker.h"

#include <algorithm>
#include <numbers>
#include <sstream>

#include "format/archive/section_kinds.h"

namespace cylacc {
namespace {

std::string mib(std::uint64_t bytes) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(bytes < 1024 * 1024 ? 3 : 1);
    s << double(bytes) / (1024.0 * 1024.0) << " MiB";
    return s.str();
}

nlohmann::json sections_json(const std::vector<BakedSection>& sections) {
    nlohmann::json j = nlohmann::json::array();
    for (const BakedSection& s : sections)
        j.push_back({{"index", s.index},
                     {"kind", section_kind_name(s.kind)},
                     {"name", s.name},
                     {"codec", s.codec == archive::Codec::kZstd ? "zstd" : "none"},
                     {"stored_bytes", s.stored_size},
                     {"uncompressed_bytes", s.uncompressed_size}});
    return j;
}

// A line per section, and one per field for its many alike frame sections.
void write_section_lines(std::ostream& os, const std::vector<BakedSection>& sections) {
    for (std::size_t i = 0; i < sections.size();) {
        const BakedSection& b = sections[i];
        if (b.kind == static_cast<std::uint32_t>(SectionKind::kFieldValues) ||
            b.kind == static_cast<std::uint32_t>(SectionKind::kFieldTuples)) {
            const std::string field = b.name.substr(0, b.name.rfind(" frame "));
            std::size_t j = i;
            std::uint64_t bytes = 0;
            while (j < sections.size() && sections[j].kind == b.kind && sections[j].name.rfind(field + " frame ", 0) == 0)
                bytes += sections[j++].stored_size;
            os << "  " << i << "-" << j - 1 << "  " << field << ", " << j - i << " frames  " << mib(bytes) << "\n";
            i = j;
            continue;
        }
        os << "  " << b.index << "  " << b.name << "  " << mib(b.stored_size);
        if (b.codec == archive::Codec::kZstd) os << " (zstd, " << mib(b.uncompressed_size) << " raw)";
        os << "\n";
        ++i;
    }
}

// "p (cell)", "U (cell, 3 components)", "pressure (point)".
std::string field_text(const FieldNameEntry& f) {
    std::string out = f.name + " (" + f.association;
    if (f.components != 1) out += ", " + std::to_string(f.components) + " components";
    return out + ")";
}

}  // namespace

std::uint64_t BakeReport::structure_bytes(StructureKind kind) const {
    const StructureSections ss = structure_sections(kind);
    std::uint64_t total = 0;
    for (const BakedSection& s : sections) {
        const auto k = static_cast<SectionKind>(s.kind);
        if (k == ss.header || k == ss.nodes || k == ss.ranges || (ss.refs && k == *ss.refs)) total += s.stored_size;
    }
    return total;
}

nlohmann::json BakeReport::to_json() const {
    nlohmann::json structures = nlohmann::json::array();
    for (const StructureStats& st : stats) {
        nlohmann::json j = st.to_json();
        j["structure"] = structure_name(st.kind);
        j["archive_bytes"] = structure_bytes(st.kind);
        structures.push_back(std::move(j));
    }
    nlohmann::json timings = nlohmann::json::object();
    for (const auto& [name, s] : seconds) timings[name] = s;
    return {{"output", output.string()},      {"mesh", mesh_name},
            {"cells", cells},                 {"vertices", vertices},
            {"dropped_vertices", dropped_vertices}, {"skipped_cells", skipped_cells}, {"file_bytes", file_size},
            {"sections", sections_json(sections)}, {"structures", structures},
            {"fields", fields_json()},        {"skipped_arrays", skipped_arrays_json()},
            {"seconds", timings},             {"total_seconds", total_seconds},
            {"seam", {{"turn_degrees", seam_turn * 180 / std::numbers::pi},
                      {"empty_arc_degrees", seam_gap * 180 / std::numbers::pi}}},
            {"space_choice", space_choice_json()},
            {"float32_storage", storage_rounding.to_json()},
            {"positions", two_float ? "two-float" : "float32"},
            {"double_cells", double_cells},
            {"periodic", periodic ? [&] {
                 nlohmann::json j = periodic->to_json();
                 j["declared_by"] = periodic_source;
                 return j;
             }()
                                  : nlohmann::json(nullptr)},
            {"neighbours", stores_neighbours() ? nlohmann::json{{"linked_faces", linked_faces}, {"faces", cells * 6}}
                                               : nlohmann::json(nullptr)}};
}

bool BakeReport::stores_neighbours() const {
    return std::any_of(sections.begin(), sections.end(), [](const BakedSection& s) {
        return s.kind == static_cast<std::uint32_t>(SectionKind::kCellNeighbours);
    });
}

nlohmann::json BakeReport::space_choice_json() const {
    if (!space_choice) return nullptr;
    return {{"space", structure_space_name(space_choice->space)},
            {"cartesian_boxes_per_point", space_choice->cartesian_boxes_per_point},
            {"cylindrical_boxes_per_point", space_choice->cylindrical_boxes_per_point}};
}

nlohmann::json BakeReport::fields_json() const {
    nlohmann::json j = nlohmann::json::array();
    for (const FieldNameEntry& f : fields)
        j.push_back({{"name", f.name}, {"association", f.association}, {"components", f.components},
                     {"frames", f.frames.size()}});
    return j;
}

nlohmann::json BakeReport::skipped_arrays_json() const {
    nlohmann::json j = nlohmann::json::array();
    for (const SkippedArray& a : skipped_arrays) j.push_back({{"array", a.name}, {"reason", a.reason}});
    return j;
}

std::string BakeReport::to_text() const {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(2);
    s << "wrote " << output.string() << ": " << cells << " cells, " << vertices << " vertices";
    if (dropped_vertices != 0) s << " (" << dropped_vertices << " unused vertices dropped)";
    s << "\n";
    if (skipped_cells != 0) s << "  " << skipped_cells << " cells that are not hexahedra skipped (--skip-non-hex)\n";
    if (two_float) {
        s << "  positions: two-float (24 bytes per vertex; " << double_cells << " of " << cells
          << " cells located in double arithmetic";
        if (double_cells != cells) s << ", those float32 loses and their neighbours; the others in float";
        s << ")";
        if (storage_rounding.needs_two_float()) s << ": " << storage_rounding.two_float_reason();
        s << "\n";
    } else if (storage_rounding.cells != 0) {
        s << "  warning: " << storage_rounding.summary() << "\n";
    } else if (storage_rounding.beyond_float_aspect != 0) {
        s << "  warning: " << storage_rounding.two_float_reason() << "; stored float32 as asked\n";
    }
    if (periodic)
        s << "  periodic: " << periodic->summary() << " (declared by " << periodic_source
          << "); the archive holds one sector and answers for the whole wheel\n";
    if (seam_turn != 0)
        s << "  θ = 0 turned by " << seam_turn * 180 / std::numbers::pi << "° into an empty arc of "
          << seam_gap * 180 / std::numbers::pi << "°: no cell crosses it\n";
    if (space_choice)
        s << "  structures auto: " << structure_space_name(space_choice->space) << " (a point lies in "
          << space_choice->cartesian_boxes_per_point << " Cartesian and " << space_choice->cylindrical_boxes_per_point
          << " cylindrical boxes on average)\n";
    if (stores_neighbours())
        s << "  cell_neighbours: " << linked_faces << " of " << cells * 6 << " cell faces shared with a neighbour ("
          << (cells == 0 ? 0.0 : 100.0 * double(linked_faces) / double(cells * 6))
          << "%), walked by coherent location\n";
    s << "  fields:";
    if (fields.empty()) s << " none stored";
    for (std::size_t i = 0; i < fields.size(); ++i) s << (i ? ", " : " ") << field_text(fields[i]);
    s << "\n";
    for (const SkippedArray& a : skipped_arrays) s << "  skipped " << a.name << ": " << a.reason << "\n";
    write_section_lines(s, sections);
    for (const StructureStats& st : stats) {
        const std::uint64_t bytes = structure_bytes(st.kind);
        const double per_cell = cells == 0 ? 0.0 : double(bytes) / double(cells);
        s << "  " << structure_name(st.kind) << ": " << mib(bytes) << " (" << static_cast<long>(per_cell + 0.5)
          << " B per cell), built in " << st.build_seconds << " s\n";
    }
    s << "  total " << mib(file_size) << " in " << total_seconds << " s\n";
    return s.str();
}

}  // namespace cylacc
