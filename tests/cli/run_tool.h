#pragma once
// Runs one of the built tools as a user would and captures what it said; the tools' paths, the
// project's virtualenv and the JSON Schema check the cli suites share.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace cylacc::test {

struct ToolRun {
    int exit_code = -1;
    std::string out;
    std::string err;
};

inline std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A path as one shell word. (Built by appending: GCC 12 warns falsely, -Wrestrict, on
// "'" + std::string&&.)
inline std::string shell_quote(const std::filesystem::path& path) {
    std::string word(1, '\'');
    word += path.string();
    word += '\'';
    return word;
}

// `arguments` is appended to the executable as shell words (quote as needed).
inline ToolRun run_tool(const std::string& executable, const std::string& arguments) {
    static int counter = 0;
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cylacc-cli-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(dir);
    const std::string command = "'" + executable + "' " + arguments + " >'" + (dir / "out").string() + "' 2>'" +
                                (dir / "err").string() + "' </dev/null";
    const int status = std::system(command.c_str());
    ToolRun run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    run.out = slurp(dir / "out");
    run.err = slurp(dir / "err");
    std::filesystem::remove_all(dir);
    return run;
}

// A fresh empty directory for a test's files, removed when the object goes.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        static int counter = 0;
        path = std::filesystem::temp_directory_path() /
               ("cylacc-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
    std::filesystem::path operator/(const std::string& name) const { return path / name; }
};

// The built tools (tests/CMakeLists.txt gives the cli suite their paths).
inline const std::string kBake = CYLACC_BAKE_EXE;
inline const std::string kValidate = CYLACC_VALIDATE_EXE;
inline const std::string kRender = CYLACC_RENDER_EXE;
// The project's virtualenv (scripts/setup.sh), whose jsonschema checks the reports.
inline const std::filesystem::path kVenvPython = std::filesystem::path(CYLACC_SOURCE_DIR) / ".venv/bin/python";

// Runs a tool that must succeed; its stderr is shown when it does not.
inline ToolRun run_tool_ok(const std::string& executable, const std::string& arguments) {
    ToolRun run = run_tool(executable, arguments);
    INFO(executable << " " << arguments << "\n" << run.err);
    REQUIRE(run.exit_code == 0);
    return run;
}

// jsonschema (Draft 2020-12) validating the JSON file `report` against schemas/`schema`. Without
// the virtualenv the check cannot run, and that is a failure, not a skip.
inline ToolRun schema_check(const std::string& schema, const std::filesystem::path& report) {
    REQUIRE(std::filesystem::exists(kVenvPython));
    const std::string script = "import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                               "jsonschema.Draft202012Validator.check_schema(s); "
                               "jsonschema.validate(json.load(open(sys.argv[2])), s, cls=jsonschema.Draft202012Validator)";
    const auto schema_path = std::filesystem::path(CYLACC_SOURCE_DIR) / "schemas" / schema;
    return run_tool(kVenvPython.string(), "-c " + shell_quote(script) + " " + shell_quote(schema_path) + " " + shell_quote(report));
}

}  // namespace cylacc::test
