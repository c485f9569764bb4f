#include <catch2/catch.hpp>

#include "format/common/command_line.h"
#include "format/common/version.h"
#include "preprocess/structures/structure_params.h"
#include "tests/cli/run_tool.h"

using namespace cylacc::test;

TEST_CASE("every tool answers --help, and --version with its name and cylacc's one version string") {
    for (const std::string exe : {CYLACC_BAKE_EXE, CYLACC_VALIDATE_EXE, CYLACC_RENDER_EXE}) {
        INFO(exe);
        const auto help = run_tool(exe, "--help");
        CHECK(help.exit_code == 0);
        CHECK(help.out.find("Usage: ") != std::string::npos);
        const auto version = run_tool(exe, "--version");
        CHECK(version.exit_code == 0);
        const std::string name = std::filesystem::path(exe).filename().string();
        CHECK(version.out == name + " " + std::string(cylacc::version()) + "\n");
    }
}

TEST_CASE("every tool exits 2 on a wrong command line") {
    for (const std::string exe : {CYLACC_BAKE_EXE, CYLACC_VALIDATE_EXE, CYLACC_RENDER_EXE}) {
        INFO(exe);
        CHECK(run_tool(exe, "").exit_code == 2);
        CHECK(run_tool(exe, "x --no-such-option").exit_code == 2);
    }
}

TEST_CASE("every tool checks --threads with the one message of the option table") {
    const std::string message = "--threads: must be in [0, 1024], got 2000";
    const auto bake = run_tool(CYLACC_BAKE_EXE, "synthetic:rotor:0.001 --dry-run --threads 2000");
    const auto validate = run_tool(CYLACC_VALIDATE_EXE, "/nonexistent/x.cylacc --threads 2000");
    const auto render = run_tool(CYLACC_RENDER_EXE, "/nonexistent/x.cylacc -o /nonexistent/x.exr --threads 2000");
    for (const auto* run : {&bake, &validate, &render}) {
        INFO(run->err);
        CHECK(run->exit_code == 1);
        CHECK(run->err.find(message) != std::string::npos);
    }
}

TEST_CASE("the help of cylacc-bake shows the structure parameters' defaults of StructureParams") {
    const cylacc::StructureParams defaults;
    const std::string help = run_tool(CYLACC_BAKE_EXE, "--help").out;
    const auto line_of = [&](const std::string& option) {
        const std::size_t at = help.find("  " + option + " ");
        REQUIRE(at != std::string::npos);
        return help.substr(at, help.find('\n', at) - at);
    };
    CHECK(line_of("--lambda1").find("[default: " + cylacc::option_value_text(defaults.lambda1) + "]") != std::string::npos);
    CHECK(line_of("--lambda2").find("[default: " + cylacc::option_value_text(defaults.lambda2) + "]") != std::string::npos);
    CHECK(line_of("--leaf-size").find("[default: " + std::to_string(defaults.bvh_leaf_size) + "]") != std::string::npos);
}
