// Pins format/gpu_shared.h and the structs built on it: the C++ layout against the row maps
// written in the headers, and the GLSL layout (as glslang laid it out in the embedded SPIR-V)
// against the C++ one. When a layout changes on purpose, the failure prints the new values.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "format/gpu_shared.h"
#include "shaders/section_gather.h"
#include "shaders/section_gather.spv.h"

using namespace cylacc;

namespace {

struct Layout {
    std::size_t size;
    std::vector<std::size_t> offsets;
    friend bool operator==(const Layout&, const Layout&) = default;
};

std::string print(const std::string& name, const Layout& l) {
    std::ostringstream s;
    s << name << ": size " << l.size << ", member offsets";
    for (std::size_t o : l.offsets) {
        s << " " << o;
    }
    return s.str();
}

// The SPIR-V facts the layout check needs: struct members, their Offset decorations, and the
// pointer type of the push-constant variable.
struct SpirvLayouts {
    std::map<std::uint32_t, std::vector<std::uint32_t>> struct_members;  // struct id -> member type ids
    std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> offsets;  // struct id -> member -> offset
    std::map<std::uint32_t, std::uint32_t> pointee;                      // pointer type id -> type id
    std::uint32_t push_constant_type = 0;                                // pointer type of the variable
};

SpirvLayouts parse(std::span<const std::uint32_t> words) {
    constexpr std::uint32_t kOpTypeStruct = 30, kOpTypePointer = 32, kOpVariable = 59, kOpMemberDecorate = 72;
    constexpr std::uint32_t kDecorationOffset = 35, kStorageClassPushConstant = 9;
    REQUIRE(words.size() > 5);
    REQUIRE(words[0] == 0x07230203u);
    SpirvLayouts s;
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
        REQUIRE(count > 0);
        REQUIRE(i + count <= words.size());
        const std::uint32_t* w = &words[i];
        if (op == kOpTypeStruct) {
            s.struct_members[w[1]] = std::vector<std::uint32_t>(w + 2, w + count);
        } else if (op == kOpTypePointer) {
            s.pointee[w[1]] = w[3];
        } else if (op == kOpVariable && w[3] == kStorageClassPushConstant) {
            s.push_constant_type = w[1];
        } else if (op == kOpMemberDecorate && w[3] == kDecorationOffset) {
            s.offsets[w[1]][w[2]] = w[4];
        }
        i += count;
    }
    return s;
}

std::vector<std::size_t> member_offsets(const SpirvLayouts& s, std::uint32_t struct_id) {
    std::vector<std::size_t> out;
    for (std::size_t m = 0; m < s.struct_members.at(struct_id).size(); ++m) {
        out.push_back(s.offsets.at(struct_id).at(static_cast<std::uint32_t>(m)));
    }
    return out;
}

}  // namespace

TEST_CASE("gpu layout: C++ sizes and offsets match the row maps in the headers") {
    using gpu::SectionBinding;
    using gpu::SectionGatherParams;
    // Expected values are the row maps written at the top of each struct's header.
    const Layout binding{sizeof(SectionBinding), {offsetof(SectionBinding, address), offsetof(SectionBinding, element)}};
    const Layout gather{sizeof(SectionGatherParams),
                        {offsetof(SectionGatherParams, image), offsetof(SectionGatherParams, source),
                         offsetof(SectionGatherParams, results)}};
    INFO(print("SectionBinding", binding));
    INFO(print("SectionGatherParams", gather));
    CHECK(binding == Layout{32, {0, 16}});
    CHECK(gather == Layout{64, {0, 16, 48}});
    CHECK(alignof(SectionBinding) == 16);
    CHECK(gpu::kSectionUnsplit == 32);
}

TEST_CASE("gpu layout: GLSL offsets of section_gather's push constants equal the C++ offsets") {
    using gpu::SectionBinding;
    using gpu::SectionGatherParams;
    const SpirvLayouts s = parse(shaders::section_gather());
    REQUIRE(s.push_constant_type != 0);
    // Push block -> member 0 is SectionGatherParams -> member 1 is SectionBinding.
    const std::uint32_t block = s.pointee.at(s.push_constant_type);
    const std::uint32_t params = s.struct_members.at(block).at(0);
    const std::uint32_t binding = s.struct_members.at(params).at(1);

    const std::vector<std::size_t> glsl_params = member_offsets(s, params);
    const std::vector<std::size_t> glsl_binding = member_offsets(s, binding);
    const std::vector<std::size_t> cpp_params{offsetof(SectionGatherParams, image), offsetof(SectionGatherParams, source),
                                              offsetof(SectionGatherParams, results)};
    const std::vector<std::size_t> cpp_binding{offsetof(SectionBinding, address), offsetof(SectionBinding, element)};
    INFO(print("GLSL SectionGatherParams", {0, glsl_params}));
    INFO(print("GLSL SectionBinding", {0, glsl_binding}));
    CHECK(glsl_params == cpp_params);
    CHECK(glsl_binding == cpp_binding);
    CHECK(s.offsets.at(block).at(0) == 0);
}
