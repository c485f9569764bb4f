#include "preprocess/structures/structure_stats.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

#include "preprocess/structures/structure_boxes.h"

namespace cylacc {
namespace {

std::uint64_t mesh_bytes(const CellMeshView& mesh) {
    return mesh.positions.size() * sizeof(Vec3f) + mesh.hexes.size() * sizeof(Hex);
}

// The rows both families have, of a TwoLevelGrid or a Bvh.
template <class Structure>
StructureStats common_stats(StructureFamily family, const Structure& built, const CellMeshView& mesh,
                            std::span<const CellBounds<float>> bounds) {
    const auto space = static_cast<StructureSpace>(built.header.space);
    StructureStats s;
    s.kind = structure_kind(space, family);
    s.cells = built.source_cells;
    s.build_seconds = built.build_seconds;
    s.structure_bytes = built.bytes();
    s.mesh_bytes = mesh_bytes(mesh);
    s.bounds_area = bounds_surface_area(bounds, space);
    return s;
}

}  // namespace

double bounds_surface_area(std::span<const CellBounds<float>> bounds, StructureSpace space) {
    double total = 0.0;
    Box3f boxes[2];
    for (const CellBounds<float>& b : bounds) {
        const int k = structure_boxes(b, space, boxes);
        for (int j = 0; j < k; ++j) total += box_area(boxes[j], space);
    }
    return total;
}

double hex_surface_area(const CellMeshView& mesh) {
    double total = 0.0;
    for (const Hex& hex : mesh.hexes) {
        for (const auto& face : kHexFaces) {
            Vec3d c[4];
            for (int k = 0; k < 4; ++k) {
                const Vec3f p = mesh.positions[hex[static_cast<std::size_t>(face[static_cast<std::size_t>(k)])]];
                c[k] = {p.x, p.y, p.z};
            }
            const Vec3d m = 0.25 * (c[0] + c[1] + c[2] + c[3]);
            for (int k = 0; k < 4; ++k) total += 0.5 * length(cross(c[k] - m, c[(k + 1) % 4] - m));
        }
    }
    return total;
}

StructureStats grid_stats(const TwoLevelGrid& grid, const CellMeshView& mesh,
                          std::span<const CellBounds<float>> bounds) {
    StructureStats s = common_stats(StructureFamily::kGrid, grid, mesh, bounds);
    for (int a = 0; a < 3; ++a) s.top_resolution[static_cast<std::size_t>(a)] = grid.header.res[a];
    s.top_cells = grid.top.size();
    s.nonempty_top_cells = static_cast<std::uint64_t>(std::count_if(
        grid.top.begin(), grid.top.end(), [](const GridTopCell& t) { return t.res[0] != 0; }));
    s.grid_cells = grid.leaves.size();
    s.references = grid.refs.size();
    std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
    for (const GridLeaf& l : grid.leaves) {
        lo = std::min(lo, l.end - l.start);
        hi = std::max(hi, l.end - l.start);
    }
    s.refs_per_cell_min = grid.leaves.empty() ? 0 : lo;
    s.refs_per_cell_max = hi;
    s.refs_per_cell_mean = grid.leaves.empty() ? 0.0 : double(grid.refs.size()) / double(grid.leaves.size());
    return s;
}

StructureStats bvh_stats(const Bvh& bvh, const CellMeshView& mesh, std::span<const CellBounds<float>> bounds) {
    StructureStats s = common_stats(StructureFamily::kBvh, bvh, mesh, bounds);
    s.tree_levels = bvh.nodes.empty() ? 0 : bvh.header.depth + 1;
    s.nodes = bvh.nodes.size();
    s.leaves = static_cast<std::uint64_t>(
        std::count_if(bvh.nodes.begin(), bvh.nodes.end(), [](const BvhNode& n) { return n.is_leaf(); }));
    s.bounding_volumes = bvh.refs.size();
    return s;
}

nlohmann::json StructureStats::to_json() const {
    nlohmann::json j = {
        {"name", name()},
        {"space", structure_space_name(structure_space(kind))},
        {"cells", cells},
        {"build_seconds", build_seconds},
        {"structure_bytes", structure_bytes},
        {"mesh_bytes", mesh_bytes},
        {"structure_mib", structure_mib()},
        {"total_mib", total_mib()},
        {"bytes_per_cell", cells ? double(structure_bytes) / double(cells) : 0.0},
        {"bounds_surface_area", bounds_area},
    };
    if (hex_area > 0.0) j["hex_surface_area"] = hex_area;
    if (is_grid()) {
        j["top_resolution"] = top_resolution;
        j["top_cells"] = top_cells;
        j["nonempty_top_cells"] = nonempty_top_cells;
        j["grid_cells"] = grid_cells;
        j["refs_per_grid_cell"] = {{"min", refs_per_cell_min}, {"max", refs_per_cell_max},
                                   {"mean", refs_per_cell_mean}};
        j["references"] = references;
    } else {
        j["tree_levels"] = tree_levels;
        j["nodes"] = nodes;
        j["leaves"] = leaves;
        j["bounding_volumes"] = bounding_volumes;
    }
    return j;
}

void print_stats_table(std::ostream& os, std::span<const StructureStats> stats) {
    auto row = [&](const char* label, auto&& cell) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%-28s", label);
        os << buf;
        for (const StructureStats& s : stats) {
            std::snprintf(buf, sizeof buf, " %20s", cell(s).c_str());
            os << buf;
        }
        os << '\n';
    };
    auto num = [](double v, const char* fmt) {
        char b[64];
        std::snprintf(b, sizeof b, fmt, v);
        return std::string(b);
    };
    auto count = [](std::uint64_t v) {
        std::string digits = std::to_string(v), out;
        for (std::size_t i = 0; i < digits.size(); ++i) {
            if (i != 0 && (digits.size() - i) % 3 == 0) out += ',';
            out += digits[i];
        }
        return out;
    };
    const bool any_grid = std::any_of(stats.begin(), stats.end(), [](const auto& s) { return s.is_grid(); });
    const bool any_bvh = std::any_of(stats.begin(), stats.end(), [](const auto& s) { return !s.is_grid(); });
    row("structure", [](const StructureStats& s) { return std::string(s.name()); });
    row("mesh cells", [&](const StructureStats& s) { return count(s.cells); });
    if (any_grid) {
        row("top grid resolution", [](const StructureStats& s) {
            return s.is_grid() ? std::to_string(s.top_resolution[0]) + "x" + std::to_string(s.top_resolution[1]) +
                                   "x" + std::to_string(s.top_resolution[2])
                             : std::string("-");
        });
        row("cells per grid cell", [](const StructureStats& s) {
            return s.is_grid() ? std::to_string(s.refs_per_cell_min) + "-" + std::to_string(s.refs_per_cell_max)
                             : std::string("-");
        });
        row("number of grid cells", [&](const StructureStats& s) { return s.is_grid() ? count(s.grid_cells) : "-"; });
        row("references in total", [&](const StructureStats& s) { return s.is_grid() ? count(s.references) : "-"; });
    }
    if (any_bvh) {
        row("tree levels", [](const StructureStats& s) { return s.is_grid() ? "-" : std::to_string(s.tree_levels); });
        row("number of BVH nodes", [&](const StructureStats& s) { return s.is_grid() ? "-" : count(s.nodes); });
        row("bounding volumes in total", [&](const StructureStats& s) { return s.is_grid() ? "-" : count(s.bounding_volumes); });
    }
    row("memory MiB", [&](const StructureStats& s) { return num(s.structure_mib(), "%.1f"); });
    row("memory with mesh MiB", [&](const StructureStats& s) { return num(s.total_mib(), "%.1f"); });
    row("bytes per cell", [&](const StructureStats& s) {
        return num(s.cells ? double(s.structure_bytes) / double(s.cells) : 0.0, "%.1f");
    });
    row("bounding volume area", [&](const StructureStats& s) { return num(s.bounds_area, "%.4g"); });
    if (std::any_of(stats.begin(), stats.end(), [](const auto& s) { return s.hex_area > 0.0; }))
        row("hexahedra area", [&](const StructureStats& s) { return num(s.hex_area, "%.4g"); });
    row("build time s", [&](const StructureStats& s) { return num(s.build_seconds, "%.2f"); });
}

}  // namespace cylacc
