#include <catch2/catch.hpp>

#include "format/common/command_line.h"
#include "format/common/error.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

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

// ---- Typed options.

namespace {
// No positional arguments: every argument of these tests is an option.
const ToolSpec kTyped{.name = "cylacc-typed", .summary = "typed options", .usage = "[options]", .description = "",
                      .options = {
                          option::text("--output", "FILE", "Where to write.").with_alias("-o"),
                          option::integer("--leaf-size", "N", "Cells per leaf.", 1, 64).with_default(1),
                          option::integer("--count", "N", "How many.", 0),
                          option::number("--lambda1", "X", "Density.", NumberSign::positive).with_default(1.0 / 16.0),
                          option::number("--offset", "X", "Any finite number.").with_default(-2.5),
                          option::choice("--device", "Where to run.", {"gpu", "cpu"}).with_default("gpu"),
                          option::choice_list("--structures", "LIST", "Which structures.", {"cart-grid", "cyl-grid", "cart-bvh", "cyl-bvh"})
                              .with_words({"all"})
                              .with_distinct_items()
                              .with_default("all"),
                          option::number_list("--steps", "LIST", "Sampling distances.", NumberSign::positive),
                          option::text("--mesh", "FILE", "A mesh; may be given again.").with_repeats(),
                          option::threads("Threads; 0 = all.", 0),
                          option::flag("--quiet", "Say nothing."),
                      }};

ParsedArgs parse(std::vector<std::string> args) { return parse_command_line(kTyped, args); }

// The message of the InputError that parsing `args` throws, or "" when it throws none.
std::string input_error(std::vector<std::string> args) {
    try {
        parse(std::move(args));
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("integer options parse within their range and name the range when outside it") {
    CHECK(parse({"--leaf-size", "64"}).integer("--leaf-size") == 64);
    CHECK(parse({"--leaf-size=7"}).integer<unsigned>("--leaf-size") == 7u);
    CHECK(input_error({"--leaf-size", "0"}) == "--leaf-size: must be in [1, 64], got 0");
    CHECK(input_error({"--leaf-size", "65"}) == "--leaf-size: must be in [1, 64], got 65");
    CHECK(input_error({"--count", "-1"}) == "--count: must be >= 0, got -1");
    CHECK(input_error({"--count", "99999999999999999999"}) == "--count: the integer 99999999999999999999 is out of range");
    CHECK_THROWS_WITH(parse({"--leaf-size", "4x"}), "--leaf-size expects an integer, got '4x'");
    CHECK_THROWS_AS(parse({"--leaf-size", "4x"}), UsageError);
    // The one --threads of every tool: [0, kMaxThreads].
    CHECK(parse({"--threads", "1024"}).integer("--threads") == kMaxThreads);
    CHECK(input_error({"--threads", "1025"}) == "--threads: must be in [0, 1024], got 1025");
}

TEST_CASE("number options check their sign and finiteness") {
    CHECK(parse({"--lambda1", "0.25"}).number("--lambda1") == 0.25);
    CHECK(parse({"--offset", "-3"}).number("--offset") == -3.0);
    CHECK(input_error({"--lambda1", "0"}) == "--lambda1: must be a positive number, got 0");
    CHECK(input_error({"--lambda1", "-1"}) == "--lambda1: must be a positive number, got -1");
    CHECK(input_error({"--lambda1", "nan"}) == "--lambda1: must be a positive number, got nan");
    CHECK(input_error({"--offset", "inf"}) == "--offset: must be a finite number, got inf");
    CHECK_THROWS_WITH(parse({"--lambda1", "dense"}), "--lambda1 expects a number, got 'dense'");
}

TEST_CASE("a choice lists its choices in the error and suggests the nearest") {
    CHECK(parse({"--device", "cpu"}).text("--device") == "cpu");
    CHECK(input_error({"--device", "gpx"}) == "--device: expected gpu or cpu, got 'gpx' (did you mean gpu?)");
    CHECK(input_error({"--device", "fpga"}) == "--device: expected gpu or cpu, got 'fpga'");
    const std::string help = format_help(kTyped);
    CHECK(help.find("--device gpu|cpu") != std::string::npos);
}

TEST_CASE("lists check every item, their words and repeats") {
    CHECK(parse({"--structures", "cyl-bvh,cart-grid"}).list("--structures") == std::vector<std::string>{"cyl-bvh", "cart-grid"});
    CHECK(parse({"--structures", "all"}).list("--structures") == std::vector<std::string>{"all"});
    CHECK(parse({"--steps", "0.5,2"}).numbers("--steps") == std::vector<double>{0.5, 2.0});
    CHECK(input_error({"--structures", "cyl-bvh,cyl-bhv"}) ==
          "--structures: expected a comma-separated list of cart-grid, cyl-grid, cart-bvh, cyl-bvh, or all, "
          "got 'cyl-bhv' (did you mean cyl-bvh?)");
    CHECK(input_error({"--structures", "cyl-bvh,,cart-bvh"}) ==
          "--structures: expected a comma-separated list without empty items, got 'cyl-bvh,,cart-bvh'");
    CHECK(input_error({"--structures", "cyl-bvh,cyl-bvh"}) == "--structures: 'cyl-bvh' is listed twice");
    CHECK(input_error({"--structures", "all,cyl-bvh"}).find("got 'all'") != std::string::npos);
    CHECK(input_error({"--steps", "0.5,0"}) == "--steps: expected a comma-separated list of positive numbers, got '0'");
    CHECK(input_error({"--steps", "0.5,fine"}) == "--steps: expected a comma-separated list of positive numbers, got 'fine'");
    // Without with_distinct_items an item may come twice.
    CHECK(parse({"--steps", "1,1"}).numbers("--steps").size() == 2);
}

TEST_CASE("an alias is the same option, in parsing, accessors and help") {
    const ParsedArgs a = parse({"-o", "a.exr"});
    const ParsedArgs b = parse({"--output=b.exr"});
    CHECK(a.has("--output"));
    CHECK(a.text("--output") == "a.exr");
    CHECK(b.has("-o"));
    CHECK(b.text("-o") == "b.exr");
    CHECK(parse({"-o", "a.exr", "--output", "c.exr"}).text("-o") == "c.exr");  // the last one given counts
    CHECK(format_help(kTyped).find("  -o, --output FILE") != std::string::npos);
    CHECK_THROWS_WITH(parse({"--outptu", "x"}), "unknown option --outptu (did you mean --output?)");
}

TEST_CASE("the default help shows is the default the accessors return") {
    const ParsedArgs none = parse({});
    const std::string help = format_help(kTyped);
    const auto help_line = [&](const std::string& option) {
        const std::size_t at = help.find("  " + option + " ");
        REQUIRE(at != std::string::npos);
        return help.substr(at, help.find('\n', at) - at);
    };
    CHECK_FALSE(none.has("--leaf-size"));
    CHECK(none.integer("--leaf-size") == 1);
    CHECK(help_line("--leaf-size").find("[default: 1]") != std::string::npos);
    CHECK(none.number("--lambda1") == 1.0 / 16.0);
    CHECK(help_line("--lambda1").find("[default: " + option_value_text(none.number("--lambda1")) + "]") != std::string::npos);
    CHECK(help_line("--lambda1").find("[default: 0.0625]") != std::string::npos);
    CHECK(help_line("--offset").find("[default: -2.5]") != std::string::npos);
    CHECK(none.text("--device") == "gpu");
    CHECK(help_line("--device").find("[default: gpu]") != std::string::npos);
    CHECK(none.list("--structures") == std::vector<std::string>{"all"});
    CHECK(help_line("--threads").find("[default: 0]") != std::string::npos);
    CHECK(help_line("--threads").find("An integer in [0, 1024].") != std::string::npos);
    // Shortest text that reads back to the same double.
    CHECK(option_value_text(0.1) == "0.1");
    CHECK(option_value_text(4.0) == "4");
    CHECK(std::stod(option_value_text(1.0 / 3.0)) == 1.0 / 3.0);
}

TEST_CASE("a repeatable option keeps every value, in order") {
    CHECK(parse({"--mesh", "a.vtu", "--mesh=b.vtu"}).all("--mesh") == std::vector<std::string>{"a.vtu", "b.vtu"});
    CHECK(parse({}).all("--mesh").empty());
    CHECK(parse({"--count", "1", "--count", "2"}).integer("--count") == 2);
}

TEST_CASE("asking for what the table does not give is a programming error") {
    const ParsedArgs none = parse({});
    CHECK_THROWS_AS(none.integer("--count"), std::logic_error);     // no value, no default
    CHECK_THROWS_AS(none.has("--no-such"), std::logic_error);        // not in the table
    CHECK_THROWS_AS(none.number("--leaf-size"), std::logic_error);   // not a number option
    CHECK_THROWS_AS(parse({"--count", "300"}).integer<std::uint8_t>("--count"), std::logic_error);
    ToolSpec bad = kTyped;
    bad.options.push_back(option::integer("--level", "N", "A level.", 1, 3).with_default(4));
    CHECK_THROWS_AS(parse_command_line(bad, {}), std::logic_error);
}

TEST_CASE("enumerations map names to values and back") {
    enum class Device { gpu, cpu };
    constexpr Device kDevices[] = {Device::gpu, Device::cpu};
    const auto name = [](Device d) { return d == Device::cpu ? "cpu" : "gpu"; };
    CHECK(choice_names(kDevices, name) == std::vector<std::string_view>{"gpu", "cpu"});
    CHECK(named_value("cpu", kDevices, name) == Device::cpu);
    CHECK_THROWS_AS(named_value("fpga", kDevices, name), std::logic_error);
}
