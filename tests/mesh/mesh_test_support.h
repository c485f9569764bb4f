#pragma once
// Helpers shared by the mesh tests: fixture paths, a scratch directory, file text edits.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "format/common/error.h"

namespace cylacc::test {

inline std::filesystem::path fixture(const std::string& name) { return std::filesystem::path(CYLACC_TEST_DATA_DIR) / name; }

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void spit(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A fresh directory per test case, removed afterwards.
class ScratchDir {
public:
    explicit ScratchDir(const std::string& tag) {
        path_ = std::filesystem::temp_directory_path() /
                ("cylacc_mesh_" + tag + "_" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

// Replaces the first occurrence of `from`; fails the test if there is none.
inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

// Runs `f`, which must throw InputError whose message names `path` and contains `problem`.
template <class F>
void require_input_error(F&& f, const std::filesystem::path& path, const std::string& problem) {
    try {
        f();
        FAIL("no InputError for " << path.string() << " (expected: " << problem << ")");
    } catch (const InputError& e) {
        const std::string what = e.what();
        INFO("message: " << what);
        CHECK(what.find(path.string()) != std::string::npos);
        CHECK(what.find(problem) != std::string::npos);
    }
}

}  // namespace cylacc::test
