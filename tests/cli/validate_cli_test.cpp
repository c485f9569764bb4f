// cylacc-validate as a user runs it: exit codes, JSON reports that conform to their schema
// (checked with the project's Python jsonschema), and the exact and oracle passes on small parts.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <numbers>
#include <utility>

#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

std::filesystem::path bake_small(const TempDir& dir, const std::string& part) {
    const auto out = dir / (part + ".cylacc");
    const auto run = run_tool(kBake, "synthetic:" + part + ":0.002 -o " + shell_quote(out) + " --frames 0 --quiet");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    return out;
}

// Exit status of jsonschema validating `report` against the validate report schema.
int schema_check(const TempDir& dir, const std::string& report) {
    std::ofstream(dir / "report.json") << report;
    return cylacc::test::schema_check("validate-report.schema.json", dir / "report.json").exit_code;
}
}  // namespace

TEST_CASE("cylacc-validate exits 0 on a valid archive, 1 on a damaged or missing one, 2 on usage errors") {
    TempDir dir;
    const auto good = bake_small(dir, "inlet");
    const auto ok = run_tool(kValidate, shell_quote(good));
    CHECK(ok.exit_code == 0);
    CHECK(ok.out.find("(valid)") != std::string::npos);
    std::string bytes = slurp(good);
    bytes[4096 + 100] = static_cast<char>(bytes[4096 + 100] ^ 0x40);  // inside the first section
    std::ofstream(dir / "bad.cylacc", std::ios::binary) << bytes;
    const auto bad = run_tool(kValidate, shell_quote(dir / "bad.cylacc"));
    CHECK(bad.exit_code == 1);
    CHECK(bad.out.find("error S003") != std::string::npos);
    CHECK(run_tool(kValidate, "/nonexistent/x.cylacc").exit_code == 1);
    CHECK(run_tool(kValidate, "").exit_code == 2);
    CHECK(run_tool(kValidate, shell_quote(good) + " --oracel 10").exit_code == 2);
    CHECK(run_tool(kValidate, shell_quote(good) + " --structure cyl-tree").exit_code == 1);
}

TEST_CASE("cylacc-validate --json conforms to the report schema, valid or not") {
    TempDir dir;
    const auto good = bake_small(dir, "rotor");
    const auto run = run_tool(kValidate, shell_quote(good) + " --json --exact --oracle 500");
    REQUIRE(run.exit_code == 0);
    CHECK(schema_check(dir, run.out) == 0);
    const auto j = nlohmann::json::parse(run.out);
    CHECK(j["ok"] == true);
    CHECK(j["passes"] == nlohmann::json::array({"container", "sections", "content", "exact", "oracle"}));
    std::string bytes = slurp(good);
    bytes[4096 + 100] = static_cast<char>(bytes[4096 + 100] ^ 0x40);
    std::ofstream(dir / "bad.cylacc", std::ios::binary) << bytes;
    const auto bad = run_tool(kValidate, shell_quote(dir / "bad.cylacc") + " --json");
    CHECK(bad.exit_code == 1);
    CHECK(schema_check(dir, bad.out) == 0);
    CHECK(nlohmann::json::parse(bad.out)["ok"] == false);
    // The schema is not a rubber stamp: a report with a malformed code fails it.
    auto broken = j;
    broken["findings"].push_back({{"code", "K1"}, {"severity", "error"}, {"pass", "content"}, {"section", nullptr}, {"message", "m"}});
    CHECK(schema_check(dir, broken.dump()) != 0);
}

TEST_CASE("cylacc-validate --exact --oracle 2000 passes on the small synthetic parts") {
    TempDir dir;
    for (const char* part : {"inlet", "rotor", "diffuser"}) {
        const auto archive = bake_small(dir, part);
        const auto run = run_tool(kValidate, shell_quote(archive) + " --exact --oracle 2000 --json");
        INFO(part << ": " << run.out << run.err);
        CHECK(run.exit_code == 0);
        const auto j = nlohmann::json::parse(run.out);
        CHECK(j["details"]["exact"]["violations"] == 0);
        for (const auto& s : j["details"]["oracle"]["structures"]) {
            CHECK(s["cell_mismatches"] == 0);
            CHECK(s["surface_mismatches"] == 0);
        }
        // The four structures, and coherent location over each (the bake stores cell_neighbours).
        CHECK(j["details"]["oracle"]["structures"].size() == 8);
    }
}

TEST_CASE("a synthetic passage bakes with its declared periodicity and passes cylacc-validate --exact") {
    TempDir dir;
    for (const auto& [part, pitch] : {std::pair{"rotor-passage", 2 * std::numbers::pi / 7},
                                      std::pair{"diffuser-passage", 2 * std::numbers::pi / 12}}) {
        INFO(part);
        const auto archive = dir / (std::string(part) + ".cylacc");
        const auto bake = run_tool_ok(kBake, std::string("synthetic:") + part + ":0.01 -o " + shell_quote(archive) + " --json");
        const auto b = nlohmann::json::parse(bake.out);
        REQUIRE(b["periodicity"].size() == 1);
        const auto& p = b["periodicity"][0];
        CHECK(p["zone"] == part);
        CHECK(p["donor"] == part);
        CHECK(p["connection"] == "passage");
        CHECK(p["rotation_angle"][2].get<double>() == Approx(pitch).epsilon(1e-15));
        const auto run = run_tool(kValidate, shell_quote(archive) + " --exact --json");
        INFO(run.out << run.err);
        CHECK(run.exit_code == 0);
        const auto j = nlohmann::json::parse(run.out);
        CHECK(j["ok"] == true);
        CHECK(j["details"]["exact"]["violations"] == 0);
        CHECK(j["details"]["exact"]["cells_checked"] == j["details"]["exact"]["cells"]);
    }
}

TEST_CASE("cylacc-bake and cylacc-validate --exact --oracle on a real OpenFOAM mesh") {
    // The solved SRFSimpleFoam mixer as OpenFOAM's foamToVTK wrote it (tests/mesh/data).
    TempDir dir;
    const auto mesh = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/mesh/data/openfoam_mixer.vtu";
    const auto archive = dir / "mixer.cylacc";
    const auto bake = run_tool(kBake, shell_quote(mesh) + " -o " + shell_quote(archive) + " --quiet");
    INFO(bake.err);
    REQUIRE(bake.exit_code == 0);
    const auto run = run_tool(kValidate, shell_quote(archive) + " --exact --oracle 5000 --json");
    INFO(run.out << run.err);
    CHECK(run.exit_code == 0);
    const auto j = nlohmann::json::parse(run.out);
    CHECK(j["ok"] == true);
    CHECK(j["details"]["exact"]["violations"] == 0);
    CHECK(j["details"]["oracle"]["structures"].size() == 8);
    for (const auto& s : j["details"]["oracle"]["structures"]) {
        CHECK(s["cell_mismatches"] == 0);
        CHECK(s["surface_mismatches"] == 0);
    }
}
