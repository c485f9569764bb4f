#include "format/archive/scene_archive.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "format/geometry/cylindrical.h"
#include "format/common/error.h"

// SceneArchive's opening and the indexing of everything but the acceleration structures (those
// are in format/archive/scene_structures.cpp): the mesh, the metadata, the per-cell bounds, the fields
// and the cold extras, each found, checked and only then given a view.

namespace cylacc {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

// Enough digits to tell every float from its neighbours (std::to_string's six decimals show a
// residual of 1e-9 as 0.000000).
std::string digits(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", v);
    return text;
}

std::string label(const Archive& a, std::size_t index) { return section_label(index, a.sections()[index].kind); }

std::optional<nlohmann::json> load_json(const Archive& a, std::size_t index, ValidationReport& report,
                                        std::string_view code) {
    try {
        const std::vector<std::byte> bytes = a.load(index);
        const auto* text = reinterpret_cast<const char*>(bytes.data());
        nlohmann::json j = nlohmann::json::parse(text, text + bytes.size());
        return j;
    } catch (const nlohmann::json::exception& e) {
        add_content_finding(report, code, label(a, index) + ": not valid JSON: " + e.what(), index);
    } catch (const InputError& e) {
        add_content_finding(report, code, label(a, index) + ": " + e.problem(), index);
    }
    return std::nullopt;
}

bool contains(const AabbF& b, Vec3f p) {
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z && p.z <= b.hi.z;
}
bool contains(const CylBoxF& b, const Cyl<float>& c) {
    return c.r >= b.r_min && c.r <= b.r_max && c.theta >= b.theta_min && c.theta <= b.theta_max && c.h >= b.h_min &&
           c.h <= b.h_max;
}

// The two sections every archive has (ids 0; duplicates are the container's S015).
struct MeshSections {
    std::size_t positions = 0;
    std::size_t hexes = 0;
};

std::optional<MeshSections> find_mesh_sections(const Archive& a, ValidationReport& report) {
    const auto positions = a.find(SectionKind::kPositions);
    const auto hexes = a.find(SectionKind::kHexes);
    if (!positions || !hexes) {
        add_content_finding(report, "K003", std::string("the archive has no ") + (!positions ? "positions" : "hexes") +
                                                " section");
        return std::nullopt;
    }
    return MeshSections{*positions, *hexes};
}

// K010: every corner names an existing vertex.
void check_connectivity(const Archive& a, const CellMeshView& mesh, std::size_t section, ValidationReport& report) {
    const std::size_t vertices = mesh.positions.size();
    FindingTally bad(report, "K010", section);
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        for (int k = 0; k < 8; ++k) {
            const std::uint32_t v = mesh.hexes[c][static_cast<std::size_t>(k)];
            if (v >= vertices)
                bad.fail([&] {
                    return label(a, section) + ": cell " + num(c) + " corner " + num(std::uint64_t(k)) + " is vertex " +
                           num(v) + ", but there are " + num(vertices) + " vertices";
                });
        }
}

// K011, K012: every position is finite and used by some cell. Reads the connectivity, so only
// after check_connectivity passed.
void check_vertices(const Archive& a, const CellMeshView& mesh, std::size_t section, ValidationReport& report) {
    const std::size_t vertices = mesh.positions.size();
    {
        FindingTally bad(report, "K011", section);
        for (std::size_t v = 0; v < vertices; ++v) {
            const Vec3f p = mesh.positions[v];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                bad.fail([&] {
                    return label(a, section) + ": vertex " + num(v) + " is (" + std::to_string(p.x) + ", " +
                           std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
                });
        }
    }
    std::vector<bool> used(vertices, false);
    for (const Hex& h : mesh.hexes)
        for (std::uint32_t v : h) used[v] = true;
    FindingTally bad(report, "K012", section);
    for (std::size_t v = 0; v < vertices; ++v)
        if (!used[v]) bad.fail([&] { return label(a, section) + ": vertex " + num(v) + " is used by no cell"; });
}

// K021 for the Cartesian boxes: each contains its cell's corners.
void check_aabbs_contain_cells(const Archive& a, const CellMeshView& mesh, std::size_t section,
                               std::span<const AabbF> boxes, ValidationReport& report) {
    FindingTally bad(report, "K021", section);
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        for (std::uint32_t v : mesh.hexes[c])
            if (!contains(boxes[c], mesh.positions[v])) {
                bad.fail([&] { return label(a, section) + ": the box of cell " + num(c) + " misses its vertex " + num(v); });
                break;
            }
}

// K020 for the cylindrical boxes: ascending cells, each once or twice, all of them (box i's cell
// is the previous box's or the next one), and no reserved flag bit.
void check_cyl_box_order(const Archive& a, std::size_t cells, std::size_t section,
                         std::span<const CellCylBoxRecord> boxes, ValidationReport& report) {
    FindingTally bad(report, "K020", section);
    std::uint64_t expected = 0;  // the next cell that must appear
    std::size_t run = 0;         // boxes of the current cell so far
    for (std::size_t i = 0; i < boxes.size() && bad.count() == 0; ++i) {
        const std::uint32_t cell = boxes[i].cell;
        if (cell + std::uint64_t{1} == expected && run < 2) {
            ++run;
        } else if (cell == expected) {
            ++expected;
            run = 1;
        } else {
            bad.fail([&] {
                return label(a, section) + ": box " + num(i) + " is of cell " + num(cell) +
                       "; boxes must name every cell once or twice, in ascending order";
            });
        }
        if ((boxes[i].flags & ~kKnownCellFlags) != 0)
            bad.fail([&] { return label(a, section) + ": box " + num(i) + " has reserved flag bits set"; });
    }
    if (bad.count() == 0 && expected != cells)
        bad.fail([&] { return label(a, section) + ": boxes name " + num(expected) + " of " + num(cells) + " cells"; });
}

// K021 for the cylindrical boxes: each corner of a cell, converted to (r, θ, h) as the shader
// does, lies in one of the cell's boxes. Needs the order check_cyl_box_order establishes.
void check_cyl_boxes_contain_cells(const Archive& a, const CellMeshView& mesh, std::size_t section,
                                   std::span<const CellCylBoxRecord> boxes, ValidationReport& report) {
    FindingTally bad(report, "K021", section);
    for (std::size_t i = 0; i < boxes.size();) {
        const std::uint32_t cell = boxes[i].cell;
        const std::size_t n = i + 1 < boxes.size() && boxes[i + 1].cell == cell ? 2 : 1;
        for (std::uint32_t v : mesh.hexes[cell]) {
            const Cyl<float> c = to_cylindrical(mesh.positions[v]);
            if (!contains(boxes[i].box, c) && !(n == 2 && contains(boxes[i + 1].box, c))) {
                bad.fail([&] {
                    return label(a, section) + ": the cylindrical box of cell " + num(cell) + " misses its vertex " +
                           num(v) + " at (r, θ, h) = (" + std::to_string(c.r) + ", " + std::to_string(c.theta) +
                           ", " + std::to_string(c.h) + ")";
                });
                break;
            }
        }
        i += n;
    }
}

}  // namespace

SceneArchive SceneArchive::open(const std::filesystem::path& path, const SceneArchiveOptions& options) {
    return make(Archive::open(path, options.limits), options);
}

SceneArchive SceneArchive::from_bytes(std::span<const std::byte> bytes, std::string subject,
                                      const SceneArchiveOptions& options) {
    return make(Archive::from_bytes(bytes, std::move(subject), options.limits), options);
}

SceneArchive SceneArchive::make(Archive archive, const SceneArchiveOptions& options) {
    if (options.verify_checksums) archive.verify();
    SceneArchive scene(std::move(archive));
    ValidationReport report(scene.subject());
    scene.index(report, {options.check_content, options.check_content && options.check_geometry});
    if (const Finding* f = report.first_error()) throw InputError(scene.subject(), f->code + " " + f->message);
    return scene;
}

std::optional<SceneArchive> SceneArchive::check(Archive archive, ValidationReport& report, bool check_geometry) {
    SceneArchive scene(std::move(archive));
    const std::size_t errors = report.count(Severity::kError);
    scene.index(report, {true, check_geometry});
    if (report.count(Severity::kError) != errors) return std::nullopt;
    return scene;
}

void SceneArchive::index(ValidationReport& report, const ContentChecks& checks) {
    mesh_.frame = archive_.frame();
    const std::size_t errors_before = report.count(Severity::kError);
    const auto mesh = find_mesh_sections(archive_, report);
    if (!mesh) return;
    mesh_.positions = archive_.view<Vec3f>(mesh->positions);
    mesh_.hexes = archive_.view<Hex>(mesh->hexes);
    index_metadata(report, checks);
    if (checks.content) check_connectivity(archive_, mesh_, mesh->hexes, report);
    if (report.count(Severity::kError) != errors_before) return;  // everything below reads corners through the connectivity
    if (checks.geometry) check_vertices(archive_, mesh_, mesh->positions, report);
    index_cell_bounds(report, checks);
    index_cell_neighbours(report, checks);
    index_periodic_turns(report, checks);
    index_position_residuals(report);
    index_double_cells(report);
    index_fields(report, checks);
    index_structures(report, checks);
    index_cold_extras(report, checks);
}

// K001, K002: the metadata is an object with the mesh sections' counts.
void SceneArchive::index_metadata(ValidationReport& report, const ContentChecks& checks) {
    const Archive& a = archive_;
    const auto m = a.find(SectionKind::kMetadata);
    if (!m) {
        add_content_finding(report, "K001", "the archive has no metadata section");
        return;
    }
    auto j = load_json(a, *m, report, "K001");
    if (!j) return;
    if (!j->is_object() || !(*j)["cells"].is_number_unsigned() || !(*j)["vertices"].is_number_unsigned()) {
        add_content_finding(report, "K001", label(a, *m) + ": needs an object with \"cells\" and \"vertices\"", *m);
        return;
    }
    metadata_ = *j;
    const std::uint64_t cells = (*j)["cells"].get<std::uint64_t>(), vertices = (*j)["vertices"].get<std::uint64_t>();
    if (checks.content && (cells != cell_count() || vertices != vertex_count()))
        add_content_finding(report, "K002",
                            label(a, *m) + ": says " + num(cells) + " cells and " + num(vertices) +
                                " vertices, the mesh sections hold " + num(cell_count()) + " and " + num(vertex_count()),
                            *m);
}

// K020, K021: one AABB per cell; one or two cylindrical boxes per cell in ascending order; each
// containing its cell.
void SceneArchive::index_cell_bounds(ValidationReport& report, const ContentChecks& checks) {
    const Archive& a = archive_;
    if (const auto s = a.find(SectionKind::kCellAabbs)) {
        const auto boxes = a.view<AabbF>(*s);
        if (boxes.size() != cell_count()) {
            add_content_finding(report, "K020",
                                label(a, *s) + ": " + num(boxes.size()) + " boxes for " + num(cell_count()) + " cells", *s);
        } else {
            if (checks.geometry) check_aabbs_contain_cells(a, mesh_, *s, boxes, report);
            aabbs_ = boxes;
        }
    }
    if (const auto s = a.find(SectionKind::kCellCylBoxes)) {
        const auto boxes = a.view<CellCylBoxRecord>(*s);
        const std::size_t errors = report.count(Severity::kError);
        if (checks.content) check_cyl_box_order(a, cell_count(), *s, boxes, report);
        if (checks.geometry && report.count(Severity::kError) == errors)
            check_cyl_boxes_contain_cells(a, mesh_, *s, boxes, report);
        if (report.count(Severity::kError) == errors) cyl_boxes_ = boxes;
    }
}

// K030–K033 (field_names, field_values) and K034–K038 (field_tuple_names, field_tuples): each
// table parses, and it and its value sections list each other; only a frame listed in both and
// of the right count gets a section. One name across both tables is one field (K034 otherwise).
void SceneArchive::index_fields(ValidationReport& report, const ContentChecks& checks) {
    const Archive& a = archive_;
    struct Table {
        FieldTable table;
        SectionKind names_kind, values_kind;
        const char *names, *values, *malformed, *unlisted, *count, *missing;
    };
    static constexpr Table kTables[] = {
        {FieldTable::kPointScalars, SectionKind::kFieldNames, SectionKind::kFieldValues, "field_names", "field_values",
         "K030", "K031", "K032", "K033"},
        {FieldTable::kTuples, SectionKind::kFieldTupleNames, SectionKind::kFieldTuples, "field_tuple_names",
         "field_tuples", "K034", "K035", "K036", "K037"},
    };
    for (const Table& t : kTables) {
        const auto names = a.find(t.names_kind);
        std::vector<FieldNameEntry> entries;
        if (names) {
            try {
                const std::vector<std::byte> bytes = a.load(*names);
                entries = parse_field_names(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                                            label(a, *names), t.table);
                for (const FieldNameEntry& f : entries)
                    for (const FieldNameEntry& other : fields_)
                        if (other.name == f.name)
                            throw InputError(label(a, *names), "field '" + f.name + "' is also in field_names");
            } catch (const InputError& e) {
                add_content_finding(report, t.malformed, e.what(), *names);
                entries.clear();
            }
        }
        const auto first = static_cast<std::uint32_t>(fields_.size());  // this table's field 0
        for (std::size_t i = 0; i < a.sections().size(); ++i) {
            const auto& e = a.sections()[i];
            if (e.kind != static_cast<std::uint32_t>(t.values_kind)) continue;
            const bool listed = e.field_id < entries.size() &&
                                std::any_of(entries[e.field_id].frames.begin(), entries[e.field_id].frames.end(),
                                            [&](const FieldFrame& f) { return f.id == e.frame_id; });
            if (!listed) {
                add_content_finding(report, t.unlisted,
                                    label(a, i) + ": field " + num(e.field_id) + " frame " + num(e.frame_id) +
                                        (names ? std::string(" is not listed in ") + t.names
                                               : std::string(", but the archive has no ") + t.names),
                                    i);
                continue;
            }
            const FieldNameEntry& f = entries[e.field_id];
            const std::size_t tuples = f.per_cell() ? cell_count() : vertex_count();
            if (e.count != std::uint64_t{tuples} * f.components) {
                add_content_finding(report, t.count,
                                    label(a, i) + ": " + num(e.count) + " values for " + num(tuples) +
                                        (f.per_cell() ? " cells" : " vertices") +
                                        (f.components == 1 ? std::string() : " of " + num(f.components) + " components"),
                                    i);
                continue;
            }
            // Cell fields and vectors are 1.2 data, checked finite (a scalar point field of 1.0 may
            // hold NaN where its writer had no value; it renders as no sample).
            if (t.table == FieldTable::kTuples && checks.content &&
                e.codec == static_cast<std::uint8_t>(archive::Codec::kNone)) {
                const std::span<const float> v = a.view<float>(i);
                const auto bad = std::find_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); });
                if (bad != v.end()) {
                    add_content_finding(report, "K038",
                                        label(a, i) + ": field '" + f.name + "' value " +
                                            num(static_cast<std::size_t>(bad - v.begin())) + " is not finite",
                                        i);
                    continue;
                }
            }
            field_sections_[{first + e.field_id, e.frame_id}] = i;
        }
        for (std::uint32_t f = 0; f < entries.size(); ++f)
            for (const FieldFrame& fr : entries[f].frames)
                if (!field_sections_.count({first + f, fr.id}) &&
                    !a.find(t.values_kind, fr.id, f))  // present but bad: reported above
                    add_content_finding(report, t.missing,
                                        "field '" + entries[f].name + "' lists frame " + num(fr.id) + ", but no " +
                                            t.values + " section holds it",
                                        names);
        fields_.insert(fields_.end(), entries.begin(), entries.end());
    }
}

// K062: one row of 6 entries per cell, each kNoCell or another cell. The walks only need the
// indices in range (they check them anyway); a cell across its own face would make one step a
// no-op, so it is refused as the sign of a broken writer.
void SceneArchive::index_cell_neighbours(ValidationReport& report, const ContentChecks& checks) {
    const Archive& a = archive_;
    const auto s = a.find(SectionKind::kCellNeighbours);
    if (!s) return;
    const std::span<const CellNeighbourRow> rows = a.view<CellNeighbourRow>(*s);
    if (rows.size() != cell_count()) {
        add_content_finding(report, "K062", label(a, *s) + ": " + num(rows.size()) + " rows for " + num(cell_count()) + " cells", *s);
        return;
    }
    const std::span<const std::uint32_t> n = flat_neighbours(rows);
    if (checks.content) {
        FindingTally bad(report, "K062", *s);
        for (std::size_t i = 0; i < n.size(); ++i) {
            const std::size_t cell = i / kHexFaceCount;
            if (n[i] == gpu::kNoCell || (n[i] < cell_count() && n[i] != cell)) continue;
            bad.fail([&] {
                return label(a, *s) + ": cell " + num(cell) + " face " + num(i % kHexFaceCount) + " names cell " +
                       num(n[i]) + (n[i] == cell ? ", itself" : " of " + num(cell_count()));
            });
        }
        if (bad.count() != 0) return;
    }
    neighbours_ = n;
}

// K064: N records, kPeriodicMinCopies ≤ N ≤ kPeriodicMaxCopies, each the float turn
// make_periodic_turns gives bit for bit with a reach from 1 to kPeriodicMaxReach, and (with the
// geometry checks) every vertex within the reach: θ within (R + ½)·α of π, so that the fold's
// tries cover the stored sector. Checked whatever else the options skip: a fold by a wrong turn
// would put samples in the wrong copy without any index going out of range.
void SceneArchive::index_periodic_turns(ValidationReport& report, const ContentChecks& checks) {
    const Archive& a = archive_;
    const auto s = a.find(SectionKind::kPeriodicTurns);
    if (!s) return;
    const std::span<const PeriodicTurn> turns = a.view<PeriodicTurn>(*s);
    if (turns.size() < kPeriodicMinCopies || turns.size() > kPeriodicMaxCopies) {
        add_content_finding(report, "K064", label(a, *s) + ": " + num(turns.size()) + " copies; a periodic archive has " +
                                                num(kPeriodicMinCopies) + " to " + num(kPeriodicMaxCopies), *s);
        return;
    }
    const auto copies = static_cast<std::uint32_t>(turns.size());
    const std::uint32_t reach = turns[0].reach;
    if (reach < 1 || reach > kPeriodicMaxReach) {
        add_content_finding(report, "K064", label(a, *s) + ": reach " + num(reach) + "; it is 1 to " +
                                                num(kPeriodicMaxReach), *s);
        return;
    }
    const std::vector<PeriodicTurn> expected = make_periodic_turns(copies, reach);
    for (std::size_t k = 0; k < turns.size(); ++k) {
        if (std::memcmp(&turns[k], &expected[k], sizeof(PeriodicTurn)) == 0) continue;
        add_content_finding(report, "K064", label(a, *s) + ": copy " + num(k) + " turns by (" +
                                                std::to_string(turns[k].cos_turn) + ", " + std::to_string(turns[k].sin_turn) +
                                                ") with reach " + num(turns[k].reach) + ", not by " + num(k) + " · 2π/" +
                                                num(copies) + " with reach " + num(reach), *s);
        return;
    }
    if (checks.content && checks.geometry) {
        const double alpha = 2 * std::numbers::pi / copies, allowed = (reach + 0.5) * alpha;
        for (std::size_t v = 0; v < mesh_.positions.size(); ++v) {
            const Vec3f p = mesh_.positions[v];
            if (p.x == 0 && p.y == 0) continue;  // on the axis: in every copy
            const double off = std::abs(double(to_cylindrical(p).theta) - std::numbers::pi);
            if (off <= allowed) continue;
            add_content_finding(report, "K064", label(a, *s) + ": vertex " + num(v) + " lies " +
                                                    std::to_string(off * 180 / std::numbers::pi) +
                                                    "° from θ = 180°, beyond the fold's reach of " +
                                                    std::to_string(allowed * 180 / std::numbers::pi) + "°", *s);
            return;
        }
    }
    periodic_turns_ = turns;
}

// K065: one residual per position, each finite and at most half the float32 spacing at its
// position (what split_point gives), and no periodic turns beside them (the fold turns points
// in float32, which two-float positions would outrun). Checked whatever the options skip: the
// predicate reads a residual for every corner it reads.
void SceneArchive::index_position_residuals(ValidationReport& report) {
    const Archive& a = archive_;
    const auto s = a.find(SectionKind::kPositionResiduals);
    if (!s) return;
    const std::span<const Vec3f> residuals = a.view<Vec3f>(*s);
    if (residuals.size() != mesh_.positions.size()) {
        add_content_finding(report, "K065", label(a, *s) + ": " + num(residuals.size()) + " residuals for " +
                                                num(mesh_.positions.size()) + " positions", *s);
        return;
    }
    if (!periodic_turns_.empty()) {
        add_content_finding(report, "K065", label(a, *s) + ": two-float positions in a periodic archive", *s);
        return;
    }
    for (std::size_t v = 0; v < residuals.size(); ++v) {
        const Vec3f hi = mesh_.positions[v], lo = residuals[v];
        for (int k = 0; k < 3; ++k) {
            const double h = std::abs(double(hi[k]));
            const double half_spacing = 0.5 * (double(std::nextafter(float(h), INFINITY)) - h);
            if (std::abs(double(lo[k])) <= half_spacing) continue;  // false for a NaN or an infinity too
            add_content_finding(report, "K065", label(a, *s) + ": vertex " + num(v) + " has residual " +
                                                    digits(lo[k]) + " on coordinate " + num(std::uint64_t(k)) +
                                                    ", beyond " + digits(half_spacing) +
                                                    ", half the float32 spacing at " + digits(hi[k]), *s);
            return;
        }
    }
    mesh_.residuals = residuals;
}

// K066: the cells located in double, only beside position residuals (a float32 archive has no
// double to locate in), a bit per cell in ceil(cells / 32) words, no bit set past the last cell,
// and only zero residuals at the corners of a cell not in the set: a vertex has one geometry,
// hi + lo, which a cell tested in float on hi would not see. Checked whatever the options skip,
// as K065 is.
void SceneArchive::index_double_cells(ValidationReport& report) {
    const Archive& a = archive_;
    const auto s = a.find(SectionKind::kDoubleCells);
    if (!s) return;
    if (a.find(SectionKind::kPositionResiduals) == std::nullopt) {
        add_content_finding(report, "K066", label(a, *s) + ": double cells without position residuals", *s);
        return;
    }
    if (mesh_.residuals.empty()) return;  // the residuals were refused (K065)
    const std::span<const std::uint32_t> words = a.view<std::uint32_t>(*s);
    const std::size_t cells = mesh_.hexes.size(), expected = (cells + 31) / 32;
    if (words.size() != expected) {
        add_content_finding(report, "K066", label(a, *s) + ": " + num(words.size()) + " words for " + num(cells) +
                                                " cells, which need " + num(expected), *s);
        return;
    }
    if (cells % 32 != 0 && (words.back() >> (cells % 32)) != 0) {
        add_content_finding(report, "K066", label(a, *s) + ": bits set past the last cell, " + num(cells - 1), *s);
        return;
    }
    for (std::size_t c = 0; c < cells; ++c) {
        if (cell_bit(words, c)) continue;
        for (const std::uint32_t v : mesh_.hexes[c]) {
            if (v >= mesh_.residuals.size()) continue;  // K010's to report, where the options ask for it
            const Vec3f lo = mesh_.residuals[v];
            if (lo.x == 0 && lo.y == 0 && lo.z == 0) continue;
            add_content_finding(report, "K066", label(a, *s) + ": cell " + num(c) + " is located in float but its vertex " +
                                                    num(v) + " has a nonzero residual", *s);
            return;
        }
    }
    mesh_.double_cells = words;
}

// K060, K061: the bake metadata and the boundary surface, cold extras checked when present.
void SceneArchive::index_cold_extras(ValidationReport& report, const ContentChecks& checks) {
    const Archive& a = archive_;
    if (const auto s = a.find(SectionKind::kBakeMetadata)) {
        if (auto j = load_json(a, *s, report, "K060")) {
            if (!j->is_object()) add_content_finding(report, "K060", label(a, *s) + ": not a JSON object", *s);
            else bake_metadata_ = *j;
        }
    }
    const auto s = a.find(SectionKind::kBoundarySurface);
    if (!s) return;
    boundary_section_ = s;
    if (!checks.content) return;
    try {
        const StoredBoundarySurface surface = boundary_surface();
        FindingTally bad(report, "K061", *s);
        for (std::uint32_t v : surface.mesh_vertex)
            if (v >= vertex_count()) bad.fail([&] { return label(a, *s) + ": surface vertex names mesh vertex " + num(v); });
        for (const auto& t : surface.triangles)
            for (std::uint32_t v : t)
                if (v >= surface.header.vertex_count)
                    bad.fail([&] {
                        return label(a, *s) + ": triangle corner " + num(v) + " of " + num(surface.header.vertex_count) +
                               " surface vertices";
                    });
    } catch (const InputError& e) {
        add_content_finding(report, "K061", e.what(), *s);
        boundary_section_.reset();
    }
}

const FieldNameEntry& SceneArchive::field(std::string_view name) const {
    const auto it = std::find_if(fields_.begin(), fields_.end(), [&](const FieldNameEntry& f) { return f.name == name; });
    if (it != fields_.end()) return *it;
    std::string names;
    for (const FieldNameEntry& f : fields_) names += (names.empty() ? "" : ", ") + f.name;
    throw InputError(subject(), "no field '" + std::string(name) + "'; the archive holds " +
                                    (names.empty() ? std::string("no field") : names));
}

std::optional<std::size_t> SceneArchive::field_section(std::string_view field, std::uint32_t frame) const {
    for (std::uint32_t f = 0; f < fields_.size(); ++f)
        if (fields_[f].name == field) {
            auto it = field_sections_.find({f, frame});
            if (it == field_sections_.end()) return std::nullopt;
            return it->second;
        }
    return std::nullopt;
}

std::span<const float> SceneArchive::field_values(std::string_view field, std::uint32_t frame) const {
    const FieldNameEntry* it = &this->field(field);
    const auto index = field_section(field, frame);
    if (!index) {
        std::string frames;
        for (const FieldFrame& f : it->frames) frames += (frames.empty() ? "" : ", ") + num(f.id);
        throw InputError(subject(), "field '" + it->name + "' has no frame " + num(frame) + "; the archive holds frames " +
                                        (frames.empty() ? std::string("none") : frames));
    }
    if (archive_.sections()[*index].codec == static_cast<std::uint8_t>(archive::Codec::kNone))
        return archive_.view<float>(*index);
    auto cached = loaded_.find(*index);
    if (cached == loaded_.end()) cached = loaded_.emplace(*index, archive_.load(*index)).first;
    return archive_.view<float>(*index, cached->second);
}

StoredBoundarySurface SceneArchive::boundary_surface() const {
    if (!boundary_section_) throw InputError(subject(), "the archive has no boundary_surface section");
    const std::size_t index = *boundary_section_;
    return decode_boundary_surface(archive_.load(index), subject(), label(archive_, index));
}

}  // namespace cylacc
