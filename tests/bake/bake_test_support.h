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

// The small part with, beside its point scalars, the kinds of field version 1.2 adds: a cell
// scalar "cellp", a cell vector "cellv" and a point vector "pointv", each with the part's frame
// count and values that differ per cell (vertex), component and frame.
inline float cell_scalar(std::size_t frame, std::size_t cell) { return float(cell) * 0.25f - 3.0f + float(frame); }
inline float cell_vector(std::size_t frame, std::size_t cell, std::size_t k) {
    return float(cell % 97) * (k == 0 ? 0.5f : k == 1 ? -0.125f : 0.0625f) + float(frame) * float(k + 1);
}
inline float point_vector(std::size_t frame, std::size_t vertex, std::size_t k) {
    return float(vertex % 31) * 0.25f * float(k + 1) - float(frame);
}
inline const HexMesh& small_part_with_cell_fields() {
    static const HexMesh mesh = [] {
        HexMesh m = small_part();
        const std::size_t frames = m.fields.front().frame_count;
        m.fields.push_back({"cellp", frames,
                            [](std::size_t f, std::span<float> out) {
                                for (std::size_t c = 0; c < out.size(); ++c) out[c] = cell_scalar(f, c);
                            },
                            FieldCentre::cell, 1});
        m.fields.push_back({"cellv", frames,
                            [](std::size_t f, std::span<float> out) {
                                for (std::size_t i = 0; i < out.size(); ++i) out[i] = cell_vector(f, i / 3, i % 3);
                            },
                            FieldCentre::cell, 3});
        m.fields.push_back({"pointv", frames,
                            [](std::size_t f, std::span<float> out) {
                                for (std::size_t i = 0; i < out.size(); ++i) out[i] = point_vector(f, i / 3, i % 3);
                            },
                            FieldCentre::vertex, 3});
        return m;
    }();
    return mesh;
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

// Bakes the small part (or `mesh`) with `config` once per name and returns the archive's path.
inline std::filesystem::path baked(const std::string& name, const BakeConfig& config = {},
                                   const HexMesh& mesh = small_part()) {
    const auto path = test_dir() / (name + ".cylacc");
    if (!std::filesystem::exists(path)) bake_archive(mesh, config, quiet_options(), path);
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
