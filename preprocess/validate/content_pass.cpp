#include "preprocess/validate/content_pass.h"

#include <string>

#include "format/common/error.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/structures/structure_boxes.h"

namespace cylacc {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

std::optional<std::size_t> first_section(const SceneArchive& scene, StructureKind kind, std::size_t which) {
    const auto indices = scene.structure_section_indices(kind);
    return which < indices.size() ? std::optional(indices[which]) : std::nullopt;
}

Box3f node_box(const BvhNode& n) { return {n.lo, n.hi}; }

void check_unreached(const std::vector<bool>& reached, const std::string& name, ValidationReport& report,
                     std::optional<std::size_t> section) {
    std::size_t missing = 0, first = 0;
    for (std::size_t c = 0; c < reached.size(); ++c)
        if (!reached[c] && missing++ == 0) first = c;
    if (missing != 0)
        add_content_finding(report, "K050",
                            name + ": " + num(missing) + " of " + num(reached.size()) + " cells are unreachable, the first cell " +
                                num(first),
                            section);
}

void check_grid(const SceneArchive& scene, StructureKind kind, const GridView& g, ValidationReport& report) {
    const std::string name = structure_name(kind);
    std::vector<bool> reached(scene.cell_count(), false);
    for (std::uint32_t r : g.refs) reached[r] = true;  // refs < cells: the reader checked
    check_unreached(reached, name, report, first_section(scene, kind, 3));
    std::size_t bad = 0, first = 0;
    for (std::size_t i = 0; i < g.leaves.size(); ++i) {
        const GridLeaf& l = g.leaves[i];
        for (std::uint32_t k = l.start + 1; k < l.end; ++k)
            if (g.refs[k] <= g.refs[k - 1]) {
                if (bad++ == 0) first = i;
                break;
            }
    }
    if (bad != 0)
        add_content_finding(report, "K053", name + ": " + num(bad) + " leaves, the first leaf " + num(first) +
                                                ", hold references out of ascending order",
                            first_section(scene, kind, 2));
}

void check_bvh(const SceneArchive& scene, StructureKind kind, const BvhView& b,
               const std::vector<CellBounds<float>>& bounds, ValidationReport& report) {
    const std::string name = structure_name(kind);
    const auto nodes_section = first_section(scene, kind, 1);
    const std::size_t count = b.nodes.size();
    std::vector<bool> reached_cell(scene.cell_count(), false);
    std::vector<std::uint8_t> visits(count, 0);
    const auto space = structure_space(kind);
    std::size_t shared = 0, box_bad = 0, first_box_bad = 0;
    std::uint32_t max_depth = 0;
    if (count != 0) {
        // Children follow their parents (the reader checked), so this walk terminates; a node
        // reached twice is not descended again, which bounds it by the node count.
        std::vector<std::pair<std::uint32_t, std::uint32_t>> stack = {{0u, 0u}};  // (node, depth)
        while (!stack.empty()) {
            const auto [i, depth] = stack.back();
            stack.pop_back();
            if (visits[i]++ != 0) {
                ++shared;
                continue;
            }
            max_depth = std::max(max_depth, depth);
            const BvhNode& n = b.nodes[i];
            const Box3f box = node_box(n);
            if (n.is_leaf()) {
                for (std::uint32_t k = n.index; k < n.index + n.count; ++k) {
                    const std::uint32_t cell = b.refs[k];
                    reached_cell[cell] = true;
                    if (!bounds.empty()) {
                        Box3f cell_boxes[2];
                        const int m = structure_boxes(bounds[cell], space, cell_boxes);
                        bool inside = false;
                        for (int j = 0; j < m; ++j) inside = inside || box.contains(cell_boxes[j]);
                        if (!inside && box_bad++ == 0) first_box_bad = i;
                    }
                }
            } else {
                for (const std::uint32_t child : {i + 1, n.index}) {
                    if (!box.contains(node_box(b.nodes[child])) && box_bad++ == 0) first_box_bad = i;
                    stack.emplace_back(child, depth + 1);
                }
            }
        }
    }
    std::size_t unreached = 0;
    for (std::uint8_t v : visits) unreached += v == 0;
    if (shared != 0 || unreached != 0)
        add_content_finding(report, "K052",
                            name + ": " + num(shared) + " nodes reached more than once, " + num(unreached) +
                                " never reached from the root",
                            nodes_section);
    if (box_bad != 0)
        add_content_finding(report, "K051",
                            name + ": " + num(box_bad) + " boxes not contained in their parent's, the first under node " +
                                num(first_box_bad),
                            nodes_section);
    if (max_depth > b.header.depth || max_depth >= kBvhMaxDepth)
        add_content_finding(report, "K049",
                            name + ": the tree is " + num(max_depth) + " levels deep below the root, its header says " +
                                num(b.header.depth) + " (traversal limit " + num(kBvhMaxDepth) + ")",
                            first_section(scene, kind, 0));
    check_unreached(reached_cell, name, report, first_section(scene, kind, 2));
}

}  // namespace

std::vector<CellBounds<float>> stored_cell_bounds(const SceneArchive& scene,
                                                  const std::vector<CellBounds<float>>& recomputed) {
    std::vector<CellBounds<float>> out = recomputed;
    out.resize(scene.cell_count());
    const auto aabbs = scene.cell_aabbs();
    for (std::size_t c = 0; c < aabbs.size() && c < out.size(); ++c) out[c].box = aabbs[c];
    const auto boxes = scene.cell_cyl_boxes();
    for (std::size_t i = 0; i < boxes.size();) {
        const std::uint32_t c = boxes[i].cell;
        const std::size_t n = i + 1 < boxes.size() && boxes[i + 1].cell == c ? 2 : 1;
        if (c < out.size()) {
            out[c].cyl[0] = boxes[i].box;
            if (n == 2) out[c].cyl[1] = boxes[i + 1].box;
            out[c].cyl_count = static_cast<std::uint8_t>(n);
            out[c].flags = static_cast<std::uint8_t>(boxes[i].flags);
        }
        i += n;
    }
    return out;
}

// K063: the stored neighbours are those the mesh's shared faces give (compute_face_neighbours is
// deterministic, so equal means entry for entry).
void check_neighbours(const SceneArchive& scene, ValidationReport& report) {
    const std::span<const std::uint32_t> stored = scene.cell_neighbours();
    if (stored.empty()) return;
    const std::vector<CellNeighbourRow> rows = compute_face_neighbours(scene.mesh());
    const std::span<const std::uint32_t> expected = flat_neighbours(rows);
    std::size_t bad = 0, first = 0;
    for (std::size_t i = 0; i < stored.size() && i < expected.size(); ++i)
        if (stored[i] != expected[i] && bad++ == 0) first = i;
    if (bad != 0)
        add_content_finding(report, "K063",
                            "cell_neighbours: " + num(bad) + " entries differ from the mesh's shared faces, the first at cell " +
                                num(first / kHexFaceCount) + " face " + num(first % kHexFaceCount) + " (stored " +
                                num(stored[first]) + ", the mesh gives " + num(expected[first]) + ")",
                            scene.archive().find(SectionKind::kCellNeighbours));
}

std::vector<CellBounds<float>> check_content_deep(const SceneArchive& scene, ValidationReport& report, unsigned threads) {
    std::vector<CellBounds<float>> bounds;
    try {
        bounds = compute_stored_bounds(scene.mesh(), threads);
    } catch (const InputError& e) {
        add_content_finding(report, "K022", std::string("bounds cannot be recomputed from the mesh: ") + e.problem());
    }
    if (!bounds.empty()) {
        const auto aabbs = scene.cell_aabbs();
        const auto aabb_section = scene.archive().find(SectionKind::kCellAabbs);
        std::size_t bad = 0, first = 0;
        for (std::size_t c = 0; c < aabbs.size(); ++c)
            if (!(aabbs[c] == bounds[c].box) && bad++ == 0) first = c;
        if (bad != 0)
            add_content_finding(report, "K022",
                                "cell_aabbs: " + num(bad) + " boxes differ from the recomputed ones, the first of cell " + num(first),
                                aabb_section);
        const auto boxes = scene.cell_cyl_boxes();
        const auto cyl_section = scene.archive().find(SectionKind::kCellCylBoxes);
        bad = 0;
        for (std::size_t i = 0; i < boxes.size();) {
            const std::uint32_t c = boxes[i].cell;
            const std::size_t n = i + 1 < boxes.size() && boxes[i + 1].cell == c ? 2 : 1;
            const CellBounds<float>& b = bounds[c];
            bool same = n == b.cyl_count && boxes[i].flags == b.flags && boxes[i].box == b.cyl[0];
            if (same && n == 2) same = boxes[i + 1].box == b.cyl[1] && boxes[i + 1].flags == b.flags;
            if (!same && bad++ == 0) first = c;
            i += n;
        }
        if (bad != 0)
            add_content_finding(report, "K022",
                                "cell_cyl_boxes: the boxes of " + num(bad) + " cells differ from the recomputed ones, the first of cell " +
                                    num(first),
                                cyl_section);
    }
    check_neighbours(scene, report);
    for (StructureKind kind : scene.structures()) {
        if (const auto g = scene.grid(kind)) check_grid(scene, kind, *g, report);
        if (const auto b = scene.bvh(kind)) check_bvh(scene, kind, *b, bounds, report);
    }
    return bounds;
}

}  // namespace cylacc
