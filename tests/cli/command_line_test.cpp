#include <catch2/catch.hpp>

#include "format/command_line.h"
#include "format/error.h"

using namespace cylacc;

namespace {
const ToolSpec kSpec{
    .name = "cylacc-test",
    .summary = "a tool for testing the parser",
    .usage = "INPUT [options]",
    .description = "",
    .options = {option::text("--structures", "LIST", "Which structures.").with_default("all"),
                option::flag("--dry-run", "Only look.")},
    .min_positionals = 1,
    .max_positionals = 1,
};
}  // namespace

TEST_CASE("options take values with a space or an equals sign") {
    const ParsedArgs a = parse_command_line(kSpec, {"mesh.vtu", "--structures", "cyl-bvh"});
    CHECK(a.value("--structures") == "cyl-bvh");
    const ParsedArgs b = parse_command_line(kSpec, {"--structures=cart-grid,cyl-grid", "mesh.vtu", "--dry-run"});
    CHECK(b.value("--structures") == "cart-grid,cyl-grid");
    CHECK(b.has("--dry-run"));
    CHECK_FALSE(a.has("--dry-run"));
    CHECK(b.positionals() == std::vector<std::string>{"mesh.vtu"});
}

TEST_CASE("an unknown option is a usage error that suggests the nearest one") {
    try {
        parse_command_line(kSpec, {"mesh.vtu", "--structure", "cyl-bvh"});
        FAIL("no error");
    } catch (const UsageError& e) {
        CHECK(std::string(e.what()) == "unknown option --structure (did you mean --structures?)");
    }
    try {
        parse_command_line(kSpec, {"mesh.vtu", "--completely-else"});
        FAIL("no error");
    } catch (const UsageError& e) {
        CHECK(std::string(e.what()) == "unknown option --completely-else");
    }
}

TEST_CASE("missing values, stray values and wrong positional counts are usage errors") {
    CHECK_THROWS_AS(parse_command_line(kSpec, {"mesh.vtu", "--structures"}), UsageError);
    CHECK_THROWS_AS(parse_command_line(kSpec, {"mesh.vtu", "--dry-run=yes"}), UsageError);
    CHECK_THROWS_AS(parse_command_line(kSpec, {}), UsageError);
    CHECK_THROWS_AS(parse_command_line(kSpec, {"a.vtu", "b.vtu"}), UsageError);
    // After "--" everything is positional, even text that looks like an option.
    const ParsedArgs a = parse_command_line(kSpec, {"--", "--dry-run"});
    CHECK(a.positionals() == std::vector<std::string>{"--dry-run"});
    CHECK_FALSE(a.has("--dry-run"));
}

TEST_CASE("typed accessors reject malformed numbers naming the option") {
    const ParsedArgs a = parse_command_line(kSpec, {"m.vtu", "--structures", "12x"});
    CHECK_THROWS_WITH(a.number("--structures", 0), "--structures expects a number, got '12x'");
    CHECK_THROWS_WITH(a.integer("--structures", 0), "--structures expects an integer, got '12x'");
    CHECK(a.number("--absent", 2.5) == 2.5);
}

TEST_CASE("help lists every option of the table with its default") {
    const std::string help = format_help(kSpec);
    CHECK(help.find("--structures LIST") != std::string::npos);
    CHECK(help.find("[default: all]") != std::string::npos);
    CHECK(help.find("--dry-run") != std::string::npos);
    CHECK(help.find("--help") != std::string::npos);
    CHECK(help.find("--version") != std::string::npos);
    CHECK(help.find("Usage: cylacc-test INPUT [options]") != std::string::npos);
}
