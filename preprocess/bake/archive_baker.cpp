#include "preprocess/bake/archive_baker.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <sstream>

#include "cylacc_version.h"
#include "format/archive_writer.h"
#include "format/boundary_layout.h"
#include "format/content_layout.h"
#include "format/error.h"
#include "format/progress.h"
#include "format/scene_archive.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/boundary_surface_mesh.h"
#include "preprocess/structures/structure_builder.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::string mib(std::uint64_t bytes) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(bytes < 1024 * 1024 ? 3 : 1);
    s << double(bytes) / (1024.0 * 1024.0) << " MiB";
    return s.str();
}

std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
    return out;
}

// The mesh without the vertices no cell uses: the archive's validator insists on it, and they
// would only cost memory on the GPU. `kept[i]` is the input vertex of output vertex i.
struct CompactMesh {
    HexMesh mesh;  // vertices and hexes only; fields stay with the input
    std::vector<std::uint32_t> kept;
};

CompactMesh compact(const HexMesh& in) {
    CompactMesh out;
    out.mesh.name = in.name;
    constexpr std::uint32_t kUnused = 0xffffffffu;
    std::vector<std::uint32_t> map(in.vertices.size(), kUnused);
    for (const Hex& h : in.hexes)
        for (std::uint32_t v : h) {
            if (v >= in.vertices.size())
                throw InputError(in.name, "a cell refers to vertex " + std::to_string(v) + ", but the mesh has " +
                                              std::to_string(in.vertices.size()) + " vertices");
            map[v] = 0;
        }
    for (std::size_t v = 0; v < in.vertices.size(); ++v)
        if (map[v] != kUnused) {
            map[v] = static_cast<std::uint32_t>(out.kept.size());
            out.kept.push_back(static_cast<std::uint32_t>(v));
        }
    out.mesh.vertices.reserve(out.kept.size());
    for (std::uint32_t v : out.kept) out.mesh.vertices.push_back(in.vertices[v]);
    out.mesh.hexes.reserve(in.hexes.size());
    for (const Hex& h : in.hexes) {
        Hex r;
        for (std::size_t k = 0; k < 8; ++k) r[k] = map[h[k]];
        out.mesh.hexes.push_back(r);
    }
    return out;
}

std::string frame_range_text(std::size_t count) {
    return count == 0 ? "no frames" : count == 1 ? "frame 0" : "frames 0-" + std::to_string(count - 1);
}

nlohmann::json axis_json(const AxisFrame& f) {
    auto v = [](const Vec3d& p) { return nlohmann::json::array({p.x, p.y, p.z}); };
    return {{"origin", v(f.origin)}, {"e1", v(f.e1)}, {"e2", v(f.e2)}, {"e3", v(f.e3)}};
}

// A step's progress line (terminal only) and its wall time in the report.
class Step {
public:
    Step(BakeReport& report, std::string name, bool progress)
        : report_(report), name_(std::move(name)), progress_(name_, progress && Progress::stderr_is_terminal()),
          start_(Clock::now()) {}
    ~Step() {
        progress_.finish();
        report_.seconds.emplace_back(name_, since(start_));
    }
    void update(double f) { progress_.update(f); }

private:
    BakeReport& report_;
    std::string name_;
    Progress progress_;
    Clock::time_point start_;
};

}  // namespace

std::vector<FieldSelection> select_fields(const HexMesh& mesh, const BakeConfig& config) {
    std::vector<std::string> available;
    for (const Field& f : mesh.fields) available.push_back(f.name + " (" + frame_range_text(f.frame_count) + ")");
    std::vector<std::size_t> indices;
    if (config.fields) {
        for (const std::string& name : *config.fields) {
            const auto it = std::find_if(mesh.fields.begin(), mesh.fields.end(), [&](const Field& f) { return f.name == name; });
            if (it == mesh.fields.end())
                throw InputError("--fields", "the mesh has no field '" + name + "'; it has " +
                                                 (available.empty() ? std::string("no fields") : join(available)));
            indices.push_back(static_cast<std::size_t>(it - mesh.fields.begin()));
        }
    } else {
        for (std::size_t i = 0; i < mesh.fields.size(); ++i) indices.push_back(i);
    }
    std::vector<FieldSelection> out;
    for (std::size_t i : indices) {
        const Field& f = mesh.fields[i];
        FieldSelection s{i, {}};
        if (config.frames) {
            for (std::size_t k : *config.frames)
                if (k >= f.frame_count)
                    throw InputError("--frames", "field '" + f.name + "' has no frame " + std::to_string(k) + "; it has " +
                                                     frame_range_text(f.frame_count));
            s.frames = *config.frames;
        } else {
            for (std::size_t k = 0; k < f.frame_count; ++k) s.frames.push_back(k);
        }
        out.push_back(std::move(s));
    }
    return out;
}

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
    nlohmann::json sections_json = nlohmann::json::array();
    for (const BakedSection& s : sections)
        sections_json.push_back({{"index", s.index},
                                 {"kind", section_kind_name(s.kind)},
                                 {"name", s.name},
                                 {"codec", s.codec == archive::Codec::kZstd ? "zstd" : "none"},
                                 {"stored_bytes", s.stored_size},
                                 {"uncompressed_bytes", s.uncompressed_size}});
    nlohmann::json structures = nlohmann::json::array();
    for (const StructureStats& st : stats) {
        nlohmann::json j = st.to_json();
        j["structure"] = structure_name(st.kind);
        j["archive_bytes"] = structure_bytes(st.kind);
        structures.push_back(std::move(j));
    }
    nlohmann::json timings = nlohmann::json::object();
    for (const auto& [name, s] : seconds) timings[name] = s;
    return {{"output", output.string()},      {"mesh", mesh_name},         {"cells", cells},
            {"vertices", vertices},           {"dropped_vertices", dropped_vertices},
            {"file_bytes", file_size},        {"sections", sections_json}, {"structures", structures},
            {"seconds", timings},             {"total_seconds", total_seconds}};
}

std::string BakeReport::to_text() const {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(2);
    s << "wrote " << output.string() << ": " << cells << " cells, " << vertices << " vertices";
    if (dropped_vertices != 0) s << " (" << dropped_vertices << " unused vertices dropped)";
    s << "\n";
    for (std::size_t i = 0; i < sections.size();) {
        const BakedSection& b = sections[i];
        if (b.kind == static_cast<std::uint32_t>(SectionKind::kFieldValues)) {
            // One line per field: its frames' sections are many and alike.
            const std::string field = b.name.substr(0, b.name.rfind(" frame "));
            std::size_t j = i;
            std::uint64_t bytes = 0;
            while (j < sections.size() && sections[j].kind == b.kind && sections[j].name.rfind(field + " frame ", 0) == 0)
                bytes += sections[j++].stored_size;
            s << "  " << i << "-" << j - 1 << "  " << field << ", " << j - i << " frames  " << mib(bytes) << "\n";
            i = j;
            continue;
        }
        s << "  " << b.index << "  " << b.name << "  " << mib(b.stored_size);
        if (b.codec == archive::Codec::kZstd) s << " (zstd, " << mib(b.uncompressed_size) << " raw)";
        s << "\n";
        ++i;
    }
    for (const StructureStats& st : stats) {
        const std::uint64_t bytes = structure_bytes(st.kind);
        const double per_cell = cells == 0 ? 0.0 : double(bytes) / double(cells);
        s << "  " << structure_name(st.kind) << ": " << mib(bytes) << " (" << static_cast<long>(per_cell + 0.5)
          << " B per cell), built in " << st.build_seconds << " s\n";
    }
    s << "  total " << mib(file_size) << " in " << total_seconds << " s\n";
    return s.str();
}

BakeReport bake_archive(const HexMesh& input, const BakeConfig& config, const BakeOptions& options,
                        const std::filesystem::path& output) {
    const auto start = Clock::now();
    check_bake_config(config, "bake");
    BakeReport report;
    report.output = output;
    report.mesh_name = input.name;
    // Fail on names before any expensive step.
    const std::vector<FieldSelection> selection = select_fields(input, config);

    CompactMesh compacted;
    CellMesh mesh;
    {
        Step step(report, "mesh", options.progress);
        check_mesh(input, input.name);
        compacted = compact(input);
        mesh = make_cell_mesh(compacted.mesh, config.axis);
    }
    report.cells = mesh.hexes.size();
    report.vertices = mesh.positions.size();
    report.dropped_vertices = input.vertices.size() - mesh.positions.size();
    const CellMeshView view = mesh.view();

    std::vector<CellBounds<float>> bounds;
    {
        Step step(report, "bounds", options.progress);
        bounds = compute_stored_bounds(view, options.threads);
    }

    const auto wants = [&](StructureKind k) {
        return std::find(config.structures.begin(), config.structures.end(), k) != config.structures.end();
    };
    StructureParams params = config.structure_params;
    params.threads = options.threads;
    std::vector<BuiltStructure> structures;
    for (StructureKind k : kAllStructures) {
        if (!wants(k)) continue;
        Step step(report, structure_name(k), options.progress);
        structures.push_back(build_structure(k, bounds, params));
        report.stats.push_back(structures.back().stats(view, bounds));
    }
    const bool cartesian = wants(StructureKind::cart_grid) || wants(StructureKind::cart_bvh);
    const bool cylindrical = wants(StructureKind::cyl_grid) || wants(StructureKind::cyl_bvh);

    // Field values: each frame read over the input's vertices and gathered to the kept ones.
    std::vector<FieldNameEntry> names;
    std::vector<std::vector<float>> values;  // kept alive until the write: the writer does not copy
    std::vector<std::pair<std::uint32_t, std::uint32_t>> value_ids;  // (field id, frame id)
    {
        Step step(report, "fields", options.progress);
        std::size_t total = 0, done = 0;
        for (const FieldSelection& s : selection) total += s.frames.size();
        std::vector<float> full(input.vertices.size());
        for (const FieldSelection& s : selection) {
            const Field& f = input.fields[s.field];
            FieldNameEntry entry;
            entry.name = f.name;
            const auto field_id = static_cast<std::uint32_t>(names.size());
            for (std::size_t k : s.frames) {
                f.read(k, full);
                std::vector<float> kept(compacted.kept.size());
                for (std::size_t i = 0; i < kept.size(); ++i) kept[i] = full[compacted.kept[i]];
                values.push_back(std::move(kept));
                value_ids.emplace_back(field_id, static_cast<std::uint32_t>(k));
                entry.frames.push_back({static_cast<std::uint32_t>(k), k < input.frame_times.size() ? input.frame_times[k] : double(k)});
                step.update(double(++done) / double(std::max<std::size_t>(total, 1)));
            }
            names.push_back(std::move(entry));
        }
    }

    std::optional<BoundarySurface> surface;
    std::vector<std::byte> boundary_bytes;
    if (config.boundary || options.export_boundary) {
        Step step(report, "boundary", options.progress);
        surface = extract_boundary_surface(view);
        if (options.export_boundary) write_boundary_surface(*surface, *options.export_boundary);
        if (config.boundary)
            boundary_bytes = encode_boundary_surface(surface->positions, surface->mesh_vertex, surface->triangles(),
                                                     static_cast<std::uint32_t>(surface->quads.size()));
    }

    // Per-cell bounds, only for the spaces a stored structure works in.
    std::vector<AabbF> aabbs;
    std::vector<CellCylBoxRecord> cyl_boxes;
    if (cartesian) {
        aabbs.reserve(bounds.size());
        for (const CellBounds<float>& b : bounds) aabbs.push_back(b.box);
    }
    if (cylindrical) {
        cyl_boxes.reserve(bounds.size() + bounds.size() / 16);
        for (std::size_t c = 0; c < bounds.size(); ++c)
            for (std::size_t k = 0; k < bounds[c].cyl_count; ++k)
                cyl_boxes.push_back({bounds[c].cyl[k], static_cast<std::uint32_t>(c), bounds[c].flags});
    }

    nlohmann::json structures_json = nlohmann::json::array();
    for (StructureKind k : config.structures) structures_json.push_back(structure_name(k));
    const nlohmann::json metadata = {
        {"cells", mesh.hexes.size()},
        {"vertices", mesh.positions.size()},
        {"axis", axis_json(mesh.frame)},
        {"name", input.name},
        {"description", "cylacc archive of '" + input.name + "'"},
        {"structures", structures_json},
        {"fields", field_names_json(names)},
        {"views", config.views},
    };
    nlohmann::json timings = nlohmann::json::object();
    for (const auto& [name, s] : report.seconds) timings[name] = s;
    nlohmann::json parameters = to_json(config);
    parameters["threads"] = options.threads;
    parameters["export_boundary"] = options.export_boundary ? nlohmann::json(options.export_boundary->string()) : nlohmann::json(nullptr);
    nlohmann::json input_json = {{"text", options.input_text}, {"name", input.name},
                                 {"cells", input.hexes.size()}, {"vertices", input.vertices.size()},
                                 {"skipped_cells", input.skipped_cells}};
    if (options.input_path) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(*options.input_path, ec);
        if (!ec) input_json["size"] = size;
        struct stat st{};
        if (::stat(options.input_path->c_str(), &st) == 0) {
            std::tm tm{};
            gmtime_r(&st.st_mtime, &tm);
            char text[32];
            std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
            input_json["modified"] = text;
        }
        input_json["path"] = std::filesystem::absolute(*options.input_path).string();
    }
    nlohmann::json stats_json = nlohmann::json::array();
    for (const StructureStats& s : report.stats) stats_json.push_back(s.to_json());
    const nlohmann::json bake = {
        {"tool_version", CYLACC_VERSION_STRING}, {"input", input_json},          {"parameters", parameters},
        {"time", utc_now()},                     {"build_seconds", timings},     {"structures", stats_json},
        {"dropped_vertices", report.dropped_vertices},
    };
    const std::string metadata_text = metadata.dump();
    const std::string names_text = field_names_json(names).dump();
    const std::string bake_text = bake.dump();

    std::optional<Step> write_step(std::in_place, report, "write", options.progress);
    ArchiveWriter writer(mesh.frame);
    std::vector<std::string> labels;
    auto add = [&](std::size_t index, std::string name) {
        if (labels.size() <= index) labels.resize(index + 1);
        labels[index] = std::move(name);
    };
    add(writer.add(SectionKind::kMetadata, std::span(metadata_text.data(), metadata_text.size())), "metadata");
    add(writer.add(SectionKind::kPositions, std::span<const Vec3f>(mesh.positions)), "positions");
    add(writer.add(SectionKind::kHexes, std::span<const Hex>(mesh.hexes)), "hexes");
    if (cartesian) add(writer.add(SectionKind::kCellAabbs, std::span<const AabbF>(aabbs)), "cell_aabbs");
    if (cylindrical) add(writer.add(SectionKind::kCellCylBoxes, std::span<const CellCylBoxRecord>(cyl_boxes)), "cell_cyl_boxes");
    if (!names.empty())
        add(writer.add(SectionKind::kFieldNames, std::span(names_text.data(), names_text.size())), "field_names");
    for (std::size_t i = 0; i < values.size(); ++i)
        add(writer.add(SectionKind::kFieldValues, std::span<const float>(values[i]),
                       {.frame_id = value_ids[i].second, .field_id = value_ids[i].first}),
            "field_values " + names[value_ids[i].first].name + " frame " + std::to_string(value_ids[i].second));
    for (const BuiltStructure& st : structures) {
        const StructureSections ss = structure_sections(st.kind());
        const std::string n = st.name();
        if (st.is_grid()) {
            const TwoLevelGrid& g = st.grid();
            add(writer.add(ss.header, std::span(&g.header, 1)), n + " header");
            add(writer.add(ss.nodes, std::span<const GridTopCell>(g.top)), n + " top cells");
            add(writer.add(ss.ranges, std::span<const GridLeaf>(g.leaves)), n + " leaf ranges");
            add(writer.add(*ss.refs, std::span<const std::uint32_t>(g.refs)), n + " refs");
        } else {
            const Bvh& b = st.bvh();
            add(writer.add(ss.header, std::span(&b.header, 1)), n + " header");
            add(writer.add(ss.nodes, std::span<const BvhNode>(b.nodes)), n + " nodes");
            add(writer.add(ss.ranges, std::span<const std::uint32_t>(b.refs)), n + " leaf refs");
        }
    }
    if (config.boundary)
        add(writer.add(SectionKind::kBoundarySurface, std::span<const std::byte>(boundary_bytes)), "boundary_surface");
    add(writer.add(SectionKind::kBakeMetadata, std::span(bake_text.data(), bake_text.size())), "bake_metadata");

    const std::vector<archive::SectionEntry> entries = writer.entries();
    writer.write(output);
    write_step.reset();
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const auto& e = entries[i];
        report.sections.push_back({i, e.kind, labels[i], static_cast<archive::Codec>(e.codec), e.stored_size,
                                   e.uncompressed_size});
    }
    report.file_size = std::filesystem::file_size(output);
    report.total_seconds = since(start);
    return report;
}

}  // namespace cylacc
