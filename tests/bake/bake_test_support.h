#pragma once
// Small baked archives for the bake and validate tests: a synthetic pump part of a few thousand
// cells with three frames, baked once per test run into a temporary directory.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <string>
#include <unistd.h>
#include <vector>

#include "preprocess/bake/archive_baker.h"
#include "preprocess/cli/mesh_input.h"

namespace cylacc::test {

inline const HexMesh& small_part(const std::string& text = "synthetic:inlet:0.002") {
    static std::map<std::string, HexMesh> cache;
    auto it = cache.find(text);
    if (it == cache.end()) {
        InputOptions options;
        options.synthetic_frames = 3;
        it = cache.emplace(text, load_input(parse_input_spec(text), options)).first;
    }
    return it->second;
}

inline std::filesystem::path test_dir() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("cylacc-bake-test-" + std::to_string(::getpid()));
        std::filesystem::remove_all(d);
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

inline BakeOptions quiet_options() {
    BakeOptions o;
    o.progress = false;
    o.input_text = "synthetic:inlet:0.002";
    return o;
}

// Bakes the small part with `config` once per name and returns the archive's path.
inline std::filesystem::path baked(const std::string& name, const BakeConfig& config = {}) {
    const auto path = test_dir() / (name + ".cylacc");
    if (!std::filesystem::exists(path)) bake_archive(small_part(), config, quiet_options(), path);
    return path;
}

inline std::vector<std::byte> read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> bytes(chars.size());
    std::memcpy(bytes.data(), chars.data(), chars.size());
    return bytes;
}

inline void write_bytes(const std::filesystem::path& path, std::span<const std::byte> bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                static_cast<std::streamsize>(bytes.size()));
}

// The bytes of two spans of trivially copyable elements are equal.
template <class A, class B>
bool same_bytes(std::span<const A> a, std::span<const B> b) {
    return a.size_bytes() == b.size_bytes() && (a.empty() || std::memcmp(a.data(), b.data(), a.size_bytes()) == 0);
}

}  // namespace cylacc::test
