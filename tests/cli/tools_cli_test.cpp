#include <catch2/catch.hpp>

#include "tests/cli/run_tool.h"

using namespace cylacc::test;

TEST_CASE("every tool answers --help and --version with exit 0") {
    for (const std::string exe : {CYLACC_BAKE_EXE, CYLACC_VALIDATE_EXE, CYLACC_RENDER_EXE}) {
        INFO(exe);
        const auto help = run_tool(exe, "--help");
        CHECK(help.exit_code == 0);
        CHECK(help.out.find("Usage: ") != std::string::npos);
        const auto version = run_tool(exe, "--version");
        CHECK(version.exit_code == 0);
        CHECK_FALSE(version.out.empty());
    }
}

TEST_CASE("every tool exits 2 on a wrong command line") {
    for (const std::string exe : {CYLACC_BAKE_EXE, CYLACC_VALIDATE_EXE, CYLACC_RENDER_EXE}) {
        INFO(exe);
        CHECK(run_tool(exe, "").exit_code == 2);
        CHECK(run_tool(exe, "x --no-such-option").exit_code == 2);
    }
}
