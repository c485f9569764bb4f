// The dependency graph as the compiler enforces it (CMakeLists.txt, cylacc_library): every library
// publishes only its own folder's include root, so a header of a library outside a target's
// dependencies is not found there. Each case compiles a one-line source with the include flags a
// library's own sources get and checks that the compiler accepts the headers the library may use
// and refuses, with "No such file", the ones it may not.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct CompileResult {
    bool ok = false;
    std::string diagnostics;
};

// `#include "<header>"` compiled (syntax only) with the include flags of `library`.
CompileResult compile_include(const std::string& library, const std::string& header) {
    const std::filesystem::path dir = std::filesystem::path(CYLACC_LAYERING_DIR);
    const std::filesystem::path flags = dir / (library + ".flags");
    REQUIRE(std::filesystem::exists(flags));
    std::string stem = library + "_" + header;
    for (char& c : stem)
        if (c == '/' || c == '.') c = '_';
    const std::filesystem::path source = dir / (stem + ".cpp");
    const std::filesystem::path log = dir / (stem + ".log");
    std::ofstream(source) << "#include \"" << header << "\"\n";
    const std::string command = std::string("\"") + CYLACC_CXX_COMPILER + "\" -std=c++20 -fsyntax-only @\"" +
                                flags.string() + "\" \"" + source.string() + "\" > \"" + log.string() + "\" 2>&1";
    CompileResult r;
    r.ok = std::system(command.c_str()) == 0;
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    r.diagnostics = text.str();
    return r;
}

void check_allowed(const std::string& library, const std::string& header) {
    const CompileResult r = compile_include(library, header);
    INFO(library << " including " << header << ":\n" << r.diagnostics);
    CHECK(r.ok);
}

void check_refused(const std::string& library, const std::string& header) {
    const CompileResult r = compile_include(library, header);
    INFO(library << " including " << header << ":\n" << r.diagnostics);
    CHECK_FALSE(r.ok);
    CHECK(r.diagnostics.find("No such file") != std::string::npos);
}

}  // namespace

TEST_CASE("format's common layer sees only itself") {
    check_allowed("cylacc_common", "format/common/error.h");
    check_refused("cylacc_common", "format/geometry/vec3.h");
    check_refused("cylacc_common", "format/archive/archive_layout.h");
}

TEST_CASE("format's geometry layer sees common but not the archive") {
    check_allowed("cylacc_geometry", "format/geometry/locate.h");
    check_allowed("cylacc_geometry", "format/common/parallel.h");
    check_refused("cylacc_geometry", "format/archive/scene_archive.h");
}

TEST_CASE("format reaches neither tests, shaders, preprocess nor runtime") {
    check_allowed("cylacc_archive", "format/archive/scene_archive.h");
    check_refused("cylacc_archive", "tests/format/archive_samples.h");
    check_refused("cylacc_archive", "shaders/section_gather.h");
    check_refused("cylacc_archive", "preprocess/mesh/hex_mesh.h");
    check_refused("cylacc_archive", "runtime/image/image.h");
}

TEST_CASE("runtime reaches format but never preprocess") {
    check_allowed("cylacc_render", "format/archive/scene_archive.h");
    check_allowed("cylacc_render", "runtime/vulkan/vulkan_context.h");
    check_refused("cylacc_render", "preprocess/mesh/hex_mesh.h");
    check_refused("cylacc_render", "preprocess/oracles/cell_oracle.h");
    check_refused("cylacc_render", "preprocess/exact/exact_bounds_check.h");
}

TEST_CASE("runtime's Vulkan layer does not reach the renderers") {
    check_allowed("cylacc_vulkan", "runtime/vulkan/device_buffer.h");
    check_refused("cylacc_vulkan", "runtime/render/gpu_renderer.h");
    check_refused("cylacc_vulkan", "runtime/image/image.h");
}

TEST_CASE("preprocess libraries see only the folders below them") {
    check_allowed("cylacc_structures", "preprocess/bounds/cell_bounds_builder.h");
    check_refused("cylacc_bounds", "preprocess/structures/two_level_grid.h");
    check_refused("cylacc_mesh", "preprocess/bounds/cell_bounds_builder.h");
    check_refused("cylacc_structures", "preprocess/oracles/cell_oracle.h");
}
