#include "format/archive/scene_archive.h"

#include <algorithm>

#include "format/common/error.h"

// SceneArchive's indexing of the acceleration structures: for each kind, its sections found
// together, its header read, then the grid's or the BVH's content checks (K040–K049 of
// schemas/ARCHIVE.md). A view is made only of a structure whose checks passed.

namespace cylacc {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

std::string label(const Archive& a, std::size_t index) { return section_label(index, a.sections()[index].kind); }

// a·b·c in 64 bits, saturating: the result is only compared against array sizes.
std::uint64_t product3(const std::uint32_t r[3]) {
    std::uint64_t p = r[0];
    for (int k = 1; k < 3; ++k) {
        if (r[k] != 0 && p > UINT64_MAX / r[k]) return UINT64_MAX;
        p *= r[k];
    }
    return p;
}

// The sections of one stored structure (structure_sections() names their kinds; a BVH has no
// separate reference section: its `ranges` are its references).
struct StoredSections {
    std::size_t header = 0;
    std::size_t nodes = 0;
    std::size_t ranges = 0;
    std::optional<std::size_t> refs;
};

// nullopt when the archive holds no section of `kind`, and (K040) when it holds only some.
std::optional<StoredSections> find_structure_sections(const Archive& a, StructureKind kind, ValidationReport& report) {
    const StructureSections ss = structure_sections(kind);
    const auto h = a.find(ss.header), n = a.find(ss.nodes), r = a.find(ss.ranges);
    const auto f = ss.refs ? a.find(*ss.refs) : std::optional<std::size_t>{};
    const int present = int(h.has_value()) + int(n.has_value()) + int(r.has_value()) + int(f.has_value());
    const int expected = is_grid(kind) ? 4 : 3;
    if (present == 0) return std::nullopt;
    if (present != expected) {
        add_content_finding(report, "K040", std::string(structure_name(kind)) + ": " + num(std::uint64_t(present)) + " of its " +
                                                num(std::uint64_t(expected)) + " sections are present");
        return std::nullopt;
    }
    return StoredSections{*h, *n, *r, f};
}

// The view of a structure with its one header (K041 when the header section holds another
// count), once `run_checks` (when `check`) has added no error.
template <class View, class Header, class Checks>
std::optional<View> checked_view(View view, std::span<const Header> headers, const Archive& a, std::size_t section,
                                 bool check, ValidationReport& report, Checks&& run_checks) {
    if (headers.size() != 1) {
        add_content_finding(report, "K041", label(a, section) + ": " + num(headers.size()) + " headers, expected 1",
                            section);
        return std::nullopt;
    }
    view.header = headers[0];
    const std::size_t errors = report.count(Severity::kError);
    if (check) run_checks(view);
    if (report.count(Severity::kError) != errors) return std::nullopt;
    return view;
}

// K042: the header's space is its kind's.
void check_space(std::uint32_t space, StructureKind kind, const Archive& a, std::size_t section, ValidationReport& report) {
    if (space != static_cast<std::uint32_t>(structure_space(kind)))
        add_content_finding(report, "K042",
                            label(a, section) + ": space " + num(space) + " in a " + structure_name(kind) + " header", section);
}

// K046: every reference names an existing cell.
void check_references(std::span<const std::uint32_t> refs, std::size_t cells, const Archive& a, std::size_t section,
                      ValidationReport& report) {
    FindingTally bad(report, "K046", section);
    for (std::size_t i = 0; i < refs.size(); ++i)
        if (refs[i] >= cells)
            bad.fail([&] { return label(a, section) + ": reference " + num(i) + " is cell " + num(refs[i]) + " of " + num(cells); });
}

// K041, K042, K043: the header's counts, space and top resolution agree with the sections.
void check_grid_header(const GridView& g, StructureKind kind, const Archive& a, std::size_t section,
                       ValidationReport& report) {
    const GridHeader& gh = g.header;
    if (gh.top_cell_count != g.top.size() || gh.leaf_count != g.leaves.size() || gh.ref_count != g.refs.size())
        add_content_finding(report, "K041",
                            label(a, section) + ": header counts " + num(gh.top_cell_count) + " top cells, " +
                                num(gh.leaf_count) + " leaves, " + num(gh.ref_count) + " refs; the sections hold " +
                                num(g.top.size()) + ", " + num(g.leaves.size()) + ", " + num(g.refs.size()),
                            section);
    check_space(gh.space, kind, a, section, report);
    if (product3(gh.res) != g.top.size())
        add_content_finding(report, "K043",
                            label(a, section) + ": resolution " + num(gh.res[0]) + "×" + num(gh.res[1]) + "×" +
                                num(gh.res[2]) + " for " + num(g.top.size()) + " top cells",
                            section);
}

// K044: a top cell is empty (resolution 0×0×0) or its leaves lie inside the leaf array.
void check_grid_top_cells(const GridView& g, const Archive& a, std::size_t section, ValidationReport& report) {
    FindingTally bad(report, "K044", section);
    for (std::size_t i = 0; i < g.top.size(); ++i) {
        const GridTopCell& t = g.top[i];
        if (t.res[0] == 0 && t.res[1] == 0 && t.res[2] == 0) continue;
        const std::uint64_t leaves = product3(t.res);
        if (t.res[0] == 0 || t.res[1] == 0 || t.res[2] == 0 || t.leaf_offset > g.leaves.size() ||
            leaves > g.leaves.size() - t.leaf_offset)
            bad.fail([&] {
                return label(a, section) + ": top cell " + num(i) + " has leaves [" + num(t.leaf_offset) + ", +" +
                       num(t.res[0]) + "×" + num(t.res[1]) + "×" + num(t.res[2]) + ") of " + num(g.leaves.size());
            });
    }
}

// K045: a leaf's [start, end) lies inside the references.
void check_grid_leaves(const GridView& g, const Archive& a, std::size_t section, ValidationReport& report) {
    FindingTally bad(report, "K045", section);
    for (std::size_t i = 0; i < g.leaves.size(); ++i) {
        const GridLeaf& l = g.leaves[i];
        if (l.start > l.end || l.end > g.refs.size())
            bad.fail([&] {
                return label(a, section) + ": leaf " + num(i) + " is [" + num(l.start) + ", " + num(l.end) + ") of " +
                       num(g.refs.size()) + " references";
            });
    }
}

std::optional<GridView> index_grid(const Archive& a, StructureKind kind, const StoredSections& s, std::size_t cells,
                                   bool check, ValidationReport& report) {
    const auto headers = a.view<GridHeader>(s.header);
    const GridView g{{}, a.view<GridTopCell>(s.nodes), a.view<GridLeaf>(s.ranges), a.view<std::uint32_t>(*s.refs)};
    return checked_view(g, headers, a, s.header, check, report, [&](const GridView& grid) {
        check_grid_header(grid, kind, a, s.header, report);
        check_grid_top_cells(grid, a, s.nodes, report);
        check_grid_leaves(grid, a, s.ranges, report);
        check_references(grid.refs, cells, a, *s.refs, report);
    });
}

// K041, K042, K049: the header's counts and space agree with the sections, and its depth with
// the traversal's stack.
void check_bvh_header(const BvhView& b, StructureKind kind, const Archive& a, std::size_t section,
                      ValidationReport& report) {
    const BvhHeader& bh = b.header;
    if (bh.node_count != b.nodes.size() || bh.ref_count != b.refs.size())
        add_content_finding(report, "K041",
                            label(a, section) + ": header counts " + num(bh.node_count) + " nodes, " + num(bh.ref_count) +
                                " refs; the sections hold " + num(b.nodes.size()) + ", " + num(b.refs.size()),
                            section);
    check_space(bh.space, kind, a, section, report);
    if (bh.depth >= kBvhMaxDepth)
        add_content_finding(report, "K049",
                            label(a, section) + ": depth " + num(bh.depth) + ", traversal keeps at most " +
                                num(kBvhMaxDepth) + " pending nodes",
                            section);
}

// K047, K048: an internal node's children (the next node and `index`) lie after it and inside
// the node array, so that no path can cycle; a leaf's references lie inside the reference array.
// The tallies report when they go out of scope, the last made first: K048, then K047.
void check_bvh_nodes(const BvhView& b, const Archive& a, std::size_t section, ValidationReport& report) {
    const std::size_t count = b.nodes.size();
    FindingTally children(report, "K047", section);
    FindingTally leaves(report, "K048", section);
    for (std::size_t i = 0; i < count; ++i) {
        const BvhNode& node = b.nodes[i];
        if (node.is_leaf()) {
            if (node.index > b.refs.size() || node.count > b.refs.size() - node.index)
                leaves.fail([&] {
                    return label(a, section) + ": leaf " + num(i) + " has references [" + num(node.index) + ", +" +
                           num(node.count) + ") of " + num(b.refs.size());
                });
        } else if (i + 1 >= count || node.index <= i || node.index >= count) {
            children.fail([&] {
                return label(a, section) + ": internal node " + num(i) + " has children " + num(i + 1) + " and " +
                       num(node.index) + " of " + num(count) + " nodes (children must follow their parent)";
            });
        }
    }
}

std::optional<BvhView> index_bvh(const Archive& a, StructureKind kind, const StoredSections& s, std::size_t cells,
                                 bool check, ValidationReport& report) {
    const auto headers = a.view<BvhHeader>(s.header);
    const BvhView b{{}, a.view<BvhNode>(s.nodes), a.view<std::uint32_t>(s.ranges)};
    return checked_view(b, headers, a, s.header, check, report, [&](const BvhView& bvh) {
        check_bvh_header(bvh, kind, a, s.header, report);
        // The references' finding comes before the nodes', as the reader has always reported them.
        check_references(bvh.refs, cells, a, s.ranges, report);
        check_bvh_nodes(bvh, a, s.nodes, report);
    });
}

}  // namespace

void SceneArchive::index_structures(ValidationReport& report, const ContentChecks& checks) {
    for (StructureKind kind : kAllStructures) {
        const auto sections = find_structure_sections(archive_, kind, report);
        if (!sections) continue;
        if (is_grid(kind))
            grids_[kind == StructureKind::cart_grid ? 0 : 1] =
                index_grid(archive_, kind, *sections, cell_count(), checks.content, report);
        else
            bvhs_[kind == StructureKind::cart_bvh ? 0 : 1] =
                index_bvh(archive_, kind, *sections, cell_count(), checks.content, report);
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

StructureKind choose_structure(const SceneArchive& archive, std::optional<StructureKind> requested) {
    const std::vector<StructureKind> stored = archive.structures();
    if (requested) {
        if (std::find(stored.begin(), stored.end(), *requested) != stored.end()) return *requested;
        std::string names;
        for (StructureKind k : stored) names += (names.empty() ? "" : ", ") + std::string(structure_name(k));
        throw InputError(archive.subject(), std::string("the archive holds no ") + structure_name(*requested) +
                                                (names.empty() ? "; it holds no structure at all"
                                                               : "; it holds " + names) +
                                                " (bake with --structures " + structure_name(*requested) + ")");
    }
    // The cylindrical structures do less work per sample on rotating-machinery meshes (the
    // paper's Tables 2 and 3), and a BVH visits fewer cells than a grid.
    for (StructureKind k : {StructureKind::cyl_bvh, StructureKind::cyl_grid, StructureKind::cart_bvh,
                            StructureKind::cart_grid})
        if (std::find(stored.begin(), stored.end(), k) != stored.end()) return k;
    throw InputError(archive.subject(), "the archive holds no acceleration structure (bake with --structures)");
}

}  // namespace cylacc
