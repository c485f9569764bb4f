#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <algorithm>
#include <set>
#include <sstream>
#include <vector>

#include "tests/bounds/wall_sector.h"
#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// One unit cube as a VTK legacy ASCII file; `x0` lets a test put a NaN into the first point.
std::string one_cube_vtk(const std::string& x0 = "0") {
    return "# vtk DataFile Version 4.2\ncube\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n" + x0 +
           " 0 0  1 0 0  1 1 0  0 1 0  0 0 1  1 0 1  1 1 1  0 1 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n";
}

// The wall sector of tests/bounds/wall_sector.h as a VTK legacy ASCII file, coordinates to 17 digits.
std::string wall_sector_vtk(double first) {
    const cylacc::HexMesh m = cylacc::test::wall_sector_mesh(first);
    std::ostringstream vtk;
    vtk.precision(17);
    vtk << "# vtk DataFile Version 4.2\nwall sector\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " << m.vertices.size()
        << " double\n";
    for (const cylacc::Vec3d& v : m.vertices) vtk << v.x << ' ' << v.y << ' ' << v.z << '\n';
    vtk << "CELLS " << m.hexes.size() << ' ' << 9 * m.hexes.size() << '\n';
    for (const cylacc::Hex& h : m.hexes) {
        vtk << '8';
        for (std::uint32_t v : h) vtk << ' ' << v;
        vtk << '\n';
    }
    vtk << "CELL_TYPES " << m.hexes.size() << '\n';
    for (std::size_t c = 0; c < m.hexes.size(); ++c) vtk << "12\n";
    return vtk.str();
}
}  // namespace

TEST_CASE("cylacc-bake --help teaches the input forms and exits 0") {
    const auto run = run_tool(kBake, "--help");
    CHECK(run.exit_code == 0);
    CHECK(run.out.find("synthetic:PART[:SCALE]") != std::string::npos);
    CHECK(run.out.find("rotor-passage") != std::string::npos);
    CHECK(run.out.find("diffuser-passage") != std::string::npos);
    CHECK(run.out.find(".vtkhdf VTK HDF5") != std::string::npos);
    CHECK(run.out.find(".cgns structured or unstructured zones") != std::string::npos);
    CHECK(run.out.find("rotor.cgns --dry-run") != std::string::npos);
    CHECK(run.out.find("--dry-run") != std::string::npos);
    CHECK(run.out.find("Examples:") != std::string::npos);
}

TEST_CASE("cylacc-bake --version prints the version") {
    const auto run = run_tool(kBake, "--version");
    CHECK(run.exit_code == 0);
    CHECK(run.out.rfind("cylacc-bake ", 0) == 0);
}

TEST_CASE("cylacc-bake usage errors exit 2 with a hint") {
    const auto none = run_tool(kBake, "");
    CHECK(none.exit_code == 2);
    CHECK(none.err.find("Try 'cylacc-bake --help'") != std::string::npos);
    const auto unknown = run_tool(kBake, "synthetic:rotor:0.001 --dry-rum");
    CHECK(unknown.exit_code == 2);
    CHECK(unknown.err.find("did you mean --dry-run?") != std::string::npos);
    const auto nothing = run_tool(kBake, "synthetic:rotor:0.001");
    CHECK(nothing.exit_code == 2);
}

TEST_CASE("cylacc-bake rejects impossible synthetic inputs naming them") {
    const auto part = run_tool(kBake, "synthetic:impeller --dry-run");
    CHECK(part.exit_code == 1);
    CHECK(part.err.find("synthetic:impeller: unknown synthetic part 'impeller'") != std::string::npos);
    TempDir dir;
    const auto passage = run_tool(kBake, "synthetic:rotor-passag -o " + shell_quote(dir / "x.cylacc"));
    CHECK(passage.exit_code == 1);
    CHECK(passage.err == "cylacc-bake: error: synthetic:rotor-passag: unknown synthetic part 'rotor-passag'; "
                         "expected diffuser, inlet, rotor, rotor-passage or diffuser-passage\n");
    CHECK_FALSE(std::filesystem::exists(dir / "x.cylacc"));
    for (const char* scale : {"0", "-1", "nan", "1e9", "abc"}) {
        const auto run = run_tool(kBake, std::string("synthetic:rotor:") + scale + " --dry-run");
        INFO(scale << ": " << run.err);
        CHECK(run.exit_code == 1);
        CHECK(run.err.find(std::string("synthetic:rotor:") + scale + ": ") != std::string::npos);
    }
    const auto axis = run_tool(kBake, "synthetic:rotor:0.001 --dry-run --axis 0,0,0,0,0,0");
    CHECK(axis.exit_code == 1);
    CHECK(axis.err.find("--axis") != std::string::npos);
}

TEST_CASE("cylacc-bake --dry-run --json reports the mesh and writes nothing") {
    TempDir dir;
    write_text(dir / "cube.vtk", one_cube_vtk());
    const auto run = run_tool(kBake, shell_quote(dir / "cube.vtk") + " --dry-run --json");
    REQUIRE(run.exit_code == 0);
    const auto j = nlohmann::json::parse(run.out);
    CHECK(j["hexahedra"] == 1);
    CHECK(j["vertices"] == 8);
    CHECK(j["input_cell_types"]["VTK_HEXAHEDRON"] == 1);
    CHECK(j["bounding_box"]["max"][0] == 1.0);
    // The unit cube has a corner on the axis (x = y = 0): it touches the axis.
    CHECK(j["axis_cells"] == 1);
    CHECK(j["seam_cells"] == 0);
    CHECK(j["inverted_cells"] == 0);
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path)) ++files;
    CHECK(files == 1);
}

TEST_CASE("cylacc-bake --dry-run reports the certified validity classes, and cells that fold between samples") {
    // One cell with a positive Jacobian at its corners and centre that folds between them (the
    // corpus cell of tests/bounds/corpus.cpp, moved off the axis).
    TempDir dir;
    write_text(dir / "folded.vtk",
               "# vtk DataFile Version 3.0\nfolded\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n"
               "6.5 6.625 0.75\n6.75 6.125 0.25\n6.75 7 0.125\n6.375 6.25 0.75\n"
               "6 6.125 0.75\n7.5 6.375 1.125\n7.5 6.75 1.375\n5.625 6.875 1.875\n"
               "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n");
    const auto run = run_tool(kBake, shell_quote(dir / "folded.vtk") + " --dry-run --json");
    REQUIRE(run.exit_code == 0);
    const auto j = nlohmann::json::parse(run.out);
    CHECK(j["validity"]["valid"] == 0);
    CHECK(j["validity"]["invalid"] == 1);
    CHECK(j["validity"]["undecided"] == 0);
    CHECK(j["validity"]["valid_at_corners_and_centre_only"] == 1);
    CHECK(j["inverted_cells"] == 1);
    const auto text = run_tool(kBake, shell_quote(dir / "folded.vtk") + " --dry-run");
    CHECK(text.out.find("0 valid, 1 invalid, 0 undecided") != std::string::npos);
}

TEST_CASE("cylacc-bake reports the wall cells float32 storage collapses, and --strict refuses them stored float32") {
    TempDir dir;
    write_text(dir / "wall-1e-6.vtk", wall_sector_vtk(1e-6));
    write_text(dir / "wall-1e-9.vtk", wall_sector_vtk(1e-9));
    const auto fine = nlohmann::json::parse(run_tool(kBake, shell_quote(dir / "wall-1e-6.vtk") + " --dry-run --json").out);
    CHECK(fine["float32_storage"]["cells"] == 0);
    const auto thin = run_tool(kBake, shell_quote(dir / "wall-1e-9.vtk") + " --dry-run --json");
    REQUIRE(thin.exit_code == 0);
    const auto j = nlohmann::json::parse(thin.out);
    // float32's spacing at 0.1 m is 7.5e-9 m: the first layers (1e-9, 1.3e-9, ...) round away.
    CHECK(j["float32_storage"]["cells"].get<int>() >= 16 * 4);
    CHECK(j["float32_storage"]["collapsed"].get<int>() >= 1);
    CHECK(j["float32_storage"]["example_cells"].size() >= 1);
    const auto text = run_tool(kBake, shell_quote(dir / "wall-1e-9.vtk") + " --dry-run");
    CHECK(text.out.find("change in float32 storage") != std::string::npos);

    CHECK(text.out.find("--positions auto stores two-float positions") != std::string::npos);

    // Stored float32 (the old way), the bake warns and stores them; --strict fails with one line
    // and writes nothing.
    const auto baked = run_tool(kBake, shell_quote(dir / "wall-1e-9.vtk") + " -o " + shell_quote(dir / "a.cylacc") +
                                           " --structures cyl-bvh --positions float32");
    CHECK(baked.exit_code == 0);
    CHECK(baked.out.find("warning: ") != std::string::npos);
    const auto strict = run_tool(kBake, shell_quote(dir / "wall-1e-9.vtk") + " -o " + shell_quote(dir / "b.cylacc") +
                                            " --structures cyl-bvh --strict --positions float32");
    CHECK(strict.exit_code == 1);
    CHECK(strict.err.find("change in float32 storage") != std::string::npos);
    CHECK(strict.err.find("--strict") != std::string::npos);
    CHECK(std::count(strict.err.begin(), strict.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "b.cylacc"));
    const auto strict_fine = run_tool(kBake, shell_quote(dir / "wall-1e-6.vtk") + " -o " +
                                                 shell_quote(dir / "c.cylacc") + " --structures cyl-bvh --strict");
    CHECK(strict_fine.exit_code == 0);
}

TEST_CASE("cylacc-bake --positions auto stores the wall cells two-float, loses none of them, and --strict accepts that") {
    TempDir dir;
    for (const char* first : {"1e-6", "1e-9"}) {
        INFO("first cell " << first << " m");
        const auto mesh = dir / (std::string("wall-") + first + ".vtk");
        write_text(mesh, wall_sector_vtk(std::stod(first)));
        const auto out = dir / (std::string("wall-") + first + ".cylacc");
        // --strict: nothing is lost when the positions are two-float.
        const auto run = run_tool(kBake, shell_quote(mesh) + " -o " + shell_quote(out) + " --strict --json");
        REQUIRE(run.exit_code == 0);
        const auto j = nlohmann::json::parse(run.out);
        CHECK(j["positions"] == "two-float");
        CHECK(j["float32_storage"]["beyond_float_aspect"].get<int>() > 0);
        bool residuals = false, double_cells = false;
        for (const auto& s : j["sections"]) {
            residuals = residuals || s["name"] == "position_residuals";
            double_cells = double_cells || s["name"] == "double_cells";
        }
        CHECK(residuals);
        // Chosen, only the cells float32 loses and their neighbours are located in double: at
        // 1e-6 m the thinnest layers (the rest of the sector stays float), at 1e-9 m all of it.
        const auto cells = j["cells"].get<std::size_t>(), in_double = j["double_cells"].get<std::size_t>();
        CHECK(double_cells);
        CHECK(in_double >= j["float32_storage"]["beyond_float_aspect"].get<std::size_t>());
        if (std::string(first) == "1e-6") CHECK(in_double < cells / 4);
        if (std::string(first) == "1e-9") CHECK(in_double == cells);
        const auto text = run_tool(kBake, shell_quote(mesh) + " -o " + shell_quote(out));
        CHECK(text.out.find("positions: two-float") != std::string::npos);
        CHECK(text.out.find(std::to_string(in_double) + " of " + std::to_string(cells) +
                            " cells located in double arithmetic") != std::string::npos);
        CHECK(text.out.find("aspect ratio beyond 4096") != std::string::npos);
        // The oracles (Embree over the cells, double predicate) agree with every structure.
        const auto valid = run_tool(kValidate, shell_quote(out) + " --exact --oracle 100000");
        CHECK(valid.exit_code == 0);
        CHECK(valid.out.find("(valid)") != std::string::npos);
        CHECK(valid.out.find("O001") == std::string::npos);
    }
    // Stored float32, the 1e-9 m cells lose samples the oracles find: the validator says so.
    const auto float32 = dir / "wall-1e-9-float32.cylacc";
    REQUIRE(run_tool(kBake, shell_quote(dir / "wall-1e-9.vtk") + " -o " + shell_quote(float32) +
                                " --positions float32 --quiet")
                .exit_code == 0);
    const auto lost = run_tool(kValidate, shell_quote(float32) + " --oracle 100000");
    CHECK(lost.exit_code == 1);
    CHECK(lost.out.find("O001") != std::string::npos);
}

TEST_CASE("cylacc-bake --positions: the pump and the OpenFOAM mixer stay float32, and impossible requests are refused") {
    TempDir dir;
    const auto pump = nlohmann::json::parse(run_tool(kBake, "synthetic:rotor:0.02 --dry-run --json").out);
    CHECK(pump["float32_storage"]["cells"] == 0);
    CHECK(pump["float32_storage"]["beyond_float_aspect"] == 0);
    const auto rotor = run_tool(kBake, "synthetic:rotor:0.02 -o " + shell_quote(dir / "r.cylacc") + " --json");
    REQUIRE(rotor.exit_code == 0);
    CHECK(nlohmann::json::parse(rotor.out)["positions"] == "float32");
    const auto mixer_mesh = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data/openfoam_mixer.vtu";
    const auto mixer = run_tool(kBake, shell_quote(mixer_mesh) + " -o " + shell_quote(dir / "m.cylacc") +
                                           " --periodic none --json --structures cyl-bvh");
    REQUIRE(mixer.exit_code == 0);
    CHECK(nlohmann::json::parse(mixer.out)["positions"] == "float32");
    // Asked for, two-float positions are stored whatever the mesh.
    const auto asked = run_tool(kBake, "synthetic:rotor:0.02 -o " + shell_quote(dir / "r2.cylacc") +
                                           " --positions two-float --json --structures cyl-bvh");
    REQUIRE(asked.exit_code == 0);
    const auto asked_json = nlohmann::json::parse(asked.out);
    CHECK(asked_json["positions"] == "two-float");
    // Asked for, every cell is located in double: no double_cells set.
    CHECK(asked_json["double_cells"] == asked_json["cells"]);
    for (const auto& s : asked_json["sections"]) CHECK(s["name"] != "double_cells");
    // The scene file's key.
    write_text(dir / "scene.json", R"({"positions": "two-float", "structures": ["cart-grid"]})");
    const auto scene = run_tool(kBake, "synthetic:rotor:0.02 -o " + shell_quote(dir / "r3.cylacc") + " --scene " +
                                           shell_quote(dir / "scene.json") + " --json");
    REQUIRE(scene.exit_code == 0);
    CHECK(nlohmann::json::parse(scene.out)["positions"] == "two-float");
    write_text(dir / "bad.json", R"({"positions": "half"})");
    const auto bad_scene = run_tool(kBake, "synthetic:rotor:0.02 -o " + shell_quote(dir / "r4.cylacc") + " --scene " +
                                               shell_quote(dir / "bad.json"));
    CHECK(bad_scene.exit_code == 1);
    CHECK(bad_scene.err.find("'positions'") != std::string::npos);
    CHECK(std::count(bad_scene.err.begin(), bad_scene.err.end(), '\n') == 1);
    // An unknown value, and two-float positions in a periodic sector: one line, exit 1, nothing written.
    const auto bad = run_tool(kBake, "synthetic:rotor:0.02 -o " + shell_quote(dir / "r5.cylacc") + " --positions half");
    CHECK(bad.exit_code == 1);
    CHECK(bad.err.find("--positions") != std::string::npos);
    CHECK(bad.err.find("two-float") != std::string::npos);
    CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
    const auto periodic = run_tool(kBake, "synthetic:rotor-passage:0.02 -o " + shell_quote(dir / "p.cylacc") +
                                              " --positions two-float");
    CHECK(periodic.exit_code == 1);
    CHECK(periodic.err.find("--periodic none") != std::string::npos);
    CHECK(std::count(periodic.err.begin(), periodic.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "p.cylacc"));
    CHECK_FALSE(std::filesystem::exists(dir / "r5.cylacc"));
    const auto help = run_tool(kBake, "--help");
    CHECK(help.out.find("--positions auto|float32|two-float") != std::string::npos);
}

TEST_CASE("cylacc-bake reports the synthetic pump's hard cells") {
    const auto run = run_tool(kBake, "synthetic:inlet:0.002 --dry-run --json");
    REQUIRE(run.exit_code == 0);
    const auto j = nlohmann::json::parse(run.out);
    CHECK(j["name"] == "inlet");
    CHECK(j["axis_cells"].get<int>() > 0);
    CHECK(j["seam_cells"].get<int>() > 0);
    CHECK(j["fields"].size() == 2);
}

TEST_CASE("cylacc-bake refuses a NaN coordinate with one clear error and writes nothing") {
    TempDir dir;
    write_text(dir / "nan.vtk", one_cube_vtk("nan"));
    const auto out = dir / "nan.vtu";
    const auto run = run_tool(kBake, shell_quote(dir / "nan.vtk") + " --export-mesh " + shell_quote(out));
    CHECK(run.exit_code == 1);
    CHECK(run.err.find((dir / "nan.vtk").string()) != std::string::npos);
    CHECK(run.err.find("non-finite") != std::string::npos);
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("cylacc-bake names a missing input file") {
    const auto run = run_tool(kBake, "/nonexistent/pump.vtu --dry-run");
    CHECK(run.exit_code == 1);
    CHECK(run.err.find("/nonexistent/pump.vtu") != std::string::npos);
}

TEST_CASE("cylacc-bake --export-mesh writes a VTU that reads back with the same counts") {
    TempDir dir;
    const auto out = dir / "rotor.vtu";
    const auto run = run_tool(kBake, "synthetic:rotor:0.001 --export-mesh " + shell_quote(out));
    REQUIRE(run.exit_code == 0);
    REQUIRE(std::filesystem::exists(out));
    const auto synthetic = nlohmann::json::parse(run_tool(kBake, "synthetic:rotor:0.001 --dry-run --json").out);
    const auto exported = nlohmann::json::parse(run_tool(kBake, shell_quote(out) + " --dry-run --json").out);
    CHECK(exported["hexahedra"] == synthetic["hexahedra"]);
    CHECK(exported["vertices"] == synthetic["vertices"]);
    CHECK(exported["axis_cells"] == synthetic["axis_cells"]);
    CHECK(exported["seam_cells"] == synthetic["seam_cells"]);
}

TEST_CASE("cylacc-bake turns θ = 0 into the empty arc of a sector mesh: the OpenFOAM mixer has no seam cells") {
    // A 90° sector about z that straddles the world's θ = 0 (tests/mesh/data/make_openfoam_mixer.sh).
    const auto mesh = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data/openfoam_mixer.vtu";
    const auto dry = run_tool_ok(kBake, shell_quote(mesh) + " --dry-run --json");
    const auto j = nlohmann::json::parse(dry.out);
    CHECK(j["seam_cells"] == 0);
    // A quarter turn, the nearest to the empty arc's middle (225°) that leaves the cells axis-aligned.
    const double turn = j["seam_turn_degrees"].get<double>();
    CHECK((std::abs(turn - 180) < 1e-9 || std::abs(turn - 270) < 1e-9));
    const auto theta = j["cylindrical_extent"]["theta"];
    CHECK(theta[1].get<double>() - theta[0].get<double>() == Approx(std::numbers::pi / 2).margin(1e-3));
    // The bake stores what the dry run reports, and says so.
    TempDir dir;
    const auto bake = run_tool_ok(kBake, shell_quote(mesh) + " -o " + shell_quote(dir / "mixer.cylacc") + " --structures cyl-grid");
    CHECK(bake.out.find("θ = 0 turned by " + std::to_string(std::lround(turn)) + ".00°") != std::string::npos);
    // A full annulus keeps the frame it was given.
    const auto rotor = nlohmann::json::parse(run_tool_ok(kBake, "synthetic:rotor:0.002 --dry-run --json").out);
    CHECK(rotor["seam_turn_degrees"] == 0.0);
    CHECK(rotor["seam_cells"].get<int>() > 0);
}

TEST_CASE("cylacc-bake --structures auto picks Cartesian on an axis-aligned blockMesh cavity and cylindrical on the mixer") {
    const auto data = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data";
    TempDir dir;
    // OpenFOAM's icoFoam cavity, a cube of 12³ axis-aligned hexahedra (make_openfoam_cavity.sh):
    // its cells are their own boxes, and z, the default axis, runs along one edge of the cube.
    const auto cavity = run_tool_ok(kBake, shell_quote(data / "openfoam_cavity.vtu") + " -o " +
                                               shell_quote(dir / "cavity.cylacc") + " --structures auto --json");
    const auto c = nlohmann::json::parse(cavity.out);
    CHECK(c["cells"] == 1728);
    CHECK(c["space_choice"]["space"] == "cartesian");
    CHECK(c["space_choice"]["cartesian_boxes_per_point"].get<double>() < c["space_choice"]["cylindrical_boxes_per_point"].get<double>());
    std::set<std::string> stored;
    for (const auto& s : c["structures"]) stored.insert(s["structure"].get<std::string>());
    CHECK(stored == std::set<std::string>{"cart-grid", "cart-bvh"});
    // The text report names the choice and the figures behind it.
    const auto text = run_tool_ok(kBake, shell_quote(data / "openfoam_cavity.vtu") + " -o " +
                                             shell_quote(dir / "cavity.cylacc") + " --structures auto");
    CHECK(text.out.find("structures auto: cartesian (a point lies in 1.00 Cartesian and") != std::string::npos);
    // The SRFSimpleFoam mixer, a sector about z whose cells follow the axis.
    const auto mixer = nlohmann::json::parse(run_tool_ok(kBake, shell_quote(data / "openfoam_mixer.vtu") + " -o " +
                                                                    shell_quote(dir / "mixer.cylacc") + " --structures auto --json").out);
    CHECK(mixer["space_choice"]["space"] == "cylindrical");
    stored.clear();
    for (const auto& s : mixer["structures"]) stored.insert(s["structure"].get<std::string>());
    CHECK(stored == std::set<std::string>{"cyl-grid", "cyl-bvh"});
}

TEST_CASE("cylacc-bake stores the cell neighbours coherent location walks, unless --no-neighbours") {
    const auto mesh = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data/openfoam_mixer.vtu";
    TempDir dir;
    const auto with = nlohmann::json::parse(
        run_tool_ok(kBake, shell_quote(mesh) + " -o " + shell_quote(dir / "with.cylacc") + " --structures cyl-grid --json").out);
    const auto without = nlohmann::json::parse(run_tool_ok(kBake, shell_quote(mesh) + " -o " + shell_quote(dir / "without.cylacc") +
                                                                      " --structures cyl-grid --no-neighbours --json")
                                                   .out);
    const auto has_section = [](const nlohmann::json& report) {
        for (const auto& s : report["sections"])
            if (s["name"] == "cell_neighbours") return true;
        return false;
    };
    CHECK(has_section(with));
    CHECK(!has_section(without));
    // A blockMesh sector: every face inside it is shared, the outside of the sector is not.
    const auto faces = with["neighbours"]["faces"].get<std::uint64_t>();
    const auto linked = with["neighbours"]["linked_faces"].get<std::uint64_t>();
    CHECK(faces == 6 * with["cells"].get<std::uint64_t>());
    CHECK(linked > faces * 8 / 10);
    CHECK(linked < faces);
    CHECK(without["neighbours"].is_null());
    // 24 bytes per cell.
    CHECK(with["file_bytes"].get<std::uint64_t>() - without["file_bytes"].get<std::uint64_t>() >=
          24 * with["cells"].get<std::uint64_t>());
    // The scene file says the same.
    std::ofstream(dir / "scene.json") << R"({"neighbours": false, "structures": ["cyl-grid"]})";
    const auto scene = nlohmann::json::parse(run_tool_ok(kBake, shell_quote(mesh) + " --scene " + shell_quote(dir / "scene.json") +
                                                                    " -o " + shell_quote(dir / "scene.cylacc") + " --json")
                                                 .out);
    CHECK(!has_section(scene));
    // And the validator recomputes them.
    const auto valid = run_tool(kValidate, shell_quote(dir / "with.cylacc"));
    INFO(valid.out << valid.err);
    CHECK(valid.exit_code == 0);
}

TEST_CASE("cylacc-bake --skip-non-hex says how many cells it dropped, naming their VTK types in the dry run") {
    const auto mesh = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data/vtk_xml_mixed.vtu";
    TempDir dir;
    const auto refused = run_tool(kBake, shell_quote(mesh) + " -o " + shell_quote(dir / "mixed.cylacc"));
    CHECK(refused.exit_code == 1);
    const auto text = run_tool_ok(kBake, shell_quote(mesh) + " --skip-non-hex -o " + shell_quote(dir / "mixed.cylacc"));
    const auto report = nlohmann::json::parse(
        run_tool_ok(kBake, shell_quote(mesh) + " --skip-non-hex --json -o " + shell_quote(dir / "mixed.cylacc")).out);
    const auto skipped = report["skipped_cells"].get<std::uint64_t>();
    CHECK(skipped > 0);
    CHECK(text.out.find(std::to_string(skipped) + " cells that are not hexahedra skipped (--skip-non-hex)") != std::string::npos);
    const auto dry = run_tool_ok(kBake, shell_quote(mesh) + " --skip-non-hex --dry-run");
    CHECK(dry.out.find("VTK type") == std::string::npos);  // every type by its VTK name
}

TEST_CASE("cylacc-bake --periodic folds a sector, reports the check, and refuses a periodicity the mesh contradicts "
          "in one line, writing nothing") {
    TempDir dir;
    const std::string mixer = shell_quote(std::string(CYLACC_SOURCE_DIR) + "/tests/mesh/data/openfoam_mixer.vtu");
    const auto folded = run_tool(kBake, mixer + " -o " + shell_quote(dir / "m.cylacc") + " --periodic 4");
    INFO(folded.out << folded.err);
    REQUIRE(folded.exit_code == 0);
    CHECK(folded.out.find("periodic: 4 copies of 90°: 1,600 face pairs") != std::string::npos);
    CHECK(folded.out.find("periodic_turns") != std::string::npos);
    const auto dry = run_tool(kBake, mixer + " --dry-run --periodic 4");
    CHECK(dry.out.find("periodic       4 copies of 90°") != std::string::npos);
    for (const auto& [n, says] : std::vector<std::pair<std::string, std::string>>{
             {"3", "the mesh spans 90°, less than 360°/3 = 120°: 3 copies would leave gaps"},
             {"5", "no boundary face lands on another when turned by 360°/5 = 72°"},
             {"8", "the periodic boundaries do not match: turned by 360°/8 = 45°"},
             {"1", "--periodic: expected a copy count from 2 to 4096, auto or none, got '1'"},
             {"many", "--periodic: expected a copy count from 2 to 4096, auto or none, got 'many'"}}) {
        const auto out = dir / ("refused-" + n + ".cylacc");
        const auto run = run_tool(kBake, mixer + " -o " + shell_quote(out) + " --periodic " + n);
        INFO("--periodic " << n << ": " << run.err);
        CHECK(run.exit_code == 1);
        CHECK(run.err.find(says) != std::string::npos);
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(out));
    }
    // A whole wheel has no sector to fold.
    const auto wheel = run_tool(kBake, "synthetic:rotor:0.002 -o " + shell_quote(dir / "w.cylacc") + " --periodic 7");
    CHECK(wheel.exit_code == 1);
    CHECK(wheel.err == "cylacc-bake: error: synthetic:rotor:0.002: --periodic 7: the mesh covers the whole circle (no "
                       "empty arc): there is no sector to fold\n");
    CHECK_FALSE(std::filesystem::exists(dir / "w.cylacc"));
}
