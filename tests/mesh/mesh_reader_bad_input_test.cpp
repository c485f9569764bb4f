// Malformed and hostile input: every case must end in one InputError that names the file and
// the problem, never a crash, a hang or an allocation sized by an unchecked file value.
#include <cstring>
#include <random>

#include "mesh_test_support.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/mesh/vtu_writer.h"

using namespace cylacc;
using cylacc::test::fixture;
using cylacc::test::replace_once;
using cylacc::test::require_input_error;
using cylacc::test::ScratchDir;

namespace {

// One unit cube as a legacy ASCII file of version 4.2, the base of the hand-made cases.
const std::string kCube =
    "# vtk DataFile Version 4.2\n"
    "unit cube\n"
    "ASCII\n"
    "DATASET UNSTRUCTURED_GRID\n"
    "POINTS 8 double\n"
    "0 0 0 1 0 0 1 1 0 0 1 0\n"
    "0 0 1 1 0 1 1 1 1 0 1 1\n"
    "CELLS 1 9\n"
    "8 0 1 2 3 4 5 6 7\n"
    "CELL_TYPES 1\n"
    "12\n"
    "POINT_DATA 8\n"
    "SCALARS p float 1\n"
    "LOOKUP_TABLE default\n"
    "0 1 2 3 4 5 6 7\n";

// `text` written as `file_name` in a fresh scratch directory must fail to read with `problem`.
void expect_file_error(const std::string& tag, const std::string& file_name, const std::string& text,
                       const std::string& problem, ReadOptions options = {}) {
    ScratchDir dir(tag);
    const auto path = dir / file_name;
    test::spit(path, text);
    require_input_error([&] { read_mesh(path, options); }, path, problem);
}

void expect_legacy_error(const std::string& tag, const std::string& text, const std::string& problem,
                         ReadOptions options = {}) {
    expect_file_error(tag, "bad.vtk", text, problem, options);
}

// A valid file from a third-party writer, edited.
void expect_fixture_edit_error(const std::string& tag, const std::string& fixture_name, const std::string& from,
                               const std::string& to, const std::string& problem) {
    expect_file_error(tag, fixture_name, replace_once(test::slurp(fixture(fixture_name)), from, to), problem);
}

}  // namespace

TEST_CASE("the hand-made legacy cube reads", "[bad-input]") {
    ScratchDir dir("cube");
    test::spit(dir / "cube.vtk", kCube);
    const HexMesh mesh = read_mesh(dir / "cube.vtk");
    REQUIRE(mesh.hexes.size() == 1);
    CHECK(mesh.vertices[6] == Vec3d{1, 1, 1});
    REQUIRE(mesh.find_field("p") != nullptr);
    CHECK(mesh.find_field("p")->frame(0, 8)[7] == 7.0f);
}

TEST_CASE("legacy: not a VTK file", "[bad-input]") {
    expect_legacy_error("magic", "hello\n" + kCube, "not a legacy VTK file");
}

TEST_CASE("legacy: other data set kinds are refused", "[bad-input]") {
    expect_legacy_error("dataset", replace_once(kCube, "UNSTRUCTURED_GRID", "STRUCTURED_POINTS"),
                        "only UNSTRUCTURED_GRID");
}

TEST_CASE("legacy: truncated file", "[bad-input]") {
    expect_legacy_error("truncated", kCube.substr(0, kCube.find("0 0 1 1 0 1")), "24 values are declared but only 24 characters remain");
    const std::string vtk = test::slurp(fixture("vtk_legacy_ascii_v42_f64.vtk"));
    expect_legacy_error("truncated2", vtk.substr(0, vtk.find("\nCELLS") - 40), "POINTS has 76 values where 81 are expected");
}

TEST_CASE("legacy: truncated binary file", "[bad-input]") {
    const std::string bytes = test::slurp(fixture("vtk_legacy_binary_v51_f64.vtk"));
    expect_legacy_error("truncbin", bytes.substr(0, bytes.find("POINTS") + 200), "bytes remain");
}

TEST_CASE("legacy: a point count larger than the file", "[bad-input]") {
    expect_legacy_error("bigcount", replace_once(kCube, "POINTS 8", "POINTS 99999999999"), "characters remain");
    const std::string bytes = test::slurp(fixture("vtk_legacy_binary_v42_f64.vtk"));
    expect_legacy_error("bigcountbin", replace_once(bytes, "POINTS 27", "POINTS 2700000000"), "bytes remain");
}

TEST_CASE("legacy: counts that would overflow", "[bad-input]") {
    expect_legacy_error("overflow", replace_once(kCube, "POINTS 8", "POINTS 6148914691236517206"), "absurd point count");
    expect_legacy_error("overflow2", replace_once(kCube, "CELLS 1 9", "CELLS 1 99999999999999999999"), "bad cell list size");
}

TEST_CASE("legacy: wrong cell list size", "[bad-input]") {
    expect_legacy_error("cellsize", replace_once(kCube, "CELLS 1 9", "CELLS 1 10"), "CELLS has a malformed value 'CELL_TYPES'");
    expect_legacy_error("cellsize2", replace_once(kCube, "CELLS 1 9\n8 ", "CELLS 1 9\n9 "), "past the list's end");
}

TEST_CASE("legacy: malformed number", "[bad-input]") {
    expect_legacy_error("number", replace_once(kCube, "1 1 0 0 1 0", "1 1 0 0 1x 0"), "malformed value '1x'");
}

TEST_CASE("legacy: non-finite coordinates", "[bad-input]") {
    expect_legacy_error("nan", replace_once(kCube, "0 0 1 1 0 1", "0 0 1 nan 0 1"), "non-finite coordinate");
    expect_legacy_error("inf", replace_once(kCube, "0 0 1 1 0 1", "0 0 1 inf 0 1"), "non-finite coordinate");
}

TEST_CASE("legacy: connectivity out of range", "[bad-input]") {
    expect_legacy_error("range", replace_once(kCube, "8 0 1 2 3 4 5 6 7", "8 0 1 2 3 4 5 6 8"),
                        "cell 0 refers to point 8, but the file has 8 points");
    expect_legacy_error("negative", replace_once(kCube, "8 0 1 2 3 4 5 6 7", "8 0 1 2 -3 4 5 6 7"), "refers to point -3");
}

TEST_CASE("legacy: empty mesh", "[bad-input]") {
    std::string empty = replace_once(kCube, "CELLS 1 9\n8 0 1 2 3 4 5 6 7\n", "CELLS 0 0\n");
    empty = replace_once(empty, "CELL_TYPES 1\n12\n", "CELL_TYPES 0\n");
    expect_legacy_error("empty", empty, "no hexahedral cells");
}

TEST_CASE("legacy: unknown cell type is an error even with skip_non_hex", "[bad-input]") {
    ReadOptions skip;
    skip.skip_non_hex = true;
    expect_legacy_error("unknown", replace_once(kCube, "CELL_TYPES 1\n12", "CELL_TYPES 1\n99"),
                        "unknown VTK cell type 99", skip);
}

TEST_CASE("legacy: a hexahedron with 7 points", "[bad-input]") {
    expect_legacy_error("seven", replace_once(kCube, "CELLS 1 9\n8 0 1 2 3 4 5 6 7", "CELLS 1 8\n7 0 1 2 3 4 5 6"),
                        "VTK_HEXAHEDRON with 7 points, not 8");
}

TEST_CASE("legacy: non-hexahedral cells only with skip_non_hex, and then no hexahedra left", "[bad-input]") {
    const std::string tetra = replace_once(replace_once(kCube, "CELLS 1 9\n8 0 1 2 3 4 5 6 7", "CELLS 1 5\n4 0 1 2 4"),
                                           "CELL_TYPES 1\n12", "CELL_TYPES 1\n10");
    expect_legacy_error("tetra", tetra, "1 cell is not hexahedra: 1 VTK_TETRA (10); use --skip-non-hex");
    ReadOptions skip;
    skip.skip_non_hex = true;
    expect_legacy_error("tetraskip", tetra, "no hexahedral cells", skip);
}

TEST_CASE("legacy: point data count differs from the points", "[bad-input]") {
    expect_legacy_error("pdcount", replace_once(kCube, "POINT_DATA 8", "POINT_DATA 9"), "does not match the 8 points");
}

// The cube without its POINT_DATA, for cell data cases.
std::string cube_cells(const std::string& cell_data) { return kCube.substr(0, kCube.find("POINT_DATA")) + cell_data; }

TEST_CASE("legacy: cell data count differs from the cells", "[bad-input]") {
    expect_legacy_error("cdcount", cube_cells("CELL_DATA 2\nSCALARS c float 1\nLOOKUP_TABLE default\n1 2\n"),
                        "line 13: CELL_DATA 2 does not match the 1 cells");
    expect_legacy_error("cdfield", cube_cells("CELL_DATA 1\nFIELD f 1\nq 3 2 float\n1 2 3 4 5 6\n"),
                        "FIELD array 'q' has 2 values but the file has 1 cells");
}

TEST_CASE("legacy: a cell vector cut short", "[bad-input]") {
    expect_legacy_error("cdshort", cube_cells("CELL_DATA 1\nVECTORS u float\n1 2\n"),
                        "line 14: attribute has 2 values where 3 are expected");
}

TEST_CASE("legacy: a cell tensor is a 9-component cell field, a 4-component array is skipped", "[bad-input]") {
    ScratchDir dir("cdtensor");
    test::spit(dir / "t.vtk", cube_cells("CELL_DATA 1\nTENSORS t float\n1 2 3 4 5 6 7 8 9\n"
                                         "FIELD f 1\nq 4 1 float\n1 2 3 4\n"));
    const HexMesh mesh = read_mesh(dir / "t.vtk");
    REQUIRE(mesh.fields.size() == 1);
    CHECK(mesh.fields[0].centre == FieldCentre::cell);
    CHECK(mesh.fields[0].components == 9);
    CHECK(mesh.fields[0].frame(0, 8, 1) == std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9});
    REQUIRE(mesh.skipped_arrays.size() == 1);
    CHECK(mesh.skipped_arrays[0] == SkippedArray{"cell array 'q'", "4 components (a cell field has 1, 3, 6 or 9)"});
}

TEST_CASE("vtu: a cell array shorter than its components say", "[bad-input]") {
    expect_fixture_edit_error("cdcomp", "vtk_xml_ascii.vtu", "Name=\"cellvel\" NumberOfComponents=\"3\"",
                              "Name=\"cellvel\" NumberOfComponents=\"9\"",
                              "DataArray 'cellvel' has 24 values where 72 are expected");
}

TEST_CASE("pvd: a frame whose cell fields differ from the first frame's is named", "[bad-input]") {
    ScratchDir dir("pvdcells");
    const std::string frame = test::slurp(fixture("series_0.vtu"));
    test::spit(dir / "a.vtu", frame);
    test::spit(dir / "b.vtu", replace_once(frame, "Name=\"cellvel\"", "Name=\"cellspeed\""));
    test::spit(dir / "s.pvd", "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"><Collection>\n"
                              "<DataSet timestep=\"0\" file=\"a.vtu\"/><DataSet timestep=\"1\" file=\"b.vtu\"/>\n"
                              "</Collection></VTKFile>\n");
    require_input_error([&] { read_mesh(dir / "s.pvd"); }, dir / "b.vtu",
                        "cellspeed (cell, 3 components)] differ from the first frame's");
}

TEST_CASE("legacy: unknown keyword", "[bad-input]") {
    expect_legacy_error("keyword", kCube + "BANANAS 3\n", "unknown keyword 'BANANAS'");
}

TEST_CASE("vtu: malformed XML", "[bad-input]") {
    const std::string text = test::slurp(fixture("vtk_xml_ascii.vtu"));
    expect_file_error("xml", "cut.vtu", text.substr(0, text.size() / 2), "malformed XML");
}

TEST_CASE("vtu: wrong cell count", "[bad-input]") {
    expect_fixture_edit_error("cellcount", "vtk_xml_ascii.vtu", "NumberOfCells=\"8\"", "NumberOfCells=\"9\"",
                              "has 8 values where 9 are expected");
}

TEST_CASE("vtu: absurd point count", "[bad-input]") {
    expect_fixture_edit_error("abspoints", "vtk_xml_ascii.vtu", "NumberOfPoints=\"27\"",
                              "NumberOfPoints=\"99999999999999999\"", "absurd NumberOfPoints");
    expect_fixture_edit_error("bigpoints", "vtk_xml_appended_raw.vtu", "NumberOfPoints=\"27\"",
                              "NumberOfPoints=\"2700000000\"", "are expected");
}

TEST_CASE("vtu: base64 garbage", "[bad-input]") {
    // Inside the first inline array (pressure), after its header.
    const std::string text = test::slurp(fixture("vtk_xml_binary.vtu"));
    const std::size_t at = text.find('>', text.find("Name=\"pressure\"")) + 20;
    std::string bad = text;
    bad[at] = '!';
    expect_file_error("b64", "bad.vtu", bad, "invalid base64 character '!'");
}

TEST_CASE("vtu: zlib data that does not decompress", "[bad-input]") {
    std::string text = test::slurp(fixture("vtk_xml_appended_raw_zlib.vtu"));
    // The first array's blocks start after its header (UInt32 words: 3 + block count); flip
    // bytes inside its first compressed block.
    const std::size_t base = text.find('_', text.find("<AppendedData")) + 1;
    std::uint32_t blocks = 0;
    std::memcpy(&blocks, text.data() + base, 4);
    const std::size_t data = base + 4 * (3 + blocks);
    for (std::size_t i = 2; i < 12; ++i) text[data + i] = static_cast<char>(text[data + i] ^ 0x5a);
    expect_file_error("zlib", "bad.vtu", text, "does not decompress");
}

TEST_CASE("vtu: appended data cut short", "[bad-input]") {
    const std::string text = test::slurp(fixture("vtk_xml_appended_raw.vtu"));
    // The file ends with offsets (4 + 64 bytes), types (4 + 8) and 29 bytes of closing tags:
    // cut inside the offsets.
    expect_file_error("short", "short.vtu", text.substr(0, text.size() - 50), "the file holds at most");
}

TEST_CASE("vtu: an appended offset beyond the data", "[bad-input]") {
    expect_fixture_edit_error("offset", "vtk_xml_appended_raw.vtu", "offset=\"0\"", "offset=\"99999999\"",
                              "lies beyond the appended data");
}

TEST_CASE("vtu: a declared array size that disagrees", "[bad-input]") {
    // meshio's raw file: the Points array header says 648 bytes; claim Float32 so 324 are expected.
    expect_fixture_edit_error("declared", "vtk_xml_appended_raw.vtu", "type=\"Float64\" Name=\"Points\"",
                              "type=\"Float32\" Name=\"Points\"", "its header declares 648 bytes but 324 are expected");
}

TEST_CASE("vtu: unsupported compressor and data set type", "[bad-input]") {
    expect_fixture_edit_error("lz4", "vtk_xml_appended_raw_zlib.vtu", "vtkZLibDataCompressor", "vtkLZ4DataCompressor",
                              "unsupported compressor 'vtkLZ4DataCompressor'");
    expect_fixture_edit_error("polydata", "vtk_xml_ascii.vtu", "type=\"UnstructuredGrid\"", "type=\"PolyData\"",
                              "only UnstructuredGrid");
}

TEST_CASE("vtu: connectivity out of range", "[bad-input]") {
    expect_fixture_edit_error("vturange", "vtk_xml_ascii.vtu", "RangeMax=\"26\">\n          0 ",
                              "RangeMax=\"26\">\n          27 ",
                              "refers to point 27, but the file has 27 points");
}

TEST_CASE("vtu: non-hexahedral cells are listed per type", "[bad-input]") {
    require_input_error([] { read_mesh(fixture("vtk_xml_mixed.vtu")); }, fixture("vtk_xml_mixed.vtu"),
                        "3 cells are not hexahedra: 2 VTK_TETRA (10), 1 VTK_WEDGE (13)");
}

TEST_CASE("pvd: a frame with other geometry is named", "[bad-input]") {
    require_input_error([] { read_mesh(fixture("series_moved.pvd")); }, fixture("series_moved_1.vtu"),
                        "geometry differs from the first frame: point 5");
}

TEST_CASE("pvd: a missing frame file is named", "[bad-input]") {
    ScratchDir dir("pvdmissing");
    // Frames 0 and 1 by absolute path to the fixtures, frame 2 relative to the scratch .pvd.
    std::string pvd = test::slurp(fixture("series.pvd"));
    for (const char* frame : {"series_0.vtu", "series_1.vtu"}) {
        std::string absolute("file=\"");
        absolute.append(fixture(frame).string());
        pvd = replace_once(pvd, std::string("file=\"").append(frame), absolute);
    }
    test::spit(dir / "s.pvd", replace_once(pvd, "series_2.vtu", "gone.vtu"));
    require_input_error([&] { read_mesh(dir / "s.pvd"); }, dir / "gone.vtu", "cannot open");
}

TEST_CASE("pvd: missing timestep and empty collection", "[bad-input]") {
    ScratchDir dir("pvdbad");
    const std::string pvd = test::slurp(fixture("series.pvd"));
    test::spit(dir / "t.pvd", replace_once(pvd, "timestep=\"0.5\"", "timestep=\"soon\""));
    require_input_error([&] { read_mesh(dir / "t.pvd"); }, dir / "t.pvd", "bad timestep 'soon'");
    test::spit(dir / "e.pvd", "<VTKFile type=\"Collection\"><Collection/></VTKFile>");
    require_input_error([&] { read_mesh(dir / "e.pvd"); }, dir / "e.pvd", "lists no data sets");
}

TEST_CASE("unknown extension and missing file", "[bad-input]") {
    require_input_error([] { read_mesh("mesh.obj"); }, "mesh.obj", "unsupported mesh file extension '.obj'");
    require_input_error([] { read_mesh("/nonexistent/mesh.vtu"); }, "/nonexistent/mesh.vtu", "cannot open");
}

// Every prefix-truncation and many byte flips of every fixture kind: either a mesh or an
// InputError, nothing else (run under the sanitizer build to catch memory errors too).
TEST_CASE("damaged fixtures give InputError or a mesh, never anything else", "[bad-input]") {
    const char* names[] = {"vtk_legacy_ascii_v42_f64.vtk", "vtk_legacy_binary_v51_f64.vtk", "vtk_legacy_binary_v42_f32.vtk",
                           "vtk_xml_ascii.vtu", "vtk_xml_binary_zlib.vtu", "vtk_xml_appended_raw.vtu",
                           "vtk_xml_appended_base64_zlib_uint64.vtu", "vtk_xml_binary_uint64_bigendian.vtu",
                           "meshio_zlib.vtu", "meshio_legacy_v51_binary.vtk"};
    ScratchDir dir("damage");
    std::mt19937 rng(12345);
    std::size_t errors = 0, reads = 0;
    for (const char* name : names) {
        const std::string bytes = test::slurp(fixture(name));
        const auto path = dir / name;
        auto attempt = [&](const std::string& content) {
            test::spit(path, content);
            ++reads;
            try {
                const HexMesh m = read_mesh(path);
                for (const Field& f : m.fields) (void)f.frame(0, m.vertices.size());
            } catch (const InputError&) {
                ++errors;
            }
        };
        for (std::size_t cut = 0; cut < bytes.size(); cut += 1 + bytes.size() / 60) attempt(bytes.substr(0, cut));
        for (int k = 0; k < 60; ++k) {
            std::string flipped = bytes;
            const std::size_t at = std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng);
            flipped[at] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
            attempt(flipped);
        }
    }
    CHECK(errors > reads / 2);  // the truncations alone are all errors
}
