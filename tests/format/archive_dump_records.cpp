// archive_dump's record dump: each section decoded through Archive's typed views (the views
// SceneArchive builds on), one JSON row per record with its fields in the order of the record
// tables of schemas/ARCHIVE.md, so that tests/format/ksy_parse_test.py can compare them with
// the records the .ksy parser reads.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/bvh_layout.h"
#include "format/archive/content_layout.h"
#include "format/common/error.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/hex.h"
#include "format/archive/scene_archive.h"
#include "tests/format/archive_dump.h"

namespace cylacc::test {
namespace {

using nlohmann::json;

json vec(Vec3f v) { return json::array({v.x, v.y, v.z}); }
json vec(const std::uint32_t (&v)[3]) { return json::array({v[0], v[1], v[2]}); }

json row(float v) { return v; }
json row(std::uint32_t v) { return v; }
json row(Vec3f v) { return vec(v); }
json row(const Hex& h) { return json::array({json(h)}); }
json row(const CellNeighbourRow& n) { return json::array({json(n)}); }
json row(const PeriodicTurn& t) { return json::array({t.cos_turn, t.sin_turn, t.reach, t.reserved}); }
json row(const AabbF& b) { return json::array({vec(b.lo), vec(b.hi)}); }
json row(const CellCylBoxRecord& r) {
    const CylBoxF& b = r.box;
    return json::array({b.r_min, b.r_max, b.theta_min, b.theta_max, b.h_min, b.h_max, r.cell, r.flags});
}
json row(const GridHeader& h) {
    return json::array({vec(h.lo), h.space, vec(h.hi), h.top_cell_count, vec(h.scale), h.leaf_count, vec(h.res), h.ref_count});
}
json row(const GridTopCell& t) { return json::array({t.leaf_offset, vec(t.res)}); }
json row(const GridLeaf& l) { return json::array({l.start, l.end}); }
json row(const BvhHeader& h) { return json::array({h.space, h.node_count, h.ref_count, h.depth}); }
json row(const BvhNode& n) { return json::array({vec(n.lo), n.index, vec(n.hi), n.count}); }

// The section's elements as T, viewed in place or, for a zstd section, in its decoded bytes.
template <class T>
json records(const Archive& a, std::size_t i) {
    std::vector<std::byte> loaded;
    std::span<const T> items;
    if (a.sections()[i].codec == static_cast<std::uint8_t>(archive::Codec::kZstd)) {
        loaded = a.load(i);
        items = a.view<T>(i, loaded);
    } else {
        items = a.view<T>(i);
    }
    json out = json::array();
    for (const T& item : items) out.push_back(row(item));
    return out;
}

json text(const Archive& a, std::size_t i) {
    const std::vector<std::byte> bytes = a.load(i);
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

json boundary(const SceneArchive& scene) {
    const StoredBoundarySurface s = scene.boundary_surface();
    const BoundarySurfaceHeader& h = s.header;
    json positions = json::array();
    for (Vec3f p : s.positions) positions.push_back(vec(p));
    return {{"header", json::array({h.vertex_count, h.triangle_count, h.quad_count, h.reserved})},
            {"positions", positions},
            {"mesh_vertex", s.mesh_vertex},
            {"triangles", s.triangles}};
}

json section(const Archive& a, std::size_t i, const std::optional<SceneArchive>& scene) {
    using K = SectionKind;
    switch (static_cast<K>(a.sections()[i].kind)) {
    case K::kMetadata:
    case K::kFieldNames:
    case K::kFieldTupleNames:
    case K::kBakeMetadata: return text(a, i);
    case K::kPositions: return records<Vec3f>(a, i);
    case K::kPositionResiduals: return records<Vec3f>(a, i);
    case K::kHexes: return records<Hex>(a, i);
    case K::kCellNeighbours: return records<CellNeighbourRow>(a, i);
    case K::kPeriodicTurns: return records<PeriodicTurn>(a, i);
    case K::kCellAabbs: return records<AabbF>(a, i);
    case K::kCellCylBoxes: return records<CellCylBoxRecord>(a, i);
    case K::kFieldValues:
    case K::kFieldTuples: return records<float>(a, i);
    case K::kCartGridHeader:
    case K::kCylGridHeader: return records<GridHeader>(a, i);
    case K::kCartGridTopCells:
    case K::kCylGridTopCells: return records<GridTopCell>(a, i);
    case K::kCartGridLeafRanges:
    case K::kCylGridLeafRanges: return records<GridLeaf>(a, i);
    case K::kDoubleCells:
    case K::kCartGridRefs:
    case K::kCylGridRefs:
    case K::kCartBvhLeafRefs:
    case K::kCylBvhLeafRefs: return records<std::uint32_t>(a, i);
    case K::kCartBvhHeader:
    case K::kCylBvhHeader: return records<BvhHeader>(a, i);
    case K::kCartBvhNodes:
    case K::kCylBvhNodes: return records<BvhNode>(a, i);
    case K::kBoundarySurface: return scene ? boundary(*scene) : json(nullptr);
    }
    return nullptr;
}

}  // namespace

json archive_records(const std::filesystem::path& path) {
    const Archive archive = Archive::open(path);
    // The boundary surface is decoded by SceneArchive; the format tests' samples are no scenes.
    std::optional<SceneArchive> scene;
    try {
        scene.emplace(SceneArchive::open(path));
    } catch (const InputError&) {
    }
    json sections = json::array();
    for (std::size_t i = 0; i < archive.sections().size(); ++i) sections.push_back(section(archive, i, scene));
    return {{"scene", scene.has_value()}, {"sections", sections}};
}

}  // namespace cylacc::test
