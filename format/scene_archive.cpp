#include "format/scene_archive.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "format/cylindrical.h"
#include "format/error.h"

namespace cylacc {
namespace {

using pass::kContent;

// Keep equal to the table "Content codes" in schemas/ARCHIVE.md (tests/bake compares them).
// The reader (this file) reports the ones marked R; cylacc-validate adds the others.
constexpr std::array kCodes = {
    FindingCode{"K001", Severity::kError, kContent, "metadata missing or malformed"},            // R
    FindingCode{"K002", Severity::kError, kContent, "metadata counts differ from the mesh sections"},  // R
    FindingCode{"K003", Severity::kError, kContent, "mesh section missing"},                     // R
    FindingCode{"K010", Severity::kError, kContent, "connectivity index out of range"},          // R
    FindingCode{"K011", Severity::kError, kContent, "position not finite"},                      // R
    FindingCode{"K012", Severity::kError, kContent, "vertex used by no cell"},                   // R
    FindingCode{"K020", Severity::kError, kContent, "per-cell bounds of the wrong count, order or flags"},  // R
    FindingCode{"K021", Severity::kError, kContent, "stored bounds do not contain the cell"},    // R
    FindingCode{"K022", Severity::kError, kContent, "stored bounds differ from bounds recomputed from the mesh"},
    FindingCode{"K030", Severity::kError, kContent, "field names missing or malformed"},         // R
    FindingCode{"K031", Severity::kError, kContent, "field values not listed in the field names"},  // R
    FindingCode{"K032", Severity::kError, kContent, "field values count differs from the vertex count"},  // R
    FindingCode{"K033", Severity::kError, kContent, "listed field frame without its section"},   // R
    FindingCode{"K040", Severity::kError, kContent, "structure incomplete"},                     // R
    FindingCode{"K041", Severity::kError, kContent, "structure header counts differ from its sections"},  // R
    FindingCode{"K042", Severity::kError, kContent, "structure space differs from its kind"},    // R
    FindingCode{"K043", Severity::kError, kContent, "grid resolution differs from the top cell count"},  // R
    FindingCode{"K044", Severity::kError, kContent, "grid top cell's leaves outside the leaf array"},  // R
    FindingCode{"K045", Severity::kError, kContent, "grid leaf range outside the references"},   // R
    FindingCode{"K046", Severity::kError, kContent, "structure reference not below the cell count"},  // R
    FindingCode{"K047", Severity::kError, kContent, "BVH child index out of range or not after its parent"},  // R
    FindingCode{"K048", Severity::kError, kContent, "BVH leaf references outside the reference array"},  // R
    FindingCode{"K049", Severity::kError, kContent, "BVH deeper than its header or the traversal limit"},  // R (header)
    FindingCode{"K050", Severity::kError, kContent, "cell unreachable through a structure"},
    FindingCode{"K051", Severity::kError, kContent, "BVH box does not contain its children or its cells"},
    FindingCode{"K052", Severity::kError, kContent, "BVH node not reached exactly once from the root"},
    FindingCode{"K053", Severity::kError, kContent, "grid leaf references not ascending"},
    FindingCode{"K060", Severity::kError, kContent, "bake metadata malformed"},                  // R
    FindingCode{"K061", Severity::kError, kContent, "boundary surface malformed"},               // R
};

std::string num(std::uint64_t v) { return std::to_string(v); }

// Counts the failures of one check over a section and reports them as one finding: the first
// example and how many there were, so a hostile file cannot flood the report.
class Tally {
public:
    Tally(ValidationReport& report, std::string_view code, std::optional<std::size_t> section)
        : report_(report), code_(code), section_(section) {}
    ~Tally() {
        if (count_ == 0) return;
        std::string message = first_;
        if (count_ > 1) message += " (and " + num(count_ - 1) + " more)";
        add_content_finding(report_, code_, message, section_);
    }
    Tally(const Tally&) = delete;
    Tally& operator=(const Tally&) = delete;
    template <class F>
    void fail(F&& describe) {
        if (count_++ == 0) first_ = describe();
    }
    std::size_t count() const { return count_; }

private:
    ValidationReport& report_;
    std::string_view code_;
    std::optional<std::size_t> section_;
    std::size_t count_ = 0;
    std::string first_;
};

std::string label(const Archive& a, std::size_t index) { return section_label(index, a.sections()[index].kind); }

// The one section of `kind` (ids 0), or nullopt; duplicates are the container's S015.
std::optional<std::size_t> find_one(const Archive& a, SectionKind kind) { return a.find(kind); }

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

// a·b·c in 64 bits, saturating: the result is only compared against array sizes.
std::uint64_t product3(const std::uint32_t r[3]) {
    std::uint64_t p = r[0];
    for (int k = 1; k < 3; ++k) {
        if (r[k] != 0 && p > UINT64_MAX / r[k]) return UINT64_MAX;
        p *= r[k];
    }
    return p;
}

bool contains(const AabbF& b, Vec3f p) {
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z && p.z <= b.hi.z;
}
bool contains(const CylBoxF& b, const Cyl<float>& c) {
    return c.r >= b.r_min && c.r <= b.r_max && c.theta >= b.theta_min && c.theta <= b.theta_max && c.h >= b.h_min &&
           c.h <= b.h_max;
}

}  // namespace

std::span<const FindingCode> content_finding_codes() { return kCodes; }

void add_content_finding(ValidationReport& report, std::string_view code, std::string message,
                         std::optional<std::uint64_t> section) {
    FindingReporter{content_finding_codes}(report, code, std::move(message), section);
}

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
    scene.index(report, options.check_content, options.check_geometry);
    if (const Finding* f = report.first_error()) throw InputError(scene.subject(), f->code + " " + f->message);
    return scene;
}

std::optional<SceneArchive> SceneArchive::check(Archive archive, ValidationReport& report, bool check_geometry) {
    SceneArchive scene(std::move(archive));
    const std::size_t errors = report.count(Severity::kError);
    scene.index(report, true, check_geometry);
    if (report.count(Severity::kError) != errors) return std::nullopt;
    return scene;
}

// Finds every content section, makes its view, and (when `check`) runs the content checks.
// Views are made only from sections whose checks passed, so a caller never gets a bad one.
void SceneArchive::index(ValidationReport& report, bool check, bool check_geometry) {
    const Archive& a = archive_;
    mesh_.frame = a.frame();
    const std::size_t errors_before = report.count(Severity::kError);
    auto failed = [&] { return report.count(Severity::kError) != errors_before; };

    // Mesh.
    const auto positions = find_one(a, SectionKind::kPositions);
    const auto hexes = find_one(a, SectionKind::kHexes);
    if (!positions || !hexes) {
        add_content_finding(report, "K003", std::string("the archive has no ") + (!positions ? "positions" : "hexes") +
                                                " section");
        return;
    }
    mesh_.positions = a.view<Vec3f>(*positions);
    mesh_.hexes = a.view<Hex>(*hexes);
    const std::size_t vertices = mesh_.positions.size(), cells = mesh_.hexes.size();

    if (const auto m = find_one(a, SectionKind::kMetadata)) {
        if (auto j = load_json(a, *m, report, "K001")) {
            if (!j->is_object() || !(*j)["cells"].is_number_unsigned() || !(*j)["vertices"].is_number_unsigned()) {
                add_content_finding(report, "K001", label(a, *m) + ": needs an object with \"cells\" and \"vertices\"", *m);
            } else {
                metadata_ = *j;
                if (check && ((*j)["cells"].get<std::uint64_t>() != cells || (*j)["vertices"].get<std::uint64_t>() != vertices))
                    add_content_finding(report, "K002",
                                        label(a, *m) + ": says " + num((*j)["cells"].get<std::uint64_t>()) + " cells and " +
                                            num((*j)["vertices"].get<std::uint64_t>()) + " vertices, the mesh sections hold " +
                                            num(cells) + " and " + num(vertices),
                                        *m);
            }
        }
    } else {
        add_content_finding(report, "K001", "the archive has no metadata section");
    }

    if (check) {
        Tally bad(report, "K010", *hexes);
        for (std::size_t c = 0; c < cells; ++c)
            for (int k = 0; k < 8; ++k) {
                const std::uint32_t v = mesh_.hexes[c][static_cast<std::size_t>(k)];
                if (v >= vertices)
                    bad.fail([&] {
                        return label(a, *hexes) + ": cell " + num(c) + " corner " + num(std::uint64_t(k)) + " is vertex " +
                               num(v) + ", but there are " + num(vertices) + " vertices";
                    });
            }
    }
    if (failed()) return;  // everything below reads corners through the connectivity
    if (check && check_geometry) {
        {
            Tally bad(report, "K011", *positions);
            for (std::size_t v = 0; v < vertices; ++v) {
                const Vec3f p = mesh_.positions[v];
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                    bad.fail([&] {
                        return label(a, *positions) + ": vertex " + num(v) + " is (" + std::to_string(p.x) + ", " +
                               std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
                    });
            }
        }
        std::vector<bool> used(vertices, false);
        for (const Hex& h : mesh_.hexes)
            for (std::uint32_t v : h) used[v] = true;
        Tally bad(report, "K012", *positions);
        for (std::size_t v = 0; v < vertices; ++v)
            if (!used[v]) bad.fail([&] { return label(a, *positions) + ": vertex " + num(v) + " is used by no cell"; });
    }

    // Per-cell bounds.
    if (const auto s = find_one(a, SectionKind::kCellAabbs)) {
        const auto boxes = a.view<AabbF>(*s);
        if (boxes.size() != cells) {
            add_content_finding(report, "K020", label(a, *s) + ": " + num(boxes.size()) + " boxes for " + num(cells) + " cells", *s);
        } else {
            if (check && check_geometry) {
                Tally bad(report, "K021", *s);
                for (std::size_t c = 0; c < cells; ++c)
                    for (std::uint32_t v : mesh_.hexes[c])
                        if (!contains(boxes[c], mesh_.positions[v])) {
                            bad.fail([&] { return label(a, *s) + ": the box of cell " + num(c) + " misses its vertex " + num(v); });
                            break;
                        }
            }
            aabbs_ = boxes;
        }
    }
    if (const auto s = find_one(a, SectionKind::kCellCylBoxes)) {
        const auto boxes = a.view<CellCylBoxRecord>(*s);
        const std::size_t errors = report.count(Severity::kError);
        if (check) {
            // Ascending cells, each once or twice, all of them: box i's cell is the previous
            // box's or the next one.
            Tally bad(report, "K020", *s);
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
                        return label(a, *s) + ": box " + num(i) + " is of cell " + num(cell) +
                               "; boxes must name every cell once or twice, in ascending order";
                    });
                }
                if ((boxes[i].flags & ~kKnownCellFlags) != 0)
                    bad.fail([&] { return label(a, *s) + ": box " + num(i) + " has reserved flag bits set"; });
            }
            if (bad.count() == 0 && expected != cells)
                bad.fail([&] { return label(a, *s) + ": boxes name " + num(expected) + " of " + num(cells) + " cells"; });
        }
        if (check && check_geometry && report.count(Severity::kError) == errors) {
            Tally bad(report, "K021", *s);
            for (std::size_t i = 0; i < boxes.size();) {
                const std::uint32_t cell = boxes[i].cell;
                const std::size_t n = i + 1 < boxes.size() && boxes[i + 1].cell == cell ? 2 : 1;
                for (std::uint32_t v : mesh_.hexes[cell]) {
                    const Cyl<float> c = to_cylindrical(mesh_.positions[v]);
                    if (!contains(boxes[i].box, c) && !(n == 2 && contains(boxes[i + 1].box, c))) {
                        bad.fail([&] {
                            return label(a, *s) + ": the cylindrical box of cell " + num(cell) + " misses its vertex " +
                                   num(v) + " at (r, θ, h) = (" + std::to_string(c.r) + ", " + std::to_string(c.theta) +
                                   ", " + std::to_string(c.h) + ")";
                        });
                        break;
                    }
                }
                i += n;
            }
        }
        if (report.count(Severity::kError) == errors) cyl_boxes_ = boxes;
    }

    // Fields.
    const auto names = find_one(a, SectionKind::kFieldNames);
    if (names) {
        try {
            const std::vector<std::byte> bytes = a.load(*names);
            fields_ = parse_field_names(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                                        label(a, *names));
        } catch (const InputError& e) {
            add_content_finding(report, "K030", e.what(), *names);
        }
    }
    for (std::size_t i = 0; i < a.sections().size(); ++i) {
        const auto& e = a.sections()[i];
        if (e.kind != static_cast<std::uint32_t>(SectionKind::kFieldValues)) continue;
        const bool listed = e.field_id < fields_.size() &&
                            std::any_of(fields_[e.field_id].frames.begin(), fields_[e.field_id].frames.end(),
                                        [&](const FieldFrame& f) { return f.id == e.frame_id; });
        if (!listed) {
            add_content_finding(report, "K031",
                                label(a, i) + ": field " + num(e.field_id) + " frame " + num(e.frame_id) +
                                    (names ? " is not listed in field_names" : ", but the archive has no field_names"),
                                i);
            continue;
        }
        if (e.count != vertices) {
            add_content_finding(report, "K032", label(a, i) + ": " + num(e.count) + " values for " + num(vertices) + " vertices", i);
            continue;
        }
        field_sections_[{e.field_id, e.frame_id}] = i;
    }
    for (std::uint32_t f = 0; f < fields_.size(); ++f)
        for (const FieldFrame& fr : fields_[f].frames)
            if (!field_sections_.count({f, fr.id}) &&
                !a.find(SectionKind::kFieldValues, fr.id, f))  // present but bad: reported above
                add_content_finding(report, "K033",
                                    "field '" + fields_[f].name + "' lists frame " + num(fr.id) + ", but no field_values section holds it",
                                    names);

    // Structures.
    for (StructureKind kind : kAllStructures) {
        const StructureSections ss = structure_sections(kind);
        const auto h = find_one(a, ss.header), n = find_one(a, ss.nodes), r = find_one(a, ss.ranges);
        const auto f = ss.refs ? find_one(a, *ss.refs) : std::optional<std::size_t>{};
        const bool grid = is_grid(kind);
        const int present = int(h.has_value()) + int(n.has_value()) + int(r.has_value()) + int(f.has_value());
        const int expected = grid ? 4 : 3;
        if (present == 0) continue;
        const std::string name = structure_name(kind);
        if (present != expected) {
            add_content_finding(report, "K040", name + ": " + num(std::uint64_t(present)) + " of its " +
                                                    num(std::uint64_t(expected)) + " sections are present");
            continue;
        }
        const std::size_t errors = report.count(Severity::kError);
        const auto space = static_cast<std::uint32_t>(structure_space(kind));
        if (grid) {
            const auto headers = a.view<GridHeader>(*h);
            GridView g{{}, a.view<GridTopCell>(*n), a.view<GridLeaf>(*r), a.view<std::uint32_t>(*f)};
            if (headers.size() != 1) {
                add_content_finding(report, "K041", label(a, *h) + ": " + num(headers.size()) + " headers, expected 1", *h);
                continue;
            }
            g.header = headers[0];
            const GridHeader& gh = g.header;
            if (check) {
                if (gh.top_cell_count != g.top.size() || gh.leaf_count != g.leaves.size() || gh.ref_count != g.refs.size())
                    add_content_finding(report, "K041",
                                        label(a, *h) + ": header counts " + num(gh.top_cell_count) + " top cells, " +
                                            num(gh.leaf_count) + " leaves, " + num(gh.ref_count) + " refs; the sections hold " +
                                            num(g.top.size()) + ", " + num(g.leaves.size()) + ", " + num(g.refs.size()),
                                        *h);
                if (gh.space != space)
                    add_content_finding(report, "K042", label(a, *h) + ": space " + num(gh.space) + " in a " + name + " header", *h);
                if (product3(gh.res) != g.top.size())
                    add_content_finding(report, "K043",
                                        label(a, *h) + ": resolution " + num(gh.res[0]) + "×" + num(gh.res[1]) + "×" +
                                            num(gh.res[2]) + " for " + num(g.top.size()) + " top cells",
                                        *h);
                {
                    Tally bad(report, "K044", *n);
                    for (std::size_t i = 0; i < g.top.size(); ++i) {
                        const GridTopCell& t = g.top[i];
                        if (t.res[0] == 0 && t.res[1] == 0 && t.res[2] == 0) continue;
                        const std::uint64_t leaves = product3(t.res);
                        if (t.res[0] == 0 || t.res[1] == 0 || t.res[2] == 0 || t.leaf_offset > g.leaves.size() ||
                            leaves > g.leaves.size() - t.leaf_offset)
                            bad.fail([&] {
                                return label(a, *n) + ": top cell " + num(i) + " has leaves [" + num(t.leaf_offset) + ", +" +
                                       num(t.res[0]) + "×" + num(t.res[1]) + "×" + num(t.res[2]) + ") of " +
                                       num(g.leaves.size());
                            });
                    }
                }
                {
                    Tally bad(report, "K045", *r);
                    for (std::size_t i = 0; i < g.leaves.size(); ++i) {
                        const GridLeaf& l = g.leaves[i];
                        if (l.start > l.end || l.end > g.refs.size())
                            bad.fail([&] {
                                return label(a, *r) + ": leaf " + num(i) + " is [" + num(l.start) + ", " + num(l.end) +
                                       ") of " + num(g.refs.size()) + " references";
                            });
                    }
                }
                Tally bad(report, "K046", *f);
                for (std::size_t i = 0; i < g.refs.size(); ++i)
                    if (g.refs[i] >= cells)
                        bad.fail([&] {
                            return label(a, *f) + ": reference " + num(i) + " is cell " + num(g.refs[i]) + " of " + num(cells);
                        });
            }
            if (report.count(Severity::kError) == errors) grids_[kind == StructureKind::cart_grid ? 0 : 1] = g;
        } else {
            const auto headers = a.view<BvhHeader>(*h);
            BvhView b{{}, a.view<BvhNode>(*n), a.view<std::uint32_t>(*r)};
            if (headers.size() != 1) {
                add_content_finding(report, "K041", label(a, *h) + ": " + num(headers.size()) + " headers, expected 1", *h);
                continue;
            }
            b.header = headers[0];
            const BvhHeader& bh = b.header;
            if (check) {
                if (bh.node_count != b.nodes.size() || bh.ref_count != b.refs.size())
                    add_content_finding(report, "K041",
                                        label(a, *h) + ": header counts " + num(bh.node_count) + " nodes, " +
                                            num(bh.ref_count) + " refs; the sections hold " + num(b.nodes.size()) + ", " +
                                            num(b.refs.size()),
                                        *h);
                if (bh.space != space)
                    add_content_finding(report, "K042", label(a, *h) + ": space " + num(bh.space) + " in a " + name + " header", *h);
                if (bh.depth >= kBvhMaxDepth)
                    add_content_finding(report, "K049",
                                        label(a, *h) + ": depth " + num(bh.depth) + ", traversal keeps at most " +
                                            num(kBvhMaxDepth) + " pending nodes",
                                        *h);
                const std::size_t count = b.nodes.size();
                Tally children(report, "K047", *n);
                Tally leaves(report, "K048", *n);
                for (std::size_t i = 0; i < count; ++i) {
                    const BvhNode& node = b.nodes[i];
                    if (node.is_leaf()) {
                        if (node.index > b.refs.size() || node.count > b.refs.size() - node.index)
                            leaves.fail([&] {
                                return label(a, *n) + ": leaf " + num(i) + " has references [" + num(node.index) + ", +" +
                                       num(node.count) + ") of " + num(b.refs.size());
                            });
                    } else if (i + 1 >= count || node.index <= i || node.index >= count) {
                        children.fail([&] {
                            return label(a, *n) + ": internal node " + num(i) + " has children " + num(i + 1) + " and " +
                                   num(node.index) + " of " + num(count) + " nodes (children must follow their parent)";
                        });
                    }
                }
                Tally bad(report, "K046", *r);
                for (std::size_t i = 0; i < b.refs.size(); ++i)
                    if (b.refs[i] >= cells)
                        bad.fail([&] {
                            return label(a, *r) + ": reference " + num(i) + " is cell " + num(b.refs[i]) + " of " + num(cells);
                        });
            }
            if (report.count(Severity::kError) == errors) bvhs_[kind == StructureKind::cart_bvh ? 0 : 1] = b;
        }
    }

    // Bake metadata and boundary surface: cold extras, checked when present.
    if (const auto s = find_one(a, SectionKind::kBakeMetadata)) {
        if (auto j = load_json(a, *s, report, "K060")) {
            if (!j->is_object()) add_content_finding(report, "K060", label(a, *s) + ": not a JSON object", *s);
            else bake_metadata_ = *j;
        }
    }
    if (const auto s = find_one(a, SectionKind::kBoundarySurface)) {
        boundary_section_ = s;
        if (check) {
            try {
                const StoredBoundarySurface surface = boundary_surface();
                Tally bad(report, "K061", *s);
                for (std::uint32_t v : surface.mesh_vertex)
                    if (v >= vertices) bad.fail([&] { return label(a, *s) + ": surface vertex names mesh vertex " + num(v); });
                for (const auto& t : surface.triangles)
                    for (std::uint32_t v : t)
                        if (v >= surface.header.vertex_count)
                            bad.fail([&] { return label(a, *s) + ": triangle corner " + num(v) + " of " +
                                                  num(surface.header.vertex_count) + " surface vertices"; });
            } catch (const InputError& e) {
                add_content_finding(report, "K061", e.what(), *s);
                boundary_section_.reset();
            }
        }
    }
}

std::vector<StructureKind> SceneArchive::structures() const {
    std::vector<StructureKind> kinds;
    for (StructureKind k : kAllStructures)
        if (is_grid(k) ? grid(k).has_value() : bvh(k).has_value()) kinds.push_back(k);
    return kinds;
}

std::optional<GridView> SceneArchive::grid(StructureKind kind) const {
    if (kind == StructureKind::cart_grid) return grids_[0];
    if (kind == StructureKind::cyl_grid) return grids_[1];
    return std::nullopt;
}

std::optional<BvhView> SceneArchive::bvh(StructureKind kind) const {
    if (kind == StructureKind::cart_bvh) return bvhs_[0];
    if (kind == StructureKind::cyl_bvh) return bvhs_[1];
    return std::nullopt;
}

std::vector<std::size_t> SceneArchive::structure_section_indices(StructureKind kind) const {
    const StructureSections ss = structure_sections(kind);
    std::vector<std::size_t> out;
    for (auto k : {std::optional(ss.header), std::optional(ss.nodes), std::optional(ss.ranges), ss.refs})
        if (k)
            if (auto i = archive_.find(*k)) out.push_back(*i);
    return out;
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
    const auto it = std::find_if(fields_.begin(), fields_.end(), [&](const FieldNameEntry& f) { return f.name == field; });
    if (it == fields_.end()) {
        std::string names;
        for (const FieldNameEntry& f : fields_) names += (names.empty() ? "" : ", ") + f.name;
        throw InputError(subject(), "no field '" + std::string(field) + "'; the archive holds " +
                                        (names.empty() ? std::string("no field") : names));
    }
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
