// Malformed and hostile VTKHDF and CGNS files: each case is a fixture of a third-party writer
// (data/make_solver_fixtures.py) edited through HDF5 (CGNS files store their nodes as HDF5
// groups with a " data" dataset), and must end in one InputError naming the file and the
// problem: never a crash, a hang, or an allocation sized by an unchecked file value.
#include <hdf5.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "mesh_test_support.h"
#include "preprocess/mesh/mesh_reader.h"

using namespace cylacc;
using cylacc::test::fixture;
using cylacc::test::require_input_error;
using cylacc::test::ScratchDir;

namespace {

// The fixture `name` copied into `dir`, edited by `edit` with the file opened read-write.
std::filesystem::path edited_copy(const ScratchDir& dir, const std::string& name, const std::function<void(hid_t)>& edit) {
    const auto path = dir / name;
    std::filesystem::copy_file(fixture(name), path, std::filesystem::copy_options::overwrite_existing);
    const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    edit(file);
    REQUIRE(H5Fclose(file) >= 0);
    return path;
}

// Sets value `index` of a dataset (converted through double, so integers and floats alike).
void set_value(hid_t file, const std::string& dataset, std::size_t index, double value) {
    const hid_t ds = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
    REQUIRE(ds >= 0);
    const hid_t space = H5Dget_space(ds);
    std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    REQUIRE(index < values.size());
    REQUIRE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    values[index] = value;
    REQUIRE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Sclose(space);
    H5Dclose(ds);
}

void remove_link(hid_t file, const std::string& path) { REQUIRE(H5Ldelete(file, path.c_str(), H5P_DEFAULT) >= 0); }

// Replaces a dataset by one of `dims` holding `type` values from `data` (a double array).
void replace_dataset(hid_t file, const std::string& path, hid_t type, std::vector<hsize_t> dims,
                     const std::vector<double>& data) {
    remove_link(file, path);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t ds = H5Dcreate2(file, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(ds >= 0);
    if (!data.empty()) REQUIRE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) >= 0);
    H5Dclose(ds);
    H5Sclose(space);
}

void set_type_attribute(hid_t file, const std::string& value) {
    const hid_t root = H5Gopen2(file, "/VTKHDF", H5P_DEFAULT);
    H5Adelete(root, "Type");
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size());
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(root, "Type", type, space, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(H5Awrite(attr, type, value.data()) >= 0);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
    H5Gclose(root);
}

// The fixture edited by `edit` must fail to read (every frame of every field included) with
// an InputError that names the copy and says `problem`.
void expect_edit_error(const std::string& tag, const std::string& name, const std::function<void(hid_t)>& edit,
                       const std::string& problem, ReadOptions options = {}) {
    ScratchDir dir(tag);
    const auto path = edited_copy(dir, name, edit);
    require_input_error(
        [&] {
            const HexMesh m = read_mesh(path, options);
            for (const Field& f : m.fields)
                for (std::size_t k = 0; k < f.frame_count; ++k) (void)f.frame(k, m.vertices.size(), m.hexes.size());
        },
        path, problem);
}

const std::string kHdf = "vtk_hdf_transient.vtkhdf";
const std::string kStructured = "cgns_structured_transient.cgns";
const std::string kUnstructured = "cgns_unstructured_mixed.cgns";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST_CASE("vtkhdf: a file that is not HDF5, or HDF5 without /VTKHDF, or another data set type", "[bad-input]") {
    ScratchDir dir("vtkhdf_kind");
    test::spit(dir / "text.vtkhdf", "# vtk DataFile Version 4.2\nnot HDF5 at all\n");
    require_input_error([&] { read_mesh(dir / "text.vtkhdf"); }, dir / "text.vtkhdf", "is not an HDF5 file");
    expect_edit_error("vtkhdf_group", kHdf, [](hid_t f) { H5Lmove(f, "/VTKHDF", f, "/Other", H5P_DEFAULT, H5P_DEFAULT); },
                      "has no /VTKHDF group");
    expect_edit_error("vtkhdf_type", kHdf, [](hid_t f) { set_type_attribute(f, "ImageData"); },
                      "is a VTKHDF ImageData; only UnstructuredGrid is read");
}

TEST_CASE("vtkhdf: missing datasets are named", "[bad-input]") {
    expect_edit_error("vtkhdf_types", kHdf, [](hid_t f) { remove_link(f, "/VTKHDF/Types"); }, "has no dataset '/VTKHDF/Types'");
    expect_edit_error("vtkhdf_points", kHdf, [](hid_t f) { remove_link(f, "/VTKHDF/Points"); }, "has no dataset '/VTKHDF/Points'");
    expect_edit_error("vtkhdf_values", kHdf, [](hid_t f) { remove_link(f, "/VTKHDF/Steps/Values"); },
                      "has no dataset '/VTKHDF/Steps/Values'");
    expect_edit_error("vtkhdf_data_offsets", kHdf, [](hid_t f) { remove_link(f, "/VTKHDF/Steps/PointDataOffsets/pressure"); },
                      "has no /VTKHDF/Steps/PointDataOffsets/pressure for its array 'pressure'");
}

TEST_CASE("vtkhdf: out-of-range connectivity, bad offsets and impossible counts", "[bad-input]") {
    expect_edit_error("vtkhdf_conn", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Connectivity", 5, 999); },
                      "part 0's connectivity id 5 is point 999, but the part has 36 points");
    expect_edit_error("vtkhdf_conn_neg", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Connectivity", 0, -1); },
                      "is point -1, but the part has 36 points");
    expect_edit_error("vtkhdf_offsets", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Offsets", 12, 1000); },
                      "part 0's Offsets run from 0 to 1000, not from 0 to its 96 connectivity ids");
    expect_edit_error("vtkhdf_offsets_order", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Offsets", 3, 2); },
                      "cell 2 has offset 2, outside [16, 96]");
    expect_edit_error("vtkhdf_type_id", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Types", 4, 200); },
                      "cell 4 has unknown VTK cell type 200");
    expect_edit_error("vtkhdf_npoints", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/NumberOfPoints", 0, -3); },
                      "'/VTKHDF/NumberOfPoints' row 0 holds -3, not a count or offset");
    expect_edit_error("vtkhdf_npoints_big", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/NumberOfPoints", 0, 1e6); },
                      "dataset '/VTKHDF/Points' has 36 rows; rows [0, 1000000) are needed");
    expect_edit_error("vtkhdf_parts", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Steps/NumberOfParts", 1, 5); },
                      "step 1 uses parts [0, 5) but the file describes 1");
    expect_edit_error("vtkhdf_nsteps", kHdf,
                      [](hid_t f) {
                          const hid_t steps = H5Gopen2(f, "/VTKHDF/Steps", H5P_DEFAULT);
                          const hid_t attr = H5Aopen(steps, "NSteps", H5P_DEFAULT);
                          const long long zero = 0;
                          H5Awrite(attr, H5T_NATIVE_LLONG, &zero);
                          H5Aclose(attr);
                          H5Gclose(steps);
                      },
                      "/VTKHDF/Steps declares 0 steps");
}

TEST_CASE("vtkhdf: field rows out of range, wrong sizes and types, NaN coordinates", "[bad-input]") {
    expect_edit_error("vtkhdf_field_rows", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Steps/PointDataOffsets/pressure", 2, 1000); },
                      "dataset '/VTKHDF/PointData/pressure' has 108 rows; rows [1000, 1036) are needed");
    expect_edit_error("vtkhdf_cell_rows", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Steps/CellDataOffsets/cell_U", 1, 30); },
                      "dataset '/VTKHDF/CellData/cell_U' has 36 rows; rows [30, 42) are needed");
    expect_edit_error("vtkhdf_short_field", kHdf,
                      [](hid_t f) { replace_dataset(f, "/VTKHDF/PointData/pressure", H5T_IEEE_F64LE, {20}, std::vector<double>(20, 1.0)); },
                      "dataset '/VTKHDF/PointData/pressure' has 20 rows; rows [0, 36) are needed");
    expect_edit_error("vtkhdf_int_points", kHdf,
                      [](hid_t f) { replace_dataset(f, "/VTKHDF/Points", H5T_STD_I32LE, {36, 3}, std::vector<double>(108, 1.0)); },
                      "dataset '/VTKHDF/Points' holds integers, expected floating-point numbers");
    expect_edit_error("vtkhdf_2d_points", kHdf,
                      [](hid_t f) { replace_dataset(f, "/VTKHDF/Points", H5T_IEEE_F64LE, {36, 2}, std::vector<double>(72, 1.0)); },
                      "/VTKHDF/Points does not have 3 columns");
    expect_edit_error("vtkhdf_nan", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Points", 7, kNaN); },
                      "vertex 2 has a non-finite coordinate");
    expect_edit_error("vtkhdf_nan_time", kHdf, [](hid_t f) { set_value(f, "/VTKHDF/Steps/Values", 1, kNaN); },
                      "/VTKHDF/Steps/Values holds a non-finite time");
}

TEST_CASE("vtkhdf: a dataset declaring far more than the file stores is refused before it is allocated", "[bad-input]") {
    expect_edit_error("vtkhdf_huge", kHdf,
                      [](hid_t f) {
                          remove_link(f, "/VTKHDF/Connectivity");
                          const hsize_t dims[1] = {hsize_t{1} << 36};
                          const hsize_t chunk[1] = {1024};
                          const hid_t space = H5Screate_simple(1, dims, nullptr);
                          const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
                          H5Pset_chunk(plist, 1, chunk);
                          const hid_t ds = H5Dcreate2(f, "/VTKHDF/Connectivity", H5T_STD_I64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
                          REQUIRE(ds >= 0);
                          H5Dclose(ds);
                          H5Pclose(plist);
                          H5Sclose(space);
                      },
                      "dataset '/VTKHDF/Connectivity' declares 549755813888 bytes but stores only 0");
}

TEST_CASE("vtkhdf: a connectivity id of one part may not reach into another", "[bad-input]") {
    // Part 1's points are numbered from 0 within the part: 20 is past its 18, though the merged
    // mesh has 30 points.
    expect_edit_error("vtkhdf_part", "vtk_hdf_partitioned.vtkhdf", [](hid_t f) { set_value(f, "/VTKHDF/Connectivity", 16, 20); },
                      "part 1's connectivity id 0 is point 20, but the part has 18 points", {.skip_non_hex = true});
}

TEST_CASE("vtkhdf: a step with another mesh is refused", "[bad-input]") {
    // Step 2 says its points start one row further: the mesh would move.
    expect_edit_error("vtkhdf_moving", kHdf,
                      [](hid_t f) {
                          replace_dataset(f, "/VTKHDF/Points", H5T_IEEE_F64LE, {37, 3}, [&] {
                              std::vector<double> xyz;
                              for (int i = 0; i < 37 * 3; ++i) xyz.push_back(0.25 * i);
                              return xyz;
                          }());
                          set_value(f, "/VTKHDF/Steps/PointOffsets", 2, 1);
                      },
                      "step 2 has another mesh than step 0; a moving or changing mesh is not read");
}

TEST_CASE("cgns: not a CGNS file, or no coordinates", "[bad-input]") {
    ScratchDir dir("cgns_kind");
    test::spit(dir / "text.cgns", "CGNS? no: just text\n");
    require_input_error([&] { read_mesh(dir / "text.cgns"); }, dir / "text.cgns", "is not a CGNS file");
    expect_edit_error("cgns_coords", kStructured, [](hid_t f) { remove_link(f, "/Rotor/blade_2/GridCoordinates/CoordinateZ"); },
                      "zone 'blade_2' lacks CoordinateX, CoordinateY or CoordinateZ");
    expect_edit_error("cgns_nan", kStructured, [](hid_t f) { set_value(f, "/Rotor/blade_2/GridCoordinates/CoordinateY/ data", 4, kNaN); },
                      "vertex 40 has a non-finite coordinate");
}

TEST_CASE("cgns: out-of-range element connectivity and inconsistent sections", "[bad-input]") {
    expect_edit_error("cgns_conn", kUnstructured, [](hid_t f) { set_value(f, "/Stator/stator/Hexahedra/ElementConnectivity/ data", 3, 99); },
                      "section 'Hexahedra' of zone 'stator' element 0 refers to vertex 99, but the zone has 18 (numbered from 1)");
    expect_edit_error("cgns_conn_zero", kUnstructured, [](hid_t f) { set_value(f, "/Stator/stator/Hexahedra/ElementConnectivity/ data", 9, 0); },
                      "element 1 refers to vertex 0");
    expect_edit_error("cgns_mixed_type", kUnstructured, [](hid_t f) { set_value(f, "/Stator/stator/Mixed/ElementConnectivity/ data", 0, 14); },
                      "section 'Mixed' of zone 'stator' element 0 is a PENTA_6 of 8 vertices, not 6", {.skip_non_hex = true});
    expect_edit_error("cgns_mixed_code", kUnstructured, [](hid_t f) { set_value(f, "/Stator/stator/Mixed/ElementConnectivity/ data", 9, 1000); },
                      "section 'Mixed' of zone 'stator' element 1 has the unknown element type 1000", {.skip_non_hex = true});
    expect_edit_error("cgns_mixed_offsets", kUnstructured, [](hid_t f) { set_value(f, "/Stator/stator/Mixed/ElementStartOffset/ data", 1, 20); },
                      "section 'Mixed' of zone 'stator'", {.skip_non_hex = true});
    expect_edit_error("cgns_cells", kUnstructured, [](hid_t f) { set_value(f, "/Stator/stator/ data", 1, 7); },
                      "the CGNS library cannot open the file (Invalid field array dimension)", {.skip_non_hex = true});
}

// The CGNS library checks the sizes of a zone's arrays against the zone when it opens the file.
TEST_CASE("cgns: impossible zone sizes are refused before anything is allocated", "[bad-input]") {
    expect_edit_error("cgns_huge", kStructured, [](hid_t f) { set_value(f, "/Rotor/blade_1/ data", 0, 2000000000); },
                      "the CGNS library cannot open the file (Invalid structured zone dimensions)");
    expect_edit_error("cgns_flat", kStructured, [](hid_t f) { set_value(f, "/Rotor/blade_2/ data", 2, 1); },
                      "the CGNS library cannot open the file (Invalid structured zone dimensions)");
}

TEST_CASE("cgns: solutions of the wrong size, missing or misnamed", "[bad-input]") {
    expect_edit_error("cgns_short_solution", kUnstructured,
                      [](hid_t f) { replace_dataset(f, "/Stator/stator/CellSolution/Density/ data", H5T_IEEE_F64LE, {3}, {1, 2, 3}); },
                      "the CGNS library cannot open the file (Invalid field array dimension)", {.skip_non_hex = true});
    expect_edit_error("cgns_pointer", kStructured,
                      [](hid_t f) { set_value(f, "/Rotor/blade_2/ZoneIterativeData/FlowSolutionPointers/ data", 32 + 13, 'X'); },
                      "FlowSolutionPointers of zone 'blade_2' names 'FlowSolution_X' for step 1, which the zone does not have");
    expect_edit_error("cgns_missing_field", kStructured, [](hid_t f) { remove_link(f, "/Rotor/blade_2/FlowSolution_2/VelocityY"); },
                      "zone 'blade_2' has no cell field 'Velocity' at step 1, which zone 'blade_1' has");
    expect_edit_error("cgns_nan_time", kStructured, [](hid_t f) { set_value(f, "/Rotor/TimeIterValues/TimeValues/ data", 0, kNaN); },
                      "BaseIterativeData/TimeValues holds a non-finite time");
}

TEST_CASE("cgns series: no match, another mesh or other fields in a later file", "[bad-input]") {
    ScratchDir dir("cgns_series");
    require_input_error([&] { read_mesh(dir / "none_*.cgns"); }, dir / "none_*.cgns", "no file matches the pattern");
    require_input_error([&] { read_mesh(dir / "a_*_*.cgns"); }, dir / "a_*_*.cgns", "one '*'");
    std::filesystem::copy_file(fixture("cgns_series_9.cgns"), dir / "s_9.cgns");
    std::filesystem::copy_file(fixture("cgns_structured_vertex.cgns"), dir / "s_10.cgns");
    require_input_error([&] { read_mesh(dir / "s_*.cgns"); }, dir / "s_10.cgns", "lacks the field 'Density' that");
    const auto moved = edited_copy(dir, "cgns_series_10.cgns",
                                   [](hid_t f) { set_value(f, "/Rotor/blade_1/GridCoordinates/CoordinateX/ data", 0, 0.5); });
    std::filesystem::rename(moved, dir / "s_10.cgns");
    require_input_error([&] { read_mesh(dir / "s_*.cgns"); }, dir / "s_10.cgns", "has another mesh than");
}

// Every prefix truncation of every solver fixture, and byte flips in their array data: a mesh
// or an InputError, nothing else (run under the sanitizer build to catch memory errors too).
TEST_CASE("damaged VTKHDF and CGNS fixtures give InputError or a mesh, never anything else", "[bad-input]") {
    ScratchDir dir("solver_damage");
    std::mt19937 rng(2024);
    std::size_t errors = 0, reads = 0;
    for (const std::string& name : {kHdf, std::string("vtk_hdf_partitioned.vtkhdf"), kStructured, kUnstructured,
                                    std::string("cgns_structured_vertex.cgns"), std::string("paraview_sector.cgns")}) {
        const std::string bytes = test::slurp(fixture(name));
        const auto path = dir / name;
        auto attempt = [&](const std::string& content) {
            test::spit(path, content);
            ++reads;
            try {
                const HexMesh m = read_mesh(path, {.skip_non_hex = true});
                for (const Field& f : m.fields)
                    for (std::size_t k = 0; k < f.frame_count; ++k) (void)f.frame(k, m.vertices.size(), m.hexes.size());
            } catch (const InputError&) {
                ++errors;
            }
        };
        for (std::size_t cut = 0; cut < bytes.size(); cut += 1 + bytes.size() / 40) attempt(bytes.substr(0, cut));
        // Flips in the second half of the file, where the writers put the array data (flips in
        // HDF5's own metadata test the HDF5 library, not the readers).
        for (int k = 0; k < 40; ++k) {
            std::string flipped = bytes;
            const std::size_t at = std::uniform_int_distribution<std::size_t>(bytes.size() / 2, bytes.size() - 1)(rng);
            flipped[at] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
            attempt(flipped);
        }
    }
    CHECK(errors >= reads / 3);  // the truncations alone are all errors
}
