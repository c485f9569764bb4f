// cylacc as it is installed: `cmake --install` of this build into a fresh prefix, the installed
// tools run from another directory, and programs outside cylacc built against the installed CMake
// package (tests/install/data). Label "install" (ctest -LE install leaves them out).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <regex>

#include "format/common/version.h"
#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

namespace fs = std::filesystem;

// Runs a command that must succeed, showing both streams when it does not (CMake and the
// compiler report on stdout).
ToolRun run_ok(const std::string& executable, const std::string& arguments) {
    ToolRun run = run_tool(executable, arguments);
    INFO(executable << " " << arguments << "\n" << run.out << run.err);
    REQUIRE(run.exit_code == 0);
    return run;
}

// This build installed into a fresh prefix, with a separate empty directory to run from.
struct Installed {
    TempDir dir;
    fs::path prefix = dir / "prefix";
    fs::path work = dir / "work";
    Installed() {
        run_ok(CYLACC_CMAKE_COMMAND, "--install " + shell_quote(CYLACC_BUILD_DIR) + " --prefix " + shell_quote(prefix));
        fs::create_directories(work);
    }
    std::string tool(const std::string& name) const { return (prefix / "bin" / name).string(); }
};

// The current directory for one scope.
struct InDirectory {
    fs::path previous = fs::current_path();
    explicit InDirectory(const fs::path& dir) { fs::current_path(dir); }
    ~InDirectory() { fs::current_path(previous); }
    InDirectory(const InDirectory&) = delete;
    InDirectory& operator=(const InDirectory&) = delete;
};

// Configures and builds one of tests/install/data's projects against the installed package;
// returns what the configure step printed.
std::string build_against(const Installed& installed, const std::string& project, const fs::path& build) {
    const ToolRun configure = run_ok(
        CYLACC_CMAKE_COMMAND,
        "-S " + shell_quote(fs::path(CYLACC_TEST_DATA_DIR) / project) + " -B " + shell_quote(build) + " -G " +
            shell_quote(CYLACC_CMAKE_GENERATOR) + " -DCMAKE_MAKE_PROGRAM=" + shell_quote(CYLACC_MAKE_PROGRAM) +
            " -DCMAKE_CXX_COMPILER=" + shell_quote(CYLACC_CXX_COMPILER) + " -DCMAKE_PREFIX_PATH=" +
            shell_quote(installed.prefix) + " -DCMAKE_CXX_FLAGS=" + shell_quote(CYLACC_EXTERNAL_FLAGS) +
            " -DCMAKE_EXE_LINKER_FLAGS=" + shell_quote(CYLACC_EXTERNAL_FLAGS));
    // The package found is the one just installed, not another cylacc on this machine.
    const std::string cache = slurp(build / "CMakeCache.txt");
    CHECK(cache.find("cylacc_DIR:PATH=" + (installed.prefix / "lib/cmake/cylacc").string() + "\n") !=
          std::string::npos);
    run_ok(CYLACC_CMAKE_COMMAND, "--build " + shell_quote(build) + " -j 2");
    return configure.out;
}

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
    return text;
}

}  // namespace

TEST_CASE("the installed tools bake, validate and render from another directory") {
    const Installed installed;
    const InDirectory in_work(installed.work);
    run_ok(installed.tool("cylacc-bake"), "synthetic:rotor:0.01 -o rotor.cylacc");
    const ToolRun validate = run_ok(installed.tool("cylacc-validate"), "rotor.cylacc");
    CHECK(validate.out.find("(valid)") != std::string::npos);
    run_ok(installed.tool("cylacc-render"), "rotor.cylacc --device cpu --size 48x48 -o rotor.exr --png rotor.png");
    CHECK(fs::file_size("rotor.exr") > 0);
    CHECK(fs::file_size("rotor.png") > 0);
    for (const std::string name : {"cylacc-bake", "cylacc-validate", "cylacc-render"})
        CHECK(run_ok(installed.tool(name), "--version").out == name + " " + std::string(cylacc::version()) + "\n");
}

TEST_CASE("the installed tree holds the tools, the specification and schemas and no path into the source or build tree") {
    const Installed installed;
    for (const std::string file :
         {"bin/cylacc-bake", "bin/cylacc-validate", "bin/cylacc-render", "share/cylacc/ARCHIVE.md",
          "share/cylacc/cylacc.ksy", "share/cylacc/validate-report.schema.json", "share/cylacc/render-report.schema.json",
          "share/cylacc/sweep-report.schema.json", "share/cylacc/scene.schema.json",
          "lib/cmake/cylacc/cylaccConfig.cmake", "lib/cmake/cylacc/cylaccConfigVersion.cmake",
          "include/cylacc/format/archive/archive_reader.h"}) {
        INFO(file);
        CHECK(fs::is_regular_file(installed.prefix / file));
    }
    std::size_t files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(installed.prefix)) {
        if (!entry.is_regular_file()) continue;
        ++files;
        const std::string bytes = slurp(entry.path());
        INFO(entry.path());
        CHECK(bytes.find(CYLACC_SOURCE_DIR) == std::string::npos);
        CHECK(bytes.find(CYLACC_BUILD_DIR) == std::string::npos);
    }
    CHECK(files > 40);
}

TEST_CASE("the version string is the package's version, then the source revision when built from git") {
    const std::string version(cylacc::version());
    INFO(version);
    CHECK(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+(\+git\.[0-9a-f]{12}(\.dirty)?)?)")));
    const Installed installed;
    const std::string config_version = slurp(installed.prefix / "lib/cmake/cylacc/cylaccConfigVersion.cmake");
    std::smatch package;
    REQUIRE(std::regex_search(config_version, package, std::regex(R"re(set\(PACKAGE_VERSION "([^"]+)"\))re")));
    CHECK(version.substr(0, version.find('+')) == package[1].str());
}

TEST_CASE("a CMake project outside cylacc reads an archive through the installed package as cylacc-validate does") {
    const Installed installed;
    const InDirectory in_work(installed.work);
    run_ok(installed.tool("cylacc-bake"), "synthetic:rotor:0.01 -o rotor.cylacc");
    const ToolRun validate = run_ok(installed.tool("cylacc-validate"), "rotor.cylacc --json");
    const nlohmann::json report = nlohmann::json::parse(validate.out);
    REQUIRE(report["ok"] == true);
    const std::size_t sections = report["details"]["sections"].get<std::size_t>();
    CHECK(sections > 10);

    build_against(installed, "count_sections", installed.dir / "count_sections");
    const ToolRun count = run_ok((installed.dir / "count_sections/count_sections").string(), "rotor.cylacc");
    CHECK(count.out == std::to_string(sections) + "\n");
    std::ofstream("not-an-archive.cylacc") << validate.out;
    const ToolRun refused = run_tool((installed.dir / "count_sections/count_sections").string(), "not-an-archive.cylacc");
    CHECK(refused.exit_code == 1);
    CHECK(refused.err.find("not-an-archive.cylacc") != std::string::npos);
}

TEST_CASE("every installed header compiles on its own against cylacc::format, whose interface names no CGAL, Embree, OpenMesh or Vulkan") {
    const Installed installed;
    const std::string configure = build_against(installed, "each_header", installed.dir / "each_header");
    std::size_t source_headers = 0;
    for (const std::string layer : {"common", "geometry", "archive"})
        for (const auto& entry : fs::directory_iterator(fs::path(CYLACC_SOURCE_DIR) / "format" / layer))
            source_headers += entry.path().extension() == ".h";
    CHECK(configure.find("each_header: " + std::to_string(source_headers) + " headers") != std::string::npos);

    for (const auto& entry : fs::directory_iterator(installed.prefix / "lib/cmake/cylacc")) {
        const std::string text = lower(slurp(entry.path()));
        INFO(entry.path());
        for (const std::string heavy : {"cgal", "embree", "openmesh", "vulkan"}) CHECK(text.find(heavy) == std::string::npos);
    }
}
