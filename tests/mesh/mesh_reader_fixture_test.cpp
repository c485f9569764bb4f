// Reading files written by third-party writers (VTK's and meshio's, see data/make_fixtures.py)
// and comparing with the sidecar the script computed from the arrays it handed the writer.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>

#include <cgnslib.h>
#include <nlohmann/json.hpp>

#include "mesh_test_support.h"
#include "preprocess/mesh/mesh_reader.h"

using namespace cylacc;
using cylacc::test::fixture;

namespace {

// `sidecar`: the sidecar's name when it is not NAME.json.
void check_fixture(const std::string& name, const std::string& sidecar = "") {
    const auto path = fixture(name);
    const nlohmann::json expected = nlohmann::json::parse(test::slurp(fixture(sidecar.empty() ? name + ".json" : sidecar)));
    ReadOptions options;
    if (expected.contains("read_options")) options.skip_non_hex = expected["read_options"].value("skip_non_hex", false);
    const HexMesh mesh = read_mesh(path, options);

    const auto& points = expected["points"];
    REQUIRE(mesh.vertices.size() == points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        INFO("point " << i);
        CHECK(mesh.vertices[i].x == points[i][0].get<double>());
        CHECK(mesh.vertices[i].y == points[i][1].get<double>());
        CHECK(mesh.vertices[i].z == points[i][2].get<double>());
    }
    const auto& hexes = expected["hexes"];
    REQUIRE(mesh.hexes.size() == hexes.size());
    for (std::size_t c = 0; c < hexes.size(); ++c)
        for (std::size_t k = 0; k < 8; ++k) {
            INFO("cell " << c << " corner " << k);
            CHECK(mesh.hexes[c][k] == hexes[c][k].get<std::uint32_t>());
        }

    const auto& fields = expected["fields"];
    // Optional members through value(): operator[] of a const json on a missing key is undefined.
    const nlohmann::json cell_fields = expected.value("cell_fields", nlohmann::json::object());
    CHECK(mesh.fields.size() == fields.size() + cell_fields.size());
    for (const auto& [field_name, values] : fields.items()) {
        INFO("field " << field_name);
        const Field* f = mesh.find_field(field_name);
        REQUIRE(f != nullptr);
        const bool series = values.size() > 0 && values[0].is_array();
        const std::size_t frames = series ? values.size() : 1;
        REQUIRE(f->frame_count == frames);
        if (expected.contains("centres")) {
            CHECK((f->centre == FieldCentre::cell ? "cell" : "vertex") == expected["centres"][field_name].get<std::string>());
            CHECK(f->components == expected["components"][field_name].get<std::uint32_t>());
        } else {
            CHECK(f->centre == FieldCentre::vertex);
            CHECK(f->components == 1);
        }
        for (std::size_t k = 0; k < frames; ++k) {
            const auto& want = series ? values[k] : values;
            const std::vector<float> got = f->frame(k, mesh.vertices.size(), mesh.hexes.size());
            REQUIRE(got.size() == want.size());
            for (std::size_t i = 0; i < got.size(); ++i) {
                INFO("frame " << k << " point " << i);
                CHECK(got[i] == static_cast<float>(want[i].get<double>()));
            }
        }
    }
    // Cell fields: one tuple per kept cell, components adjacent, per frame.
    for (const auto& [field_name, want] : cell_fields.items()) {
        INFO("cell field " << field_name);
        const Field* f = mesh.find_field(field_name);
        REQUIRE(f != nullptr);
        CHECK(f->centre == FieldCentre::cell);
        REQUIRE(f->components == want["components"].get<std::uint32_t>());
        const auto& values = want["values"];
        const bool series = values.size() > 0 && values[0].size() > 0 && values[0][0].is_array();
        const std::size_t frames = series ? values.size() : 1;
        REQUIRE(f->frame_count == frames);
        for (std::size_t k = 0; k < frames; ++k) {
            const auto& tuples = series ? values[k] : values;
            const std::vector<float> got = f->frame(k, mesh.vertices.size(), mesh.hexes.size());
            REQUIRE(got.size() == tuples.size() * f->components);
            for (std::size_t c = 0; c < tuples.size(); ++c)
                for (std::size_t j = 0; j < f->components; ++j) {
                    INFO("frame " << k << " cell " << c << " component " << j);
                    CHECK(got[c * f->components + j] == static_cast<float>(tuples[c][j].get<double>()));
                }
        }
    }
    for (const auto& absent : expected.value("absent_fields", nlohmann::json::array())) CHECK(mesh.find_field(absent.get<std::string>()) == nullptr);
    // Every array not read is reported with its reason.
    std::vector<std::string> skipped;
    for (const SkippedArray& a : mesh.skipped_arrays) {
        INFO("skipped " << a.name);
        CHECK_FALSE(a.reason.empty());
        skipped.push_back(a.name);
    }
    // The VTKHDF and CGNS sidecars list the arrays a reader must skip as absent_fields.
    std::vector<std::string> want_skipped =
        expected.value("skipped_arrays", expected.value("absent_fields", nlohmann::json::array())).get<std::vector<std::string>>();
    std::sort(skipped.begin(), skipped.end());
    std::sort(want_skipped.begin(), want_skipped.end());
    CHECK(skipped == want_skipped);

    std::map<int, std::size_t> types;
    for (const auto& [type, count] : expected["input_cell_types"].items()) types[std::stoi(type)] = count.get<std::size_t>();
    CHECK(mesh.input_cell_types == types);
    CHECK(mesh.skipped_cells == expected["skipped_cells"].get<std::size_t>());
    if (expected.contains("frame_times")) CHECK(mesh.frame_times == expected["frame_times"].get<std::vector<double>>());
    else CHECK(mesh.frame_times.empty());

    if (expected.contains("periodicity")) {
        const auto& periodicity = expected["periodicity"];
        REQUIRE(mesh.periodicity.size() == periodicity.size());
        for (std::size_t i = 0; i < periodicity.size(); ++i) {
            const DeclaredPeriodicity& p = mesh.periodicity[i];
            CHECK(p.zone == periodicity[i]["zone"].get<std::string>());
            CHECK(p.connection == periodicity[i]["connection"].get<std::string>());
            CHECK(p.donor == periodicity[i]["donor"].get<std::string>());
            CHECK(p.rotation_centre == periodicity[i]["rotation_centre"].get<std::array<double, 3>>());
            CHECK(p.rotation_angle == periodicity[i]["rotation_angle"].get<std::array<double, 3>>());
            CHECK(p.translation == periodicity[i]["translation"].get<std::array<double, 3>>());
        }
    } else {
        CHECK(mesh.periodicity.empty());
    }

    // With point_vectors a 3-component point array is one 3-component field of its own name.
    if (expected.contains("point_vectors") && !expected.contains("frame_times")) {
        ReadOptions vectors = options;
        vectors.point_vectors = true;
        const HexMesh with = read_mesh(path, vectors);
        for (const auto& [field_name, rows] : expected["point_vectors"].items()) {
            INFO("point vector " << field_name);
            const Field* f = with.find_field(field_name);
            REQUIRE(f != nullptr);
            CHECK(with.find_field(field_name + "_magnitude") == nullptr);
            CHECK(f->centre == FieldCentre::vertex);
            REQUIRE(f->components == 3);
            const std::vector<float> got = f->frame(0, with.vertices.size(), with.hexes.size());
            REQUIRE(got.size() == rows.size() * 3);
            for (std::size_t i = 0; i < rows.size(); ++i)
                for (std::size_t k = 0; k < 3; ++k) CHECK(got[3 * i + k] == static_cast<float>(rows[i][k].get<double>()));
        }
        CHECK(with.fields.size() == mesh.fields.size());  // the vector in place of its magnitude
    }

    if (expected.contains("error_without_skip"))
        test::require_input_error([&] { read_mesh(path); }, path, expected["error_without_skip"].get<std::string>());
}

// Cell fields against a sidecar's "cell_data" (VTK's reading: components, per-component sums,
// sampled tuples verbatim); `names` maps the file's array names to cylacc's field names.
void check_cell_data(const HexMesh& mesh, const nlohmann::json& cell_data,
                     const std::map<std::string, std::string>& names) {
    for (const auto& [array, want] : cell_data.items()) {
        const std::string name = names.count(array) ? names.at(array) : array;
        INFO("cell array " << array << " as field " << name);
        const Field* f = mesh.find_field(name);
        REQUIRE(f != nullptr);
        CHECK(f->centre == FieldCentre::cell);
        const std::size_t n = want["components"].get<std::size_t>();
        REQUIRE(f->components == n);
        const std::vector<float> values = f->frame(0, mesh.vertices.size(), mesh.hexes.size());
        REQUIRE(values.size() == mesh.hexes.size() * n);
        for (std::size_t j = 0; j < n; ++j) {
            double sum = 0;
            for (std::size_t c = 0; c < mesh.hexes.size(); ++c) sum += values[c * n + j];
            // The same float32 values summed in double in another order than numpy's.
            CHECK(sum == Approx(want["sum"][j].get<double>()).epsilon(1e-12).margin(1e-12));
        }
        for (const auto& [index, tuple] : want["samples"].items())
            for (std::size_t j = 0; j < n; ++j) {
                INFO("cell " << index << " component " << j);
                CHECK(values.at(std::stoul(index) * n + j) == static_cast<float>(tuple[j].get<double>()));
            }
    }
}

}  // namespace

#define FIXTURE_CASE(file) \
    TEST_CASE("fixture " file, "[fixture]") { check_fixture(file); }

// VTK's vtkUnstructuredGridWriter: ASCII/BINARY x file version 4.2/5.1 x double/float points.
FIXTURE_CASE("vtk_legacy_ascii_v42_f64.vtk")
FIXTURE_CASE("vtk_legacy_ascii_v42_f32.vtk")
FIXTURE_CASE("vtk_legacy_ascii_v51_f64.vtk")
FIXTURE_CASE("vtk_legacy_ascii_v51_f32.vtk")
FIXTURE_CASE("vtk_legacy_binary_v42_f64.vtk")
FIXTURE_CASE("vtk_legacy_binary_v42_f32.vtk")
FIXTURE_CASE("vtk_legacy_binary_v51_f64.vtk")
FIXTURE_CASE("vtk_legacy_binary_v51_f32.vtk")
FIXTURE_CASE("vtk_legacy_voxels.vtk")
FIXTURE_CASE("vtk_legacy_mixed.vtk")

// VTK's vtkXMLUnstructuredGridWriter in each data mode, encoding, header type and byte order.
FIXTURE_CASE("vtk_xml_ascii.vtu")
FIXTURE_CASE("vtk_xml_binary.vtu")
FIXTURE_CASE("vtk_xml_binary_zlib.vtu")
FIXTURE_CASE("vtk_xml_appended_raw.vtu")
FIXTURE_CASE("vtk_xml_appended_base64.vtu")
FIXTURE_CASE("vtk_xml_appended_raw_zlib.vtu")
FIXTURE_CASE("vtk_xml_appended_base64_zlib_uint64.vtu")
FIXTURE_CASE("vtk_xml_appended_raw_uint64.vtu")
FIXTURE_CASE("vtk_xml_binary_uint64_bigendian.vtu")
FIXTURE_CASE("vtk_xml_appended_raw_zlib_bigendian_id32.vtu")
FIXTURE_CASE("vtk_xml_voxels.vtu")
FIXTURE_CASE("vtk_xml_mixed.vtu")

// meshio's writers.
FIXTURE_CASE("meshio_zlib.vtu")
FIXTURE_CASE("meshio_raw.vtu")
FIXTURE_CASE("meshio_ascii.vtu")
FIXTURE_CASE("meshio_legacy_v42_ascii.vtk")
FIXTURE_CASE("meshio_legacy_v42_binary.vtk")
FIXTURE_CASE("meshio_legacy_v51_ascii.vtk")
FIXTURE_CASE("meshio_legacy_v51_binary.vtk")

// A three-frame .pvd series of VTK-written frames.
FIXTURE_CASE("series.pvd")

// Solver formats (data/make_solver_fixtures.py), held to what vtkHDFReader and vtkCGNSReader
// read from the same files: VTK's vtkHDFWriter (a transient series over a mesh written once,
// point and cell arrays, scalars and vectors; a static file of two parts), and the CGNS library's writer (structured
// multi-zone blocks with a periodic connection, cell-centred solutions over two time steps,
// vertex solutions, an unstructured zone with HEXA_8, MIXED and boundary sections).
FIXTURE_CASE("vtk_hdf_transient.vtkhdf")
FIXTURE_CASE("vtk_hdf_partitioned.vtkhdf")  // two parts, the second with a wedge
FIXTURE_CASE("cgns_structured_transient.cgns")
FIXTURE_CASE("cgns_structured_vertex.cgns")
FIXTURE_CASE("pycgns_sector.cgns")  // pyCGNS, an independent writer: two structured zones, cell-centred
FIXTURE_CASE("cgns_unstructured_mixed.cgns")
FIXTURE_CASE("cgns_periodic_sector.cgns")  // one zone periodic onto itself, 45°

// ParaView 5.11's vtkCGNSWriter (data/make_paraview_cgns.py): two blocks as HEXA_8 zones, cell
// scalar and vector, point scalar, in a file stamped CGNS 4.2, which a CGNS 3.x library refuses.
TEST_CASE("fixture paraview_sector.cgns", "[fixture]") {
    if constexpr (CGNS_VERSION >= 4000) {
        check_fixture("paraview_sector.cgns");
    } else {
        const auto path = fixture("paraview_sector.cgns");
        test::require_input_error([&] { read_mesh(path); }, path,
                                  "was written by version 4.2 of the CGNS library; cylacc is built with version " +
                                      std::to_string(CGNS_VERSION / 1000) + "." + std::to_string(CGNS_VERSION / 100 % 10) +
                                      ", which reads files of version 3.x and older");
    }
}

TEST_CASE("fixture cgns_series_*.cgns: one CGNS file per step, in step order", "[fixture]") {
    // cgns_series_9.cgns and cgns_series_10.cgns: step 9 first, though "10" sorts before "9".
    check_fixture("cgns_series_*.cgns", "cgns_series_STAR.cgns.json");
}

TEST_CASE("vtkhdf series read eagerly gives the same frames as read lazily", "[fixture]") {
    ReadOptions eager;
    eager.lazy_frames = false;
    const HexMesh a = read_mesh(fixture("vtk_hdf_transient.vtkhdf"));
    const HexMesh b = read_mesh(fixture("vtk_hdf_transient.vtkhdf"), eager);
    REQUIRE(a.fields.size() == b.fields.size());
    for (std::size_t i = 0; i < a.fields.size(); ++i)
        for (std::size_t k = 0; k < a.fields[i].frame_count; ++k)
            CHECK(a.fields[i].frame(k, a.vertices.size(), a.hexes.size()) ==
                  b.find_field(a.fields[i].name)->frame(k, b.vertices.size(), b.hexes.size()));
}

TEST_CASE("pvd series read eagerly gives the same frames as read lazily", "[fixture]") {
    ReadOptions eager;
    eager.lazy_frames = false;
    const HexMesh a = read_mesh(fixture("series.pvd"));
    const HexMesh b = read_mesh(fixture("series.pvd"), eager);
    REQUIRE(a.fields.size() == b.fields.size());
    for (std::size_t i = 0; i < a.fields.size(); ++i)
        for (std::size_t k = 0; k < 3; ++k)
            CHECK(a.fields[i].frame(k, a.vertices.size(), a.hexes.size()) ==
                  b.find_field(a.fields[i].name)->frame(k, b.vertices.size(), b.hexes.size()));
}

TEST_CASE("vector point arrays are skipped when magnitudes are off", "[fixture]") {
    ReadOptions options;
    options.vector_magnitudes = false;
    const HexMesh mesh = read_mesh(fixture("vtk_xml_appended_raw.vtu"), options);
    CHECK(mesh.find_field("velocity_magnitude") == nullptr);
    CHECK(mesh.find_field("pressure") != nullptr);
    const HexMesh legacy = read_mesh(fixture("vtk_legacy_binary_v51_f64.vtk"), options);
    CHECK(legacy.find_field("velocity_magnitude") == nullptr);
    CHECK(legacy.find_field("temperature") != nullptr);
}

// A real-world file: OpenFOAM's foamToVTK output for its SRFSimpleFoam mixer tutorial, solved
// (data/make_openfoam_mixer.sh), held to what VTK's own reader finds in it: totals over every
// point, cell and value, and a sample of each verbatim (data/make_openfoam_mixer_sidecar.py).
TEST_CASE("fixture openfoam_mixer.vtu (foamToVTK) reads as VTK reads it", "[fixture]") {
    const auto path = fixture("openfoam_mixer.vtu");
    const nlohmann::json expected = nlohmann::json::parse(test::slurp(fixture("openfoam_mixer.vtu.json")));
    const HexMesh mesh = read_mesh(path);

    REQUIRE(mesh.vertices.size() == expected["points"].get<std::size_t>());
    REQUIRE(mesh.hexes.size() == expected["cells"].get<std::size_t>());
    std::map<int, std::size_t> types;
    for (const auto& [type, count] : expected["input_cell_types"].items()) types[std::stoi(type)] = count.get<std::size_t>();
    CHECK(mesh.input_cell_types == types);
    CHECK(mesh.skipped_cells == 0);

    double sums[3] = {0, 0, 0}, squares[3] = {0, 0, 0};
    for (const Vec3d& v : mesh.vertices) {
        const double c[3] = {v.x, v.y, v.z};
        for (int k = 0; k < 3; ++k) {
            sums[k] += c[k];
            squares[k] += c[k] * c[k];
        }
    }
    for (int k = 0; k < 3; ++k) {
        // Float32 coordinates summed in double, in another order than numpy's: equal to ~1e-12.
        CHECK(sums[k] == Approx(expected["point_sums"][k].get<double>()).epsilon(1e-12));
        CHECK(squares[k] == Approx(expected["point_square_sums"][k].get<double>()).epsilon(1e-12));
    }
    for (const auto& [index, xyz] : expected["point_samples"].items()) {
        const Vec3d& v = mesh.vertices.at(std::stoul(index));
        INFO("point " << index);
        CHECK(v.x == xyz[0].get<double>());
        CHECK(v.y == xyz[1].get<double>());
        CHECK(v.z == xyz[2].get<double>());
    }

    std::int64_t checksum = 0;
    for (const auto& h : mesh.hexes)
        for (std::size_t k = 0; k < 8; ++k) checksum += static_cast<std::int64_t>(k + 1) * h[k];
    CHECK(checksum == expected["connectivity_checksum"].get<std::int64_t>());
    for (const auto& [index, corners] : expected["cell_samples"].items()) {
        const auto& h = mesh.hexes.at(std::stoul(index));
        INFO("cell " << index);
        for (std::size_t k = 0; k < 8; ++k) CHECK(h[k] == corners[k].get<std::uint32_t>());
    }

    // foamToVTK writes p and Urel at the points and at the cells; the cell p is read as p_cell.
    const std::map<std::string, std::string> cell_names = {{"p", "p_cell"}, {"Urel", "Urel"}};
    REQUIRE(mesh.fields.size() == expected["fields"].size() + expected["cell_data"].size());
    check_cell_data(mesh, expected["cell_data"], cell_names);
    for (const auto& [name, want] : expected["fields"].items()) {
        INFO("field " << name);
        const Field* f = mesh.find_field(name);
        REQUIRE(f != nullptr);
        REQUIRE(f->frame_count == 1);
        const std::vector<float> values = f->frame(0, mesh.vertices.size());
        double sum = 0;
        float lo = values.front(), hi = values.front();
        for (float v : values) {
            sum += v;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        // A scalar array is read exactly; a magnitude is cylacc's float of what VTK's numpy
        // computes in double from the same float32 components.
        const double tolerance = name.ends_with("_magnitude") ? 1e-6 : 0.0;
        CHECK(lo == Approx(want["min"].get<double>()).epsilon(tolerance).margin(tolerance));
        CHECK(hi == Approx(want["max"].get<double>()).epsilon(tolerance).margin(tolerance));
        CHECK(sum == Approx(want["sum"].get<double>()).epsilon(1e-9));
        for (const auto& [index, value] : want["samples"].items()) {
            INFO("point " << index);
            CHECK(values.at(std::stoul(index)) == Approx(value.get<double>()).epsilon(tolerance).margin(tolerance));
        }
    }
}

// Solver output as OpenFOAM writes it: cell data only (foamToVTK -no-point-data of the 3-D
// icoFoam cavity, data/make_openfoam_cavity_cells.sh), held to what VTK's reader finds in it
// (data/make_openfoam_cavity_cells_sidecar.py): p and U become cell fields, U a vector stored once.
TEST_CASE("fixture openfoam_cavity_cells.vtu (foamToVTK cell data) reads as VTK reads it", "[fixture]") {
    const nlohmann::json expected = nlohmann::json::parse(test::slurp(fixture("openfoam_cavity_cells.vtu.json")));
    const HexMesh mesh = read_mesh(fixture("openfoam_cavity_cells.vtu"));
    REQUIRE(mesh.vertices.size() == expected["points"].get<std::size_t>());
    REQUIRE(mesh.hexes.size() == expected["cells"].get<std::size_t>());
    REQUIRE(expected["point_data"].get<int>() == 0);
    REQUIRE(mesh.fields.size() == 2);
    CHECK(mesh.fields[0].name == "p");
    CHECK(mesh.fields[1].name == "U");
    CHECK(mesh.fields[1].components == 3);
    CHECK(mesh.skipped_arrays.empty());
    check_cell_data(mesh, expected["cell_data"], {});
}
