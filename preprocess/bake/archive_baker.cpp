#include "preprocess/bake/archive_baker.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <numbers>

#include "format/archive/archive_writer.h"
#include "format/archive/boundary_layout.h"
#include "format/archive/content_layout.h"
#include "format/common/error.h"
#include "format/common/progress.h"
#include "format/common/version.h"
#include "format/archive/scene_archive.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/bounds/seam_placement.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/boundary_surface_mesh.h"
#include "preprocess/structures/space_choice.h"
#include "preprocess/structures/structure_builder.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string utc_text(std::time_t time) {
    std::tm tm{};
    gmtime_r(&time, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
    return out;
}

std::string frame_range_text(std::size_t count) {
    return count == 0 ? "no frames" : count == 1 ? "frame 0" : "frames 0-" + std::to_string(count - 1);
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

// ---- Steps 1 and 2: the mesh as the archive stores it.

// The cells in the axis frame, float32, without the vertices no cell uses: the archive's
// validator insists on that, and they would only cost memory on the GPU. `kept[i]` is the
// input vertex of stored vertex i.
struct StoredMesh {
    CellMesh cells;
    std::vector<std::uint32_t> kept;
};

// Step 1: the connectivity over the used vertices only; `kept` lists them.
HexMesh drop_unused_vertices(const HexMesh& in, std::vector<std::uint32_t>& kept) {
    HexMesh out;  // vertices and hexes only; fields stay with the input
    out.name = in.name;
    constexpr std::uint32_t kUnused = 0xffffffffu;
    std::vector<std::uint32_t> map(in.vertices.size(), kUnused);
    for (const Hex& h : in.hexes)
        for (std::uint32_t v : h) {
            if (v >= in.vertices.size())
                throw InputError(in.name, "a cell refers to vertex " + std::to_string(v) + ", but the mesh has " +
                                              std::to_string(in.vertices.size()) + " vertices");
            map[v] = 0;
        }
    kept.clear();
    for (std::size_t v = 0; v < in.vertices.size(); ++v)
        if (map[v] != kUnused) {
            map[v] = static_cast<std::uint32_t>(kept.size());
            kept.push_back(static_cast<std::uint32_t>(v));
        }
    out.vertices.reserve(kept.size());
    for (std::uint32_t v : kept) out.vertices.push_back(in.vertices[v]);
    out.hexes.reserve(in.hexes.size());
    for (const Hex& h : in.hexes) {
        Hex r;
        for (std::size_t k = 0; k < 8; ++k) r[k] = map[h[k]];
        out.hexes.push_back(r);
    }
    return out;
}

// Steps 1 and 2.
StoredMesh store_mesh(const HexMesh& input, const AxisFrame& axis, bool two_float = false) {
    check_mesh(input, input.name);
    StoredMesh stored;
    stored.cells = make_cell_mesh(drop_unused_vertices(input, stored.kept), axis, two_float);
    return stored;
}

// ---- Step 4: the requested structures, in kAllStructures order, each its own timed step.

std::vector<BuiltStructure> build_structures(const BakeConfig& config, std::span<const CellBounds<float>> bounds,
                                             const CellMeshView& mesh, const BakeOptions& options,
                                             BakeReport& report) {
    StructureParams params = config.structure_params;
    params.threads = options.threads;
    std::vector<BuiltStructure> built;
    for (StructureKind kind : kAllStructures) {
        if (std::find(config.structures.begin(), config.structures.end(), kind) == config.structures.end()) continue;
        Step step(report, structure_name(kind), options.progress);
        built.push_back(build_structure(kind, bounds, params));
        report.stats.push_back(built.back().stats(mesh, bounds));
    }
    return built;
}

// ---- Step 5: field values, each frame read over the input's vertices (or cells) and gathered to
// the stored ones. Point scalars go to field_names and field_values as in version 1.0; cell
// fields and vectors or tensors to field_tuple_names and field_tuples (version 1.2).

struct FieldSections {
    std::vector<FieldNameEntry> names;        // field_names: point scalars
    std::vector<FieldNameEntry> tuple_names;  // field_tuple_names: cell fields, vectors, tensors
    struct Frame {
        bool tuples = false;  // a field_tuples section, else field_values
        std::uint32_t field = 0, frame = 0;  // the field id in its table, the frame id
        std::vector<float> values;
    };
    std::vector<Frame> frames;  // one section each

    // Both tables, for the metadata's "fields".
    std::vector<FieldNameEntry> all() const {
        std::vector<FieldNameEntry> out = names;
        out.insert(out.end(), tuple_names.begin(), tuple_names.end());
        return out;
    }
};

FieldSections gather_fields(const HexMesh& input, const std::vector<FieldSelection>& selection,
                            std::span<const std::uint32_t> kept, Step& step) {
    FieldSections out;
    std::size_t total = 0, done = 0;
    for (const FieldSelection& s : selection) total += s.frames.size();
    for (const FieldSelection& s : selection) {
        const Field& f = input.fields[s.field];
        FieldNameEntry entry;
        entry.name = f.name;
        entry.association = f.centre == FieldCentre::cell ? "cell" : "point";
        entry.components = f.components;
        const bool tuples = !in_field_names(entry);
        std::vector<FieldNameEntry>& table = tuples ? out.tuple_names : out.names;
        const auto field_id = static_cast<std::uint32_t>(table.size());
        const std::size_t n = f.components;
        std::vector<float> full(f.value_count(input.vertices.size(), input.hexes.size()));
        for (std::size_t k : s.frames) {
            f.read(k, full);
            std::vector<float> stored;
            if (f.centre == FieldCentre::cell) {
                stored = full;  // the bake keeps every cell, in order
            } else {
                stored.resize(kept.size() * n);
                for (std::size_t i = 0; i < kept.size(); ++i)
                    for (std::size_t c = 0; c < n; ++c) stored[i * n + c] = full[kept[i] * n + c];
            }
            // Version 1.2's tuples are finite (K038); a point scalar keeps 1.0's NaN for "no value".
            if (tuples)
                for (std::size_t i = 0; i < stored.size(); ++i)
                    if (!std::isfinite(stored[i]))
                        throw InputError(input.name, "field '" + f.name + "' frame " + std::to_string(k) + ": " +
                                                         (f.centre == FieldCentre::cell ? "cell " : "vertex ") +
                                                         std::to_string(i / n) + " holds a non-finite value");
            out.frames.push_back({tuples, field_id, static_cast<std::uint32_t>(k), std::move(stored)});
            entry.frames.push_back({static_cast<std::uint32_t>(k),
                                    k < input.frame_times.size() ? input.frame_times[k] : double(k)});
            step.update(double(++done) / double(std::max<std::size_t>(total, 1)));
        }
        table.push_back(std::move(entry));
    }
    return out;
}

// ---- Step 6: the boundary surface.

// Extracts the surface, exports it when asked, and returns the section to store (empty when
// the config does not store one).
std::vector<std::byte> boundary_section(const CellMeshView& mesh, const BakeConfig& config,
                                        const BakeOptions& options) {
    const BoundarySurface surface = extract_boundary_surface(mesh);
    if (options.export_boundary) write_boundary_surface(surface, *options.export_boundary);
    if (!config.boundary) return {};
    return encode_boundary_surface(surface.positions, surface.mesh_vertex, surface.triangles(),
                                   static_cast<std::uint32_t>(surface.quads.size()));
}

// ---- Step 7: the sections.

// Everything steps 1 to 6 assemble. The writer does not copy, so this outlives the write.
struct BakeContents {
    StoredMesh mesh;
    std::vector<CellBounds<float>> bounds;
    std::vector<BuiltStructure> structures;
    FieldSections fields;
    std::vector<std::byte> boundary;  // empty: not stored
    std::vector<CellNeighbourRow> neighbours;  // empty: not stored
    std::vector<PeriodicTurn> periodic_turns;  // empty: not periodic

    bool has_space(StructureSpace space) const {
        return std::any_of(structures.begin(), structures.end(),
                           [&](const BuiltStructure& s) { return structure_space(s.kind()) == space; });
    }
};

nlohmann::json axis_json(const AxisFrame& f) {
    auto v = [](const Vec3d& p) { return nlohmann::json::array({p.x, p.y, p.z}); };
    return {{"origin", v(f.origin)}, {"e1", v(f.e1)}, {"e2", v(f.e2)}, {"e3", v(f.e3)}};
}

// The metadata section: what the archive holds, for any reader.
nlohmann::json archive_metadata(const HexMesh& input, const BakeConfig& config, const BakeContents& contents,
                                const BakeReport& report) {
    nlohmann::json structures = nlohmann::json::array();
    for (StructureKind k : config.structures) structures.push_back(structure_name(k));
    const CellMesh& mesh = contents.mesh.cells;
    nlohmann::json j = {
        {"cells", mesh.hexes.size()},
        {"vertices", mesh.positions.size()},
        {"axis", axis_json(mesh.frame)},
        {"name", input.name},
        {"description", "cylacc archive of '" + input.name + "'"},
        {"structures", structures},
        {"fields", field_names_json(contents.fields.all())},
        {"views", config.views},
    };
    if (report.periodic)
        j["periodic"] = {{"copies", report.periodic->copies},
                         {"face_pairs", report.periodic->face_pairs},
                         {"max_mismatch_m", report.periodic->worst_mismatch},
                         {"declared_by", report.periodic_source}};
    return j;
}

// The input as the bake metadata records it: the text given, counts, and a file's size, time
// and absolute path.
nlohmann::json input_json(const HexMesh& input, const BakeOptions& options) {
    nlohmann::json j = {{"text", options.input_text},  {"name", input.name},
                        {"cells", input.hexes.size()}, {"vertices", input.vertices.size()},
                        {"skipped_cells", input.skipped_cells}};
    if (!options.input_path) return j;
    std::error_code ec;
    const auto size = std::filesystem::file_size(*options.input_path, ec);
    if (!ec) j["size"] = size;
    struct stat st{};
    if (::stat(options.input_path->c_str(), &st) == 0) j["modified"] = utc_text(st.st_mtime);
    j["path"] = std::filesystem::absolute(*options.input_path).string();
    return j;
}

// The bake_metadata section: how the archive was made, with the steps timed so far.
nlohmann::json bake_metadata(const HexMesh& input, const BakeConfig& config, const BakeOptions& options,
                             const BakeReport& report) {
    nlohmann::json timings = nlohmann::json::object();
    for (const auto& [name, s] : report.seconds) timings[name] = s;
    nlohmann::json parameters = to_json(config);
    parameters["threads"] = options.threads;
    parameters["export_boundary"] =
        options.export_boundary ? nlohmann::json(options.export_boundary->string()) : nlohmann::json(nullptr);
    nlohmann::json stats = nlohmann::json::array();
    for (const StructureStats& s : report.stats) stats.push_back(s.to_json());
    return {
        {"tool_version", version()}, {"input", input_json(input, options)},
        {"parameters", parameters},              {"time", utc_text(std::time(nullptr))},
        {"build_seconds", timings},              {"structures", stats},
        {"dropped_vertices", report.dropped_vertices},
    };
}

// The writer with a label per section, for the report.
class LabelledWriter {
public:
    explicit LabelledWriter(const AxisFrame& frame) : writer_(frame) {}

    template <class T>
    void add(SectionKind kind, std::span<const T> elements, std::string label, SectionPlacement placement = {}) {
        const std::size_t index = writer_.add(kind, elements, placement);
        if (labels_.size() <= index) labels_.resize(index + 1);
        labels_[index] = std::move(label);
    }
    void add_text(SectionKind kind, const std::string& text, std::string label) {
        add(kind, std::span(text.data(), text.size()), std::move(label));
    }
    void add_structure(const BuiltStructure& s) {
        const StructureSections ss = structure_sections(s.kind());
        const std::string n = s.name();
        if (s.is_grid()) {
            const TwoLevelGrid& g = s.grid();
            add(ss.header, std::span(&g.header, 1), n + " header");
            add(ss.nodes, std::span<const GridTopCell>(g.top), n + " top cells");
            add(ss.ranges, std::span<const GridLeaf>(g.leaves), n + " leaf ranges");
            add(*ss.refs, std::span<const std::uint32_t>(g.refs), n + " refs");
        } else {
            const Bvh& b = s.bvh();
            add(ss.header, std::span(&b.header, 1), n + " header");
            add(ss.nodes, std::span<const BvhNode>(b.nodes), n + " nodes");
            add(ss.ranges, std::span<const std::uint32_t>(b.refs), n + " leaf refs");
        }
    }

    // Writes the archive and returns its sections as the report lists them.
    std::vector<BakedSection> write(const std::filesystem::path& output) const {
        const std::vector<archive::SectionEntry> entries = writer_.entries();
        writer_.write(output);
        std::vector<BakedSection> sections;
        for (std::size_t i = 0; i < entries.size(); ++i) {
            const auto& e = entries[i];
            sections.push_back({i, e.kind, labels_[i], static_cast<archive::Codec>(e.codec), e.stored_size,
                                e.uncompressed_size});
        }
        return sections;
    }

private:
    ArchiveWriter writer_;
    std::vector<std::string> labels_;
};

// Step 7, in the order of schemas/ARCHIVE.md: per-cell bounds only for the spaces a stored
// structure works in.
std::vector<BakedSection> write_archive(const BakeContents& contents, const std::string& metadata,
                                        const std::string& bake, const std::filesystem::path& output) {
    const CellMesh& mesh = contents.mesh.cells;
    const std::span<const CellBounds<float>> bounds = contents.bounds;
    const bool cartesian = contents.has_space(StructureSpace::kCartesian);
    const bool cylindrical = contents.has_space(StructureSpace::kCylindrical);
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
    const FieldSections& fields = contents.fields;
    const std::string names = field_names_json(fields.names).dump();
    const std::string tuple_names = field_names_json(fields.tuple_names).dump();

    LabelledWriter writer(mesh.frame);
    writer.add_text(SectionKind::kMetadata, metadata, "metadata");
    writer.add(SectionKind::kPositions, std::span<const Vec3f>(mesh.positions), "positions");
    if (!mesh.residuals.empty())
        writer.add(SectionKind::kPositionResiduals, std::span<const Vec3f>(mesh.residuals), "position_residuals");
    if (!mesh.double_cells.empty())
        writer.add(SectionKind::kDoubleCells, std::span<const std::uint32_t>(mesh.double_cells), "double_cells");
    writer.add(SectionKind::kHexes, std::span<const Hex>(mesh.hexes), "hexes");
    if (!contents.neighbours.empty())
        writer.add(SectionKind::kCellNeighbours, std::span<const CellNeighbourRow>(contents.neighbours), "cell_neighbours");
    if (!contents.periodic_turns.empty())
        writer.add(SectionKind::kPeriodicTurns, std::span<const PeriodicTurn>(contents.periodic_turns), "periodic_turns");
    if (cartesian) writer.add(SectionKind::kCellAabbs, std::span<const AabbF>(aabbs), "cell_aabbs");
    if (cylindrical)
        writer.add(SectionKind::kCellCylBoxes, std::span<const CellCylBoxRecord>(cyl_boxes), "cell_cyl_boxes");
    if (!fields.names.empty()) writer.add_text(SectionKind::kFieldNames, names, "field_names");
    if (!fields.tuple_names.empty()) writer.add_text(SectionKind::kFieldTupleNames, tuple_names, "field_tuple_names");
    for (const FieldSections::Frame& f : fields.frames) {
        const char* kind = f.tuples ? "field_tuples " : "field_values ";
        const std::string& name = (f.tuples ? fields.tuple_names : fields.names)[f.field].name;
        writer.add(f.tuples ? SectionKind::kFieldTuples : SectionKind::kFieldValues, std::span<const float>(f.values),
                   kind + name + " frame " + std::to_string(f.frame), {.frame_id = f.frame, .field_id = f.field});
    }
    for (const BuiltStructure& s : contents.structures) writer.add_structure(s);
    if (!contents.boundary.empty())
        writer.add(SectionKind::kBoundarySurface, std::span<const std::byte>(contents.boundary), "boundary_surface");
    writer.add_text(SectionKind::kBakeMetadata, bake, "bake_metadata");
    return writer.write(output);
}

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

BakeReport bake_archive(const HexMesh& input, const BakeConfig& config, const BakeOptions& options,
                        const std::filesystem::path& output) {
    const auto start = Clock::now();
    check_bake_config(config, "bake");
    BakeReport report;
    report.output = output;
    report.mesh_name = input.name;
    // Fail on names before any expensive step.
    const std::vector<FieldSelection> selection = select_fields(input, config);
    BakeContents contents;
    const std::string subject = options.input_text.empty() ? input.name : options.input_text;
    // 0: a periodic sector is checked against the mesh before anything is built, and stored with
    // θ = 0 in the middle of the arc it leaves empty, so that it is centred on θ = π, where the
    // fold's copy 0 is (format/geometry/periodic_fold.h).
    if (requested_copies(input, config.axis, config.periodic) != 0) {
        Step step(report, "periodicity", options.progress);
        const RequestedPeriodicity requested =
            *requested_periodicity(input, config.axis, config.periodic, config.periodic_tolerance);
        if (!requested.check.ok()) throw InputError(subject, requested.refusal());
        report.periodic = requested.check;
        report.periodic_source = requested.source();
        contents.periodic_turns = make_periodic_turns(requested.check.copies, requested.check.reach);
    }
    {  // 1 and 2: the used vertices only, in the axis frame, float32.
        Step step(report, "mesh", options.progress);
        contents.mesh = store_mesh(input, report.periodic ? turn_about_axis(config.axis, report.periodic->gap_middle)
                                                          : config.axis);
    }
    {  // 3: the stored cell bounds, after turning θ = 0 into the widest arc no cell covers.
        Step step(report, "bounds", options.progress);
        contents.bounds = compute_stored_bounds(contents.mesh.cells.view(), options.threads);
        if (report.periodic) {
            report.seam_turn = report.periodic->gap_middle;
            report.seam_gap = 2 * std::numbers::pi - report.periodic->extent;
        } else {
            const SeamPlacement seam = place_seam(contents.bounds, contents.mesh.cells.frame);
            if (seam.turn != 0) {
                contents.mesh = store_mesh(input, seam.frame);
                contents.bounds = compute_stored_bounds(contents.mesh.cells.view(), options.threads);
            }
            report.seam_turn = seam.turn;
            report.seam_gap = seam.gap;
        }
        report.storage_rounding =
            check_storage_rounding(input, contents.mesh.cells.frame, contents.bounds, options.threads);
        // Two-float positions where float32 loses cells (or when asked), in the frame just chosen;
        // a periodic fold turns points in float32, so a sector stays float32.
        report.two_float = config.positions == PositionStorage::kTwoFloat ||
                           (config.positions == PositionStorage::kAuto && !report.periodic &&
                            report.storage_rounding.needs_two_float());
        if (report.two_float && report.periodic)
            throw InputError(subject, "--positions two-float cannot be folded periodically (the fold turns points "
                                      "in float32); give --periodic none to store the whole mesh two-float");
        if (report.two_float) {
            // Asked for, every cell is located in double; chosen, only the cells float32 loses and
            // their neighbours.
            contents.mesh = store_mesh(input, contents.mesh.cells.frame, true);
            report.double_cells = config.positions == PositionStorage::kAuto
                                      ? limit_two_float(contents.mesh.cells, report.storage_rounding.lost_cells)
                                      : contents.mesh.cells.hexes.size();
            contents.bounds = compute_stored_bounds(contents.mesh.cells.view(), options.threads);
        }
        if (options.strict && !report.two_float && report.storage_rounding.cells != 0)
            throw InputError(subject, report.storage_rounding.summary() + " (--strict)");
    }
    const CellMeshView mesh = contents.mesh.cells.view();
    report.cells = mesh.hexes.size();
    report.vertices = mesh.positions.size();
    report.dropped_vertices = input.vertices.size() - mesh.positions.size();
    report.skipped_cells = input.skipped_cells;
    // 4: the requested structures, or with --structures auto a grid and a BVH in the space chosen
    // from the bounds.
    BakeConfig built = config;
    if (config.choose_space) {
        report.space_choice = choose_structure_space(mesh, contents.bounds);
        const StructureSpace space = report.space_choice->space;
        built.structures = {structure_kind(space, StructureFamily::kGrid), structure_kind(space, StructureFamily::kBvh)};
    }
    contents.structures = build_structures(built, contents.bounds, mesh, options, report);
    if (config.neighbours) {  // 4b: the faces cells share, for coherent location.
        Step step(report, "neighbours", options.progress);
        contents.neighbours = compute_face_neighbours(mesh);
        report.linked_faces = count_linked_faces(contents.neighbours);
    }
    {  // 5: the requested (field, frame) pairs.
        Step step(report, "fields", options.progress);
        contents.fields = gather_fields(input, selection, contents.mesh.kept, step);
        report.fields = contents.fields.all();
        report.skipped_arrays = input.skipped_arrays;
    }
    if (config.boundary || options.export_boundary) {  // 6: the boundary surface.
        Step step(report, "boundary", options.progress);
        contents.boundary = boundary_section(mesh, config, options);
    }
    // 7: the sections, with metadata that records the steps before it.
    const std::string metadata = archive_metadata(input, built, contents, report).dump();
    const std::string bake = bake_metadata(input, built, options, report).dump();
    {
        Step step(report, "write", options.progress);
        report.sections = write_archive(contents, metadata, bake, output);
    }
    report.file_size = std::filesystem::file_size(output);
    report.total_seconds = since(start);
    return report;
}

}  // namespace cylacc
