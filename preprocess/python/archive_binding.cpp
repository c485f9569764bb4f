// cylacc._core.Archive: a memory-mapped .cylacc archive, its sections as read-only numpy views of
// the mapping, and point location and probes through runtime/probe (the same code as cylacc-probe).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include "binding.h"
#include "format/archive/scene_archive.h"
#include "format/common/error.h"
#include "format/common/parallel.h"
#include "runtime/probe/point_probe.h"

namespace cylacc::python {
namespace {

using Points = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;

// A read-only view of `count` rows of `columns` elements of T at `data`, kept alive by `owner`.
template <class T>
nb::ndarray<nb::numpy, const T> mapped_view(const void* data, std::size_t count, std::size_t columns, nb::handle owner) {
    const std::size_t shape[2] = {count, columns};
    return nb::ndarray<nb::numpy, const T>(data, columns == 1 ? 1 : 2, shape, owner);
}

std::optional<StructureKind> structure_option(const std::optional<std::string>& name) {
    if (!name) return std::nullopt;
    if (const std::optional<StructureKind> kind = parse_structure_name(*name)) return kind;
    throw InputError("structure", "expected one of " + structure_names("or") + ", got '" + *name + "'");
}

Interpolation interpolation_option(const std::string& name) {
    if (const std::optional<Interpolation> i = parse_interpolation_name(name)) return *i;
    throw InputError("interpolation", "expected trilinear, idw or constant, got '" + name + "'");
}

// The (N, 3) float64 array as world points (Vec3d is three doubles, as a row is).
std::span<const Vec3d> world_points(const Points& points) {
    static_assert(sizeof(Vec3d) == 3 * sizeof(double));
    return {reinterpret_cast<const Vec3d*>(points.data()), points.shape(0)};
}

// Points (N, 3) in world coordinates checked and located; without the GIL.
PointLocations locate_world(const ArchiveHandle& a, const Points& points, const LocateRequest& request) {
    nb::gil_scoped_release unlocked;
    check_finite_points(world_points(points), "points", request.threads);
    return locate_points(a.scene, AxisFramePoints(a.scene, world_points(points)), request);
}

// Cell ids as Python sees them, -1 for kNoCell: the uint32 ids themselves read as int32 (kNoCell is
// -1 there) while every id fits, else converted to int64.
nb::object cell_ids(const SceneArchive& scene, OutputArray<std::uint32_t>&& cells, unsigned threads) {
    const std::size_t n = cells.size();
    if (std::uint64_t{scene.cell_count()} * scene.periodic_copies() <= std::uint64_t{std::numeric_limits<std::int32_t>::max()})
        return nb::cast(owned_array<std::int32_t>(std::move(cells), {n}));
    std::vector<std::int64_t> ids(n);
    {
        nb::gil_scoped_release unlocked;
        parallel_chunks(n, resolve_thread_count(threads), 1 << 16, [&](std::size_t begin, std::size_t end, unsigned) {
            for (std::size_t i = begin; i < end; ++i) ids[i] = cells[i] == kNoCell ? -1 : std::int64_t{cells[i]};
        });
    }
    return nb::cast(owned_array<std::int64_t>(std::move(ids), {n}));
}

nb::tuple locate(const ArchiveHandle& a, const Points& points, const std::optional<std::string>& structure, bool hint,
                 unsigned threads) {
    PointLocations located = locate_world(a, points, {structure_option(structure), hint, threads});
    const std::size_t n = located.cells.size();
    name_wheel_cells(a.scene, located, threads);
    return nb::make_tuple(cell_ids(a.scene, std::move(located.cells), threads),
                          owned_array<float>(std::move(located.uvw), {n, 3}), structure_name(located.structure));
}

nb::tuple probe(ArchiveHandle& a, const Points& points, const std::vector<std::string>& fields, std::uint32_t frame,
                const std::string& interpolation, const std::optional<std::string>& structure, bool hint,
                unsigned threads) {
    const Interpolation how = interpolation_option(interpolation);
    std::vector<ProbeField> probed;
    for (const std::string& f : fields) probed.push_back({f, frame});
    PointLocations located = locate_world(a, points, {structure_option(structure), hint, threads});
    std::vector<double> values;
    {
        nb::gil_scoped_release unlocked;
        const std::lock_guard lock(a.cold_frames);
        values = probe_values(a.scene, AxisFramePoints(a.scene, world_points(points)), located, probed, how, threads);
    }
    const std::size_t n = located.cells.size();
    name_wheel_cells(a.scene, located, threads);
    return nb::make_tuple(owned_array<double>(std::move(values), {n, probed.size()}),
                          cell_ids(a.scene, std::move(located.cells), threads));
}

nb::object field_view(nb::handle self, const std::string& field, std::uint32_t frame) {
    ArchiveHandle& a = nb::cast<ArchiveHandle&>(self);
    std::span<const float> values;
    std::size_t components = 1;
    {
        const std::lock_guard lock(a.cold_frames);
        values = a.scene.field_values(field, frame);
        components = a.scene.field(field).components;
    }
    return nb::cast(mapped_view<float>(values.data(), values.size() / components, components, self));
}

std::string fields_json(const SceneArchive& s) {
    nlohmann::json out = nlohmann::json::array();
    for (const FieldNameEntry& f : s.fields()) {
        nlohmann::json frames = nlohmann::json::array();
        for (const FieldFrame& fr : f.frames) {
            const std::optional<std::size_t> section = s.field_section(f.name, fr.id);
            const bool hot =
                section && s.archive().sections()[*section].codec == static_cast<std::uint8_t>(archive::Codec::kNone);
            frames.push_back({{"id", fr.id}, {"time", fr.time}, {"mapped", hot}});
        }
        out.push_back({{"name", f.name}, {"association", f.association}, {"components", f.components},
                       {"frames", frames}});
    }
    return out.dump();
}

std::string statistics_json(const SceneArchive& s) {
    nlohmann::json structures = nlohmann::json::object();
    for (StructureKind k : s.structures()) {
        std::uint64_t bytes = 0;
        for (std::size_t i : s.structure_section_indices(k)) bytes += s.archive().sections()[i].stored_size;
        structures[structure_name(k)] = {{"bytes", bytes}};
    }
    return nlohmann::json{{"cells", s.cell_count()},
                          {"vertices", s.vertex_count()},
                          {"file_size", s.archive().bytes().size()},
                          {"sections", s.archive().sections().size()},
                          {"has_neighbours", !s.cell_neighbours().empty()},
                          {"periodic_copies", s.periodic_copies()},
                          {"structures", structures},
                          {"metadata", s.metadata()},
                          {"bake_metadata", s.bake_metadata()}}
        .dump();
}

std::string axis_frame_json(const SceneArchive& s) {
    const AxisFrame& f = s.mesh().frame;
    const auto v = [](const Vec3d& p) { return nlohmann::json::array({p.x, p.y, p.z}); };
    return nlohmann::json{{"origin", v(f.origin)}, {"e1", v(f.e1)}, {"e2", v(f.e2)}, {"e3", v(f.e3)}}.dump();
}

}  // namespace

void bind_archive(nb::module_& m) {
    nb::class_<ArchiveHandle>(m, "Archive")
        .def_static(
            "open",
            [](const std::filesystem::path& path) {
                nb::gil_scoped_release unlocked;
                return std::make_unique<ArchiveHandle>(SceneArchive::open(path));
            },
            nb::arg("path"))
        .def_prop_ro("path", [](const ArchiveHandle& a) { return a.scene.subject(); })
        .def_prop_ro("cell_count", [](const ArchiveHandle& a) { return a.scene.cell_count(); })
        .def_prop_ro("vertex_count", [](const ArchiveHandle& a) { return a.scene.vertex_count(); })
        .def("structures",
             [](const ArchiveHandle& a) {
                 std::vector<std::string> names;
                 for (StructureKind k : a.scene.structures()) names.emplace_back(structure_name(k));
                 return names;
             })
        .def("fields_json", [](const ArchiveHandle& a) { return fields_json(a.scene); })
        .def("statistics_json", [](const ArchiveHandle& a) { return statistics_json(a.scene); })
        .def("axis_frame_json", [](const ArchiveHandle& a) { return axis_frame_json(a.scene); })
        .def("mapping",
             [](const ArchiveHandle& a) {
                 const std::span<const std::byte> bytes = a.scene.archive().bytes();
                 return nb::make_tuple(reinterpret_cast<std::uintptr_t>(bytes.data()), bytes.size());
             })
        .def("positions",
             [](nb::handle self) {
                 const CellMeshView mesh = nb::cast<ArchiveHandle&>(self).scene.mesh();
                 return mapped_view<float>(mesh.positions.data(), mesh.positions.size(), 3, self);
             })
        .def("hexahedra",
             [](nb::handle self) {
                 const CellMeshView mesh = nb::cast<ArchiveHandle&>(self).scene.mesh();
                 return mapped_view<std::uint32_t>(mesh.hexes.data(), mesh.hexes.size(), 8, self);
             })
        .def("field_values", &field_view, nb::arg("field"), nb::arg("frame"))
        .def("locate", &locate, nb::arg("points"), nb::arg("structure").none(), nb::arg("hint"), nb::arg("threads"))
        .def("probe", &probe, nb::arg("points"), nb::arg("fields"), nb::arg("frame"), nb::arg("interpolation"),
             nb::arg("structure").none(), nb::arg("hint"), nb::arg("threads"));
}

}  // namespace cylacc::python
