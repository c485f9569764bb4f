// archive_dump --locate: the C++ locator's answers for tests/format/spec_reader_test.py, which
// locates the same points with a reader written from schemas/ARCHIVE.md alone.
#include <fstream>
#include <type_traits>
#include <string>
#include <vector>

#include "format/common/error.h"
#include "format/geometry/locate.h"
#include "format/archive/scene_archive.h"
#include "tests/format/archive_dump.h"

namespace cylacc::test {
namespace {

using nlohmann::json;

std::vector<Vec3f> read_points(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    const auto size = std::filesystem::file_size(path);
    if (!in || size % sizeof(Vec3f) != 0) throw InputError(path.string(), "not a file of f32 triples");
    std::vector<Vec3f> points(size / sizeof(Vec3f));
    in.read(reinterpret_cast<char*>(points.data()), static_cast<std::streamsize>(size));
    if (!in) throw InputError(path.string(), "cannot read the points");
    return points;
}

json answer(std::uint32_t cell, const LocateCounters& c) {
    return {{"cell", cell == kNoCell ? json(nullptr) : json(cell)},
            {"cells_tested", c.cells_tested},
            {"internal_nodes_visited", c.internal_nodes_visited},
            {"leaf_nodes_visited", c.leaf_nodes_visited},
            {"invalid_references", c.invalid_references}};
}

// One structure's answers, point by point; `View` is a GridView or a BvhView.
template <class View>
json locate_all(const View& view, const CellMeshView& mesh, const std::vector<Vec3f>& points) {
    json out = json::array();
    for (Vec3f p : points) {
        LocateCounters c;
        const std::uint32_t cell = locate(view, mesh, p, c);
        json a = answer(cell, c);
        if constexpr (std::is_same_v<View, GridView>) {
            const std::uint32_t leaf = grid_find_leaf(view, structure_coordinates(view.header.space, p));
            a["leaf"] = leaf == kNoGridLeaf ? json(nullptr) : json(leaf);
        }
        out.push_back(a);
    }
    return out;
}

}  // namespace

json locate_points(const std::filesystem::path& archive, const std::filesystem::path& points_path) {
    const SceneArchive scene = SceneArchive::open(archive);
    const std::vector<Vec3f> points = read_points(points_path);
    json structures = json::object();
    for (StructureKind kind : scene.structures()) {
        // Named by the kind of the structure's header section, as the spec names them.
        const std::string name = section_kind_name(static_cast<std::uint32_t>(structure_sections(kind).header));
        if (const auto grid = scene.grid(kind)) structures[name] = locate_all(*grid, scene.mesh(), points);
        if (const auto bvh = scene.bvh(kind)) structures[name] = locate_all(*bvh, scene.mesh(), points);
    }
    json cylindrical = json::array();
    for (Vec3f p : points) {
        const Cyl<float> c = to_cylindrical(p);
        cylindrical.push_back(json::array({c.r, c.theta, c.h}));
    }
    return {{"points", points.size()}, {"structures", structures}, {"cylindrical", cylindrical}};
}

}  // namespace cylacc::test
