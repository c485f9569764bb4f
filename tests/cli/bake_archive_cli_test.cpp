// cylacc-bake writing archives, as a user runs it: what it writes, that it never damages an
// existing archive, that an interrupted bake leaves nothing behind, scene files and reports.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>
#include <fcntl.h>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

std::size_t files_in(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
    return n;
}
}  // namespace

TEST_CASE("cylacc-bake -o writes an archive that cylacc-validate accepts, and says what it wrote") {
    TempDir dir;
    const auto out = dir / "inlet.cylacc";
    const auto run = run_tool(kBake, "synthetic:inlet:0.002 -o " + shell_quote(out) + " --frames 0,1 --stats");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("cyl-bvh: ") != std::string::npos);
    CHECK(run.out.find("B per cell") != std::string::npos);
    CHECK(run.out.find("total ") != std::string::npos);
    CHECK(run.out.find("bytes per cell") != std::string::npos);  // the --stats table
    CHECK(run_tool(kValidate, shell_quote(out)).exit_code == 0);
    CHECK(files_in(dir.path) == 1);
    const auto quiet = run_tool(kBake, "synthetic:inlet:0.002 -o " + shell_quote(out) + " --frames 0 --quiet");
    CHECK(quiet.exit_code == 0);
    CHECK(quiet.out.empty());
}

TEST_CASE("cylacc-bake over an existing archive with bad input leaves the archive intact") {
    TempDir dir;
    const auto out = dir / "keep.cylacc";
    REQUIRE(run_tool(kBake, "synthetic:inlet:0.002 -o " + shell_quote(out) + " --frames 0 --quiet").exit_code == 0);
    const std::string before = slurp(out);
    const auto field = run_tool(kBake, "synthetic:inlet:0.002 -o " + shell_quote(out) + " --fields pressure,temperature");
    CHECK(field.exit_code == 1);
    CHECK(field.err.find("'temperature'") != std::string::npos);
    CHECK(field.err.find("pressure (frames 0-79), velocity (frames 0-79)") != std::string::npos);
    const auto frame = run_tool(kBake, "synthetic:inlet:0.002 -o " + shell_quote(out) + " --frames 80");
    CHECK(frame.exit_code == 1);
    CHECK(frame.err.find("no frame 80") != std::string::npos);
    std::ofstream(dir / "nan.vtk") << "# vtk DataFile Version 4.2\ncube\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n"
                                      "nan 0 0  1 0 0  1 1 0  0 1 0  0 0 1  1 0 1  1 1 1  0 1 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\n"
                                      "CELL_TYPES 1\n12\n";
    const auto nan = run_tool(kBake, shell_quote(dir / "nan.vtk") + " -o " + shell_quote(out));
    CHECK(nan.exit_code == 1);
    CHECK(slurp(out) == before);
    CHECK(files_in(dir.path) == 2);  // the archive and nan.vtk: no temporary left
}

TEST_CASE("cylacc-bake interrupted by SIGINT leaves no partial file and exits 130") {
    TempDir dir;
    const auto out = dir / "interrupted.cylacc";
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        const int devnull = ::open("/dev/null", O_WRONLY);
        dup2(devnull, 1);
        dup2(devnull, 2);
        execl(kBake.c_str(), kBake.c_str(), "synthetic:rotor:0.02", "-o", out.c_str(), "--quiet", static_cast<char*>(nullptr));
        _exit(127);
    }
    // Signal while the temporary is being written if we catch it, else after a short while.
    bool saw_temporary = false;
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
        for (const auto& e : std::filesystem::directory_iterator(dir.path))
            saw_temporary = saw_temporary || e.path().filename().string().find(".tmp-") != std::string::npos;
        if (saw_temporary || waitpid(pid, nullptr, WNOHANG) != 0) break;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!saw_temporary) WARN("the bake had not started writing when it was interrupted");
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(files_in(dir.path) == 0);
}

TEST_CASE("cylacc-bake takes INPUT and options from a scene file, the command line overriding it") {
    TempDir dir;
    const auto scene = dir / "scene.json";
    std::ofstream(scene) << R"({"input": "synthetic:inlet:0.002", "structures": ["cart-grid", "cyl-bvh"],
                               "fields": ["velocity"], "frames": [1], "lambda1": 0.125})";
    const auto out = dir / "scene.cylacc";
    const auto run = run_tool(kBake, "--scene " + shell_quote(scene) + " -o " + shell_quote(out) + " --structures cyl-bvh --json");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const auto j = nlohmann::json::parse(run.out);
    std::set<std::string> kinds;
    for (const auto& s : j["sections"]) kinds.insert(s["kind"].get<std::string>());
    CHECK(kinds.count("cyl_bvh_nodes") == 1);
    CHECK(kinds.count("cart_grid_refs") == 0);
    std::size_t frames = 0;
    for (const auto& s : j["sections"])
        if (s["kind"] == "field_values") {
            ++frames;
            CHECK(s["name"] == "field_values velocity frame 1");
        }
    CHECK(frames == 1);
    CHECK(j["file_bytes"] == std::filesystem::file_size(out));
}

TEST_CASE("cylacc-bake --boundary stores the surface and --export-boundary writes a PLY") {
    TempDir dir;
    const auto out = dir / "b.cylacc";
    const auto ply = dir / "b.ply";
    const auto run = run_tool(kBake, "synthetic:inlet:0.002 -o " + shell_quote(out) + " --frames 0 --structures cart-bvh --boundary"
                                     " --export-boundary " + shell_quote(ply) + " --json");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(nlohmann::json::parse(run.out)["sections"].dump().find("boundary_surface") != std::string::npos);
    REQUIRE(std::filesystem::exists(ply));
    CHECK(slurp(ply).rfind("ply", 0) == 0);
}
