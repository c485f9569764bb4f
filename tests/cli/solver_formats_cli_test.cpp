// The solver formats as a user meets them: VTKHDF and CGNS files made by third-party writers
// (tests/mesh/data/make_solver_fixtures.py) bake, validate with the exact and oracle passes and
// render, cell-centred solutions and vectors included, and the periodicity CGNS zones declare is
// reported.
#include <catch2/catch.hpp>
#include <cgnslib.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <utility>

#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

std::filesystem::path solver_fixture(const std::string& name) {
    return std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data" / name;
}

nlohmann::json sidecar(const std::string& name) {
    return nlohmann::json::parse(slurp(solver_fixture(name + ".json")));
}

// Renders `archive` with `options` (field, frame, interpolation) and checks that the render's value
// range is that of `values`, as VTK's reader read them; returns the render report.
nlohmann::json check_render_range(const std::filesystem::path& archive, const std::filesystem::path& dir,
                                  const std::string& options, const std::vector<float>& values) {
    const auto report = dir / "render.json";
    const auto render = run_tool(kRender, shell_quote(archive) + " -o " + shell_quote(dir / "r.exr") + " --png " +
                                              shell_quote(dir / "r.png") + " --json " + shell_quote(report) +
                                              " --size 48x32 " + options);
    INFO(render.err);
    REQUIRE(render.exit_code == 0);
    CHECK(slurp(dir / "r.png").substr(1, 3) == "PNG");
    const auto r = nlohmann::json::parse(slurp(report));
    CHECK(r["range"][0].get<float>() == *std::min_element(values.begin(), values.end()));
    CHECK(r["range"][1].get<float>() == *std::max_element(values.begin(), values.end()));
    return r;
}

// Bakes `name`, validates it with --exact --oracle 10000, renders `field` at `frame` and checks
// that the render's value range is the range of that frame's values as VTK's reader read them.
void bake_validate_render(const std::string& name, const std::string& field, std::size_t frame,
                          const std::string& sidecar_name = "") {
    TempDir dir;
    const auto archive = dir / "mesh.cylacc";
    const auto bake = run_tool(kBake, shell_quote(solver_fixture(name)) + " -o " + shell_quote(archive) + " --quiet");
    INFO(bake.err);
    REQUIRE(bake.exit_code == 0);

    const auto validate = run_tool(kValidate, shell_quote(archive) + " --exact --oracle 10000 --json");
    INFO(validate.out << validate.err);
    REQUIRE(validate.exit_code == 0);
    const auto v = nlohmann::json::parse(validate.out);
    CHECK(v["ok"] == true);
    CHECK(v["details"]["exact"]["violations"] == 0);
    CHECK(v["details"]["oracle"]["structures"].size() == 8);
    for (const auto& s : v["details"]["oracle"]["structures"]) {
        CHECK(s["cell_mismatches"] == 0);
        CHECK(s["surface_mismatches"] == 0);
    }

    const auto values = sidecar(sidecar_name.empty() ? name : sidecar_name)["fields"][field][frame].get<std::vector<float>>();
    const auto r = check_render_range(archive, dir.path, "--field " + field + " --frame " + std::to_string(frame), values);
    CHECK(r["field"] == field);
    CHECK(r["frame"] == frame);
}

}  // namespace

TEST_CASE("a transient VTKHDF file from vtkHDFWriter bakes, validates --exact --oracle and renders its point fields") {
    bake_validate_render("vtk_hdf_transient.vtkhdf", "temperature", 1);
    bake_validate_render("vtk_hdf_transient.vtkhdf", "pressure", 2);
}

TEST_CASE("a multi-zone structured CGNS file bakes, validates --exact --oracle and renders its vertex solution") {
    bake_validate_render("cgns_structured_vertex.cgns", "Temperature", 0);
    bake_validate_render("cgns_structured_vertex.cgns", "Pressure", 0);
}

TEST_CASE("a two-zone structured CGNS file from pyCGNS with a cell-centred solution bakes, validates and renders") {
    bake_validate_render("pycgns_sector.cgns", "Pressure", 0);
}

TEST_CASE("a CGNS zone periodic onto itself (Periodic_t, 45°) is folded 8-fold as the file declares, validated on "
          "its wheel and rendered whole, and --periodic none bakes the sector alone") {
    bake_validate_render("cgns_periodic_sector.cgns", "Pressure", 0);
    TempDir dir;
    const std::string input = shell_quote(solver_fixture("cgns_periodic_sector.cgns"));
    const auto folded = run_tool(kBake, input + " -o " + shell_quote(dir / "f.cylacc") + " --json");
    INFO(folded.err);
    REQUIRE(folded.exit_code == 0);
    const auto f = nlohmann::json::parse(folded.out);
    CHECK(f["periodicity"] == sidecar("cgns_periodic_sector.cgns")["periodicity"]);
    CHECK(f["periodic"]["copies"] == 8);
    CHECK(f["periodic"]["declared_by"] == "the input");
    CHECK(f["periodic"]["face_pairs"] == 6);  // the 3 x 2 cells of the zone's i = 1 face
    CHECK(f["periodic"]["worst_mismatch_m"].get<double>() < 1e-12);
    const auto validate = run_tool(kValidate, shell_quote(dir / "f.cylacc") + " --oracle 10000 --json");
    INFO(validate.out << validate.err);
    REQUIRE(validate.exit_code == 0);
    CHECK(nlohmann::json::parse(validate.out)["details"]["oracle"]["periodic_wheel"]["cells"] == 8 * 30);
    const auto whole = run_tool(kBake, input + " -o " + shell_quote(dir / "w.cylacc") + " --periodic none --json");
    REQUIRE(whole.exit_code == 0);
    CHECK(nlohmann::json::parse(whole.out)["periodic"].is_null());
}

TEST_CASE("a CGNS series of one file per step bakes its frames in step order, validates and renders") {
    bake_validate_render("cgns_series_*.cgns", "Temperature", 1, "cgns_series_STAR.cgns");
    bake_validate_render("cgns_series_*.cgns", "Pressure", 0, "cgns_series_STAR.cgns");
}

TEST_CASE("a CGNS file's cell-centred solution and its vector bake, validate and render, and its periodicity is reported") {
    TempDir dir;
    const std::string name = "cgns_structured_transient.cgns";
    const auto input = shell_quote(solver_fixture(name));
    const auto dry = run_tool(kBake, input + " --dry-run --json");
    INFO(dry.err);
    REQUIRE(dry.exit_code == 0);
    const auto d = nlohmann::json::parse(dry.out);
    REQUIRE(d["fields"].size() == 2);
    CHECK(d["fields"][0] == nlohmann::json({{"name", "Pressure"}, {"frames", 2}, {"association", "cell"}, {"components", 1}}));
    CHECK(d["fields"][1] == nlohmann::json({{"name", "Velocity"}, {"frames", 2}, {"association", "cell"}, {"components", 3}}));
    const auto expected = sidecar(name)["periodicity"];
    CHECK(d["periodicity"] == expected);
    CHECK(d["hexahedra"] == 16);

    const auto archive = dir / "rotor.cylacc";
    const auto bake = run_tool(kBake, input + " -o " + shell_quote(archive) + " --json");
    INFO(bake.err);
    REQUIRE(bake.exit_code == 0);
    const auto b = nlohmann::json::parse(bake.out);
    CHECK(b["unstored_fields"] == nlohmann::json::array());
    CHECK(b["periodicity"] == expected);
    CHECK(std::count_if(b["sections"].begin(), b["sections"].end(),
                        [](const nlohmann::json& s) { return s["kind"] == "field_tuples"; }) == 4);  // 2 fields × 2 frames
    const auto validate = run_tool(kValidate, shell_quote(archive) + " --exact --oracle 10000");
    INFO(validate.out << validate.err);
    CHECK(validate.exit_code == 0);

    // Piecewise constant, the render's range is that of the cell values VTK's reader read.
    check_render_range(archive, dir.path, "--field Pressure --frame 1 --interpolation constant",
                       sidecar(name)["fields"]["Pressure"][1].get<std::vector<float>>());
    const auto radial = run_tool(kRender, shell_quote(archive) + " -o " + shell_quote(dir / "u.exr") +
                                              " --size 48x32 --field Velocity:radial --interpolation constant");
    INFO(radial.err);
    CHECK(radial.exit_code == 0);

    const auto text = run_tool(kBake, input + " -o " + shell_quote(dir / "text.cylacc"));
    CHECK(text.exit_code == 0);
    CHECK(text.out.find("fields: Pressure (cell), Velocity (cell, 3 components)") != std::string::npos);
    CHECK(text.out.find("fields not stored") == std::string::npos);
    CHECK(text.out.find("periodic       zone 'blade_1' to 'blade_2' (Periodic_blade_1): rotation (0, 0, 0.698132)") !=
          std::string::npos);

    const auto asked = run_tool(kBake, input + " -o " + shell_quote(dir / "asked.cylacc") + " --fields Velocity --json");
    INFO(asked.err);
    CHECK(asked.exit_code == 0);
    const auto a = nlohmann::json::parse(asked.out);
    CHECK(std::count_if(a["sections"].begin(), a["sections"].end(),
                        [](const nlohmann::json& s) { return s["kind"] == "field_tuples"; }) == 2);
}

// ParaView 5.11's writer stamps its files CGNS 4.2 (data/make_paraview_cgns.py). Built with a
// CGNS 4 library, the bake reads its cell solution and vector; with Debian 12's CGNS 3.4 it
// names both versions in one line and writes nothing.
TEST_CASE("a CGNS file from ParaView's writer bakes, validates and renders its cell field, or is refused by version") {
    TempDir dir;
    const std::string name = "paraview_sector.cgns";
    const auto input = shell_quote(solver_fixture(name));
    const auto archive = dir / "sector.cylacc";
    const auto bake = run_tool(kBake, input + " -o " + shell_quote(archive) + " --json");
    INFO(bake.err);
    if constexpr (CGNS_VERSION < 4000) {
        CHECK(bake.exit_code == 1);
        CHECK(bake.err == "cylacc-bake: error: " + solver_fixture(name).string() +
                              ": was written by version 4.2 of the CGNS library; cylacc is built with version " +
                              std::to_string(CGNS_VERSION / 1000) + "." + std::to_string(CGNS_VERSION / 100 % 10) +
                              ", which reads files of version 3.x and older\n");
        CHECK_FALSE(std::filesystem::exists(archive));
        return;
    }
    REQUIRE(bake.exit_code == 0);
    const auto b = nlohmann::json::parse(bake.out);
    CHECK(b["unstored_fields"] == nlohmann::json::array());

    const auto validate = run_tool(kValidate, shell_quote(archive) + " --exact --oracle 10000 --json");
    INFO(validate.out << validate.err);
    REQUIRE(validate.exit_code == 0);
    const auto v = nlohmann::json::parse(validate.out);
    CHECK(v["ok"] == true);
    CHECK(v["details"]["exact"]["violations"] == 0);

    check_render_range(archive, dir.path, "--field Pressure --interpolation constant",
                       sidecar(name)["fields"]["Pressure"][0].get<std::vector<float>>());
}

TEST_CASE("cylacc-bake --export-mesh of a VTKHDF file writes its point and cell fields, vectors included") {
    TempDir dir;
    const auto vtu = dir / "export.vtu";
    const auto run = run_tool(kBake, shell_quote(solver_fixture("vtk_hdf_transient.vtkhdf")) + " --export-mesh " + shell_quote(vtu));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const std::string xml = slurp(vtu);
    CHECK(xml.find("Name=\"pressure\"") != std::string::npos);
    CHECK(xml.find("Name=\"temperature\"") != std::string::npos);
    CHECK(xml.find("Name=\"velocity\" NumberOfComponents=\"3\"") != std::string::npos);
    CHECK(xml.find("<CellData>") != std::string::npos);
}

TEST_CASE("cylacc-bake reads a CGNS zone with mixed sections only with --skip-non-hex, as it reads VTK files") {
    const auto input = shell_quote(solver_fixture("cgns_unstructured_mixed.cgns"));
    const auto refused = run_tool(kBake, input + " --dry-run");
    CHECK(refused.exit_code == 1);
    CHECK(refused.err.find("1 cell is not hexahedra: 1 VTK_WEDGE (13); use --skip-non-hex to drop them") != std::string::npos);
    const auto dry = run_tool(kBake, input + " --dry-run --json --skip-non-hex");
    INFO(dry.err);
    REQUIRE(dry.exit_code == 0);
    const auto d = nlohmann::json::parse(dry.out);
    CHECK(d["hexahedra"] == 3);
    CHECK(d["skipped_cells"] == 1);
    CHECK(d["input_cell_types"]["VTK_WEDGE"] == 1);
}

TEST_CASE("cylacc-bake on a truncated VTKHDF or CGNS file prints one line naming it, exits 1 and writes nothing") {
    TempDir dir;
    for (const auto& [name, problem] : {std::pair<std::string, std::string>{"vtk_hdf_transient.vtkhdf", "HDF5 cannot open the file (truncated or damaged)"},
                                        {"cgns_structured_transient.cgns", "is not a CGNS file (or is truncated or damaged)"}}) {
        const std::string bytes = slurp(solver_fixture(name));
        const auto cut = dir / ("cut_" + name);
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
        const auto out = dir / "out.cylacc";
        const auto run = run_tool(kBake, shell_quote(cut) + " -o " + shell_quote(out));
        INFO(run.err);
        CHECK(run.exit_code == 1);
        CHECK(run.err == "cylacc-bake: error: " + cut.string() + ": " + problem + "\n");
        CHECK(run.out.empty());
        CHECK(!std::filesystem::exists(out));
    }
}
