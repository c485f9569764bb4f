#pragma once
// Runs one of the built tools as a user would and captures what it said.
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

}  // namespace cylacc::test
