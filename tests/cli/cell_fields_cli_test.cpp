// Cell-centred and vector fields as a user meets them: OpenFOAM's foamToVTK output (cell data p
// and U only, tests/mesh/data/make_openfoam_cavity_cells.sh) bakes saying what it read and what
// it skipped, validates with the exact and oracle passes, and renders piecewise constant or
// averaged to the vertices, on the GPU (lavapipe) as on the CPU reference; the sweep compares the
// two.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

std::filesystem::path data_file(const std::string& name) {
    return std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data" / name;
}

struct Baked {
    TempDir dir;
    std::filesystem::path archive;
    ToolRun run;
};

// The foamToVTK cavity baked once for the file, with the bake's text report kept.
const Baked& cavity() {
    static Baked b;
    static const bool done = [] {
        b.archive = b.dir / "cavity.cylacc";
        b.run = run_tool(kBake, shell_quote(data_file("openfoam_cavity_cells.vtu")) + " -o " + shell_quote(b.archive));
        INFO(b.run.err);
        REQUIRE(b.run.exit_code == 0);
        return true;
    }();
    (void)done;
    return b;
}

nlohmann::json render_json(const std::string& options) {
    TempDir dir;
    const auto run = run_tool(kRender, shell_quote(cavity().archive) + " -o " + shell_quote(dir / "out.exr") +
                                           " --json " + shell_quote(dir / "r.json") + " --size 40x40 " + options);
    INFO(options << "\n" << run.err);
    REQUIRE(run.exit_code == 0);
    return nlohmann::json::parse(slurp(dir / "r.json"));
}

}  // namespace

TEST_CASE("cylacc-bake reads foamToVTK's cell data as cell fields and says so") {
    const Baked& b = cavity();
    CHECK(b.run.out.find("fields: p (cell), U (cell, 3 components)\n") != std::string::npos);
    CHECK(b.run.out.find("field_tuples U, 1 frames") != std::string::npos);
    CHECK(b.run.out.find("skipped") == std::string::npos);  // nothing in the file was left out
    TempDir dir;
    const auto json = run_tool(kBake, shell_quote(data_file("openfoam_cavity_cells.vtu")) + " --json -o " +
                                          shell_quote(dir / "c.cylacc"));
    REQUIRE(json.exit_code == 0);
    const auto report = nlohmann::json::parse(json.out);
    REQUIRE(report["fields"].size() == 2);
    CHECK(report["fields"][1] == nlohmann::json({{"name", "U"}, {"association", "cell"}, {"components", 3}, {"frames", 1}}));
    CHECK(report["skipped_arrays"].empty());
}

TEST_CASE("cylacc-bake lists the arrays it skips, and why") {
    TempDir dir;
    // VTK's legacy writer: point normals and integer ids, cell integer ids and a 2-component cell array.
    const auto run = run_tool(kBake, shell_quote(data_file("vtk_legacy_binary_v51_f64.vtk")) + " -o " +
                                         shell_quote(dir / "l.cylacc"));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("fields: pressure (point), velocity_magnitude (point), temperature (point), cellval (cell), "
                       "cellvel (cell, 3 components)\n") != std::string::npos);
    CHECK(run.out.find("skipped cell array 'cellid': integer values (ids or labels, not a field)\n") != std::string::npos);
    CHECK(run.out.find("skipped cell array 'cellpair': 2 components (a cell field has 1, 3, 6 or 9)\n") !=
          std::string::npos);
    CHECK(run.out.find("skipped point array 'nrm': normals (unit vectors)\n") != std::string::npos);
    CHECK(run.out.find("skipped point array 'ids': integer values") != std::string::npos);
    // --dry-run's statistics say the same before any bake.
    const auto dry = run_tool(kBake, shell_quote(data_file("vtk_legacy_binary_v51_f64.vtk")) + " --dry-run");
    REQUIRE(dry.exit_code == 0);
    CHECK(dry.out.find("cellvel (cell, 3 components, 1 frames)") != std::string::npos);
    CHECK(dry.out.find("skipped        cell array 'cellid'") != std::string::npos);
}

TEST_CASE("the cell-field archive passes cylacc-validate's exact and oracle passes") {
    const auto run = run_tool(kValidate, shell_quote(cavity().archive) + " --exact --oracle 500");
    INFO(run.out << run.err);
    CHECK(run.exit_code == 0);
    CHECK(run.out.find("0 errors, 0 warnings") != std::string::npos);
}

TEST_CASE("piecewise constant and vertex-averaged renders of a cell field differ, on the GPU as on the CPU") {
    TempDir dir;
    const std::string base = shell_quote(cavity().archive) + " --size 40x40 --field U:x --range -0.25,0.75";
    for (const char* device : {"cpu", "gpu"}) {
        INFO(device);
        const std::string on = std::string(" --device ") + device;
        REQUIRE(run_tool(kRender, base + on + " -o " + shell_quote(dir / (std::string(device) + "-avg.exr"))).exit_code == 0);
        const auto json = dir / "c.json";
        const auto run = run_tool(kRender, base + on + " --interpolation constant -o " + shell_quote(dir / "const.exr") +
                                               " --json " + shell_quote(json) + " --compare " +
                                               shell_quote(dir / (std::string(device) + "-avg.exr")));
        INFO(run.err);
        REQUIRE(run.exit_code == 0);
        const auto report = nlohmann::json::parse(slurp(json));
        CHECK(report["field"] == "U:x");
        // The same view, the same range: only the sampling of the cell field differs, visibly.
        CHECK(report["compare"]["rmse"].get<double>() > 1e-3);
        std::filesystem::copy_file(dir / "const.exr", dir / (std::string(device) + "-const.exr"));
    }
    // The shader's piecewise-constant path against the CPU reference's: the same picture up to
    // the GPU's float sampling (a few samples at cell faces fall on the other side).
    const auto json = dir / "g.json";
    const auto run = run_tool(kRender, base + " --device cpu --interpolation constant -o " + shell_quote(dir / "x.exr") +
                                           " --json " + shell_quote(json) + " --compare " + shell_quote(dir / "gpu-const.exr"));
    REQUIRE(run.exit_code == 0);
    const auto gpu_vs_cpu = nlohmann::json::parse(slurp(json))["compare"];
    CHECK(gpu_vs_cpu["rmse"].get<double>() < 2e-3);
}

TEST_CASE("cylacc-render takes a vector's parts and refuses parts and samplings a field does not have") {
    for (const char* spec : {"U", "U:magnitude", "U:y", "U:radial", "U:tangential", "U:axial", "p"}) {
        const auto j = render_json(std::string("--device cpu --field ") + spec);
        CHECK(j["field"] == spec);
    }
    TempDir dir;
    const auto refused = [&](const std::string& options, const std::string& problem) {
        const auto run = run_tool(kRender, shell_quote(cavity().archive) + " -o " + shell_quote(dir / "bad.exr") + " " + options);
        INFO(options << "\n" << run.err);
        CHECK(run.exit_code == 1);
        CHECK(run.err.find(problem) != std::string::npos);
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(dir / "bad.exr"));
    };
    refused("--field U:w", "unknown field part 'w' in 'U:w'");
    refused("--field p:x", "field 'p' has 1 component; 'x' is not one of its parts");
    refused("--field T", "the archive has no field 'T'; it has p, U");
    // A point field has no cell values to hold constant.
    const auto rotor = dir / "rotor.cylacc";
    REQUIRE(run_tool(kBake, "synthetic:rotor:0.002 --frames 0 --quiet -o " + shell_quote(rotor)).exit_code == 0);
    const auto point = run_tool(kRender, shell_quote(rotor) + " -o " + shell_quote(dir / "bad.exr") +
                                             " --device cpu --interpolation constant");
    CHECK(point.exit_code == 1);
    CHECK(point.err.find("'constant' samples a cell field; 'pressure' holds point values") != std::string::npos);
}

TEST_CASE("cylacc-render --sweep compares a cell field piecewise constant with it averaged, each against its reference") {
    TempDir dir;
    const auto run = run_tool(kRender, shell_quote(cavity().archive) +
                                           " --sweep --device cpu --size 24x24 --field U:x --structures cart-grid"
                                           " --steps 0.004,0.002 --interpolations trilinear,constant --out-dir " +
                                           shell_quote(dir / "out"));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("references   constant against trilinear: rmse") != std::string::npos);
    const auto report = nlohmann::json::parse(slurp(dir / "out/sweep.json"));
    const auto schema = schema_check("sweep-report.schema.json", dir / "out/sweep.json");
    INFO(schema.err);
    CHECK(schema.exit_code == 0);
    const auto& refs = report["reference"]["renders"];
    REQUIRE(refs.size() == 2);
    CHECK(refs[0]["versus_first"].is_null());
    CHECK(refs[1]["interpolation"] == "constant");
    const double apart = refs[1]["versus_first"]["rmse"].get<double>();
    CHECK(apart > 1e-3);
    // Every swept render is measured against the reference of its own interpolation, and the
    // sampling error of each is well below how far the two fields are apart.
    std::size_t constant_rows = 0;
    for (const auto& row : report["rows"]) {
        constant_rows += row["interpolation"] == "constant";
        CHECK(row["rmse"].get<double>() < apart);
    }
    CHECK(constant_rows == report["rows"].size() / 2);
}

TEST_CASE("cylacc-bake --point-vectors keeps a point vector whole, and its axis-frame parts render") {
    TempDir dir;
    // foamToVTK's mixer: p and Urel at the points (interpolated by foamToVTK) and at the cells.
    const auto mixer = data_file("openfoam_mixer.vtu");
    const auto plain = run_tool(kBake, shell_quote(mixer) + " --structures cyl-bvh -o " + shell_quote(dir / "m.cylacc"));
    REQUIRE(plain.exit_code == 0);
    CHECK(plain.out.find("fields: p (point), Urel_magnitude (point), p_cell (cell), Urel (cell, 3 components)\n") !=
          std::string::npos);
    const auto vectors = run_tool(kBake, shell_quote(mixer) + " --point-vectors --structures cyl-bvh -o " +
                                             shell_quote(dir / "v.cylacc"));
    INFO(vectors.err);
    REQUIRE(vectors.exit_code == 0);
    CHECK(vectors.out.find("fields: p (point), Urel (point, 3 components), p_cell (cell), Urel_cell (cell, 3 components)\n") !=
          std::string::npos);
    const auto validate = run_tool(kValidate, shell_quote(dir / "v.cylacc") + " --exact --oracle 200");
    INFO(validate.out);
    CHECK(validate.exit_code == 0);
    // The magnitude of the stored vector renders as the old magnitude field did.
    const auto render = [&](const std::filesystem::path& archive, const std::string& field, const std::string& name) {
        const auto run = run_tool(kRender, shell_quote(archive) + " --device cpu --size 24x24 --field " + field + " -o " +
                                               shell_quote(dir / (name + ".exr")) + " --json " +
                                               shell_quote(dir / (name + ".json")));
        INFO(field << "\n" << run.err);
        REQUIRE(run.exit_code == 0);
        return nlohmann::json::parse(slurp(dir / (name + ".json")));
    };
    const auto old_magnitude = render(dir / "m.cylacc", "Urel_magnitude", "old");
    const auto new_magnitude = render(dir / "v.cylacc", "Urel:magnitude", "new");
    CHECK(new_magnitude["range"] == old_magnitude["range"]);
    for (const char* part : {"Urel:tangential", "Urel:radial", "Urel:axial", "Urel_cell:tangential"}) render(dir / "v.cylacc", part, "part");
}
