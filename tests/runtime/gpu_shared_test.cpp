// Pins format/geometry/gpu_shared.h and the structs built on it: the C++ layout against the row maps
// written in the headers, and the GLSL layout (as glslang laid it out in the embedded SPIR-V)
// against the C++ one, for every struct the shaders read. When a layout changes on purpose, the
// failure prints the new values.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "format/geometry/bvh_layout.h"
#include "format/geometry/gpu_mesh.h"
#include "format/geometry/gpu_shared.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/hex.h"
#include "format/geometry/render_params.h"
#include "format/geometry/vec3.h"
#include "shaders/raycast_reflection.spv.h"
#include "shaders/section_gather.h"
#include "shaders/section_gather.spv.h"
#include "shaders/section_gather_reflection.spv.h"
#include "tests/runtime/spirv_reflection.h"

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

namespace {

// What the C++ side says a struct's layout is, in the terms SPIR-V reflection gives.
struct CppStruct {
    std::string name;
    std::size_t size;
    std::vector<test::SpirvMember> members;
};

template <class Member>
test::SpirvMember member(const char* name, std::size_t offset) {
    if constexpr (std::is_array_v<Member>) return {name, offset, sizeof(std::remove_extent_t<Member>)};
    return {name, offset, 0};
}
#define CYLACC_MEMBER(type, name) member<decltype(type::name)>(#name, offsetof(type, name))

// Every struct the shaders read, as C++ declares it. MeshPosition and MeshHex are GLSL's view of
// the archive's Vec3f and Hex (format/geometry/gpu_mesh.h), so their expected layout is those types'.
std::vector<CppStruct> cpp_structs() {
    using namespace gpu;
    return {
        {"SectionBinding", sizeof(SectionBinding),
         {CYLACC_MEMBER(SectionBinding, address), CYLACC_MEMBER(SectionBinding, element)}},
        {"SectionGatherParams", sizeof(SectionGatherParams),
         {CYLACC_MEMBER(SectionGatherParams, image), CYLACC_MEMBER(SectionGatherParams, source),
          CYLACC_MEMBER(SectionGatherParams, results)}},
        {"RenderParams", sizeof(RenderParams),
         {CYLACC_MEMBER(RenderParams, eye_step), CYLACC_MEMBER(RenderParams, forward_sor),
          CYLACC_MEMBER(RenderParams, right_term), CYLACC_MEMBER(RenderParams, up_invw),
          CYLACC_MEMBER(RenderParams, box_lo), CYLACC_MEMBER(RenderParams, box_hi), CYLACC_MEMBER(RenderParams, tf),
          CYLACC_MEMBER(RenderParams, image), CYLACC_MEMBER(RenderParams, grid),
          CYLACC_MEMBER(RenderParams, positions), CYLACC_MEMBER(RenderParams, hexes),
          CYLACC_MEMBER(RenderParams, field), CYLACC_MEMBER(RenderParams, nodes), CYLACC_MEMBER(RenderParams, leaves),
          CYLACC_MEMBER(RenderParams, refs), CYLACC_MEMBER(RenderParams, tables),
          CYLACC_MEMBER(RenderParams, outputs), CYLACC_MEMBER(RenderParams, march),
          CYLACC_MEMBER(RenderParams, neighbours), CYLACC_MEMBER(RenderParams, periodic),
          CYLACC_MEMBER(RenderParams, turn_cos), CYLACC_MEMBER(RenderParams, turn_sin),
          CYLACC_MEMBER(RenderParams, residuals), CYLACC_MEMBER(RenderParams, point_lo),
          CYLACC_MEMBER(RenderParams, double_cells)}},
        {"RaycastCounters", sizeof(RaycastCounters),
         {CYLACC_MEMBER(RaycastCounters, work), CYLACC_MEMBER(RaycastCounters, misc),
          CYLACC_MEMBER(RaycastCounters, walk), CYLACC_MEMBER(RaycastCounters, fold)}},
        {"PeriodicTurn", sizeof(PeriodicTurn),
         {CYLACC_MEMBER(PeriodicTurn, cos_turn), CYLACC_MEMBER(PeriodicTurn, sin_turn), CYLACC_MEMBER(PeriodicTurn, reach),
          CYLACC_MEMBER(PeriodicTurn, reserved)}},
        {"RaycastPush", sizeof(RaycastPush), {CYLACC_MEMBER(RaycastPush, params)}},
        {"TfTableEntries", sizeof(TfTableEntries), {CYLACC_MEMBER(TfTableEntries, rgba)}},
        {"GridHeader", sizeof(GridHeader),
         {CYLACC_MEMBER(GridHeader, lo), CYLACC_MEMBER(GridHeader, space), CYLACC_MEMBER(GridHeader, hi),
          CYLACC_MEMBER(GridHeader, top_cell_count), CYLACC_MEMBER(GridHeader, scale),
          CYLACC_MEMBER(GridHeader, leaf_count), CYLACC_MEMBER(GridHeader, res), CYLACC_MEMBER(GridHeader, ref_count)}},
        {"GridTopCell", sizeof(GridTopCell),
         {CYLACC_MEMBER(GridTopCell, leaf_offset), CYLACC_MEMBER(GridTopCell, res)}},
        {"GridLeaf", sizeof(GridLeaf), {CYLACC_MEMBER(GridLeaf, start), CYLACC_MEMBER(GridLeaf, end)}},
        {"BvhNode", sizeof(BvhNode),
         {CYLACC_MEMBER(BvhNode, lo), CYLACC_MEMBER(BvhNode, index), CYLACC_MEMBER(BvhNode, hi),
          CYLACC_MEMBER(BvhNode, count)}},
        {"MeshPosition", sizeof(Vec3f), {CYLACC_MEMBER(Vec3f, x), CYLACC_MEMBER(Vec3f, y), CYLACC_MEMBER(Vec3f, z)}},
        {"MeshHex", sizeof(Hex), {{"vertex", 0, sizeof(Hex::value_type)}}},
    };
}

const CppStruct& cpp_struct(const std::vector<CppStruct>& all, const std::string& name) {
    for (const CppStruct& c : all)
        if (c.name == name) return c;
    FAIL("no C++ layout for " << name);
    return all.front();
}

std::string print(const std::string& name, std::size_t size, const std::vector<test::SpirvMember>& members) {
    std::ostringstream s;
    s << name << ": size " << size << ", members";
    for (const test::SpirvMember& m : members) {
        s << " " << m.name << "@" << m.offset;
        if (m.array_stride) s << "[stride " << m.array_stride << "]";
    }
    return s.str();
}

}  // namespace

TEST_CASE("gpu layout: the ray caster's structs match the row maps in format/geometry/render_params.h") {
    using gpu::RaycastCounters;
    using gpu::RenderParams;
    const std::vector<test::SpirvMember> params = cpp_struct(cpp_structs(), "RenderParams").members;
    std::vector<std::size_t> rows;
    for (const test::SpirvMember& m : params) rows.push_back(m.offset / gpu::kRowBytes);
    INFO(print("RenderParams", sizeof(RenderParams), params));
    CHECK(rows == std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 14, 16, 18, 20, 22, 24, 25, 26, 27, 29, 31, 33, 35, 37, 38});
    CHECK(sizeof(RenderParams) == 40 * gpu::kRowBytes);
    CHECK(offsetof(RaycastCounters, misc) == 16);
    CHECK(offsetof(RaycastCounters, walk) == 32);
    CHECK(offsetof(RaycastCounters, fold) == 48);
    CHECK(sizeof(RaycastCounters) == 64);
    CHECK(sizeof(gpu::RaycastPush) == 16);
    CHECK(sizeof(gpu::TfTableEntries) == gpu::kTfTableSize * 16);
}

TEST_CASE("gpu layout: the archive records match the maps in format/geometry/grid_layout.h and bvh_layout.h") {
    const std::vector<CppStruct> cpp = cpp_structs();
    const auto layout = [&](const std::string& name) {
        const CppStruct& c = cpp_struct(cpp, name);
        std::vector<std::size_t> out{c.size};
        for (const test::SpirvMember& m : c.members) out.push_back(m.offset);
        return out;
    };
    // Size, then member offsets.
    CHECK(layout("GridHeader") == std::vector<std::size_t>{64, 0, 12, 16, 28, 32, 44, 48, 60});
    CHECK(layout("GridTopCell") == std::vector<std::size_t>{16, 0, 4});
    CHECK(layout("GridLeaf") == std::vector<std::size_t>{8, 0, 4});
    CHECK(layout("BvhNode") == std::vector<std::size_t>{32, 0, 12, 16, 28});
    CHECK(sizeof(BvhHeader) == 16);
    // The archive reader maps sections in place and checks alignof: records stay 4-aligned.
    CHECK(alignof(GridHeader) == 4);
    CHECK(alignof(GridTopCell) == 4);
    CHECK(alignof(BvhNode) == 4);
}

TEST_CASE("gpu layout: every struct the shaders read has the C++ offsets, array strides and size") {
    const std::vector<CppStruct> cpp = cpp_structs();
    std::map<std::string, const CppStruct*> by_name;
    for (const CppStruct& c : cpp) by_name[c.name] = &c;
    std::map<std::string, int> instances;  // laid-out copies seen, per struct
    const std::map<std::string, std::span<const std::uint32_t>> modules{
        {"raycast", shaders::raycast_reflection()}, {"section_gather", shaders::section_gather_reflection()}};
    for (const auto& [shader, words] : modules) {
        const test::SpirvReflection r = test::reflect(words);
        for (const test::SpirvStruct& s : r.structs) {
            if (s.block) continue;  // a wrapper around one of these, or around plain arrays
            INFO(shader << ": GLSL " << print(s.name, s.extent, s.members));
            const auto it = by_name.find(s.name);
            if (it == by_name.end()) {
                FAIL_CHECK("the shader reads a struct that no C++ header declares");
                continue;
            }
            INFO("C++ " << print(it->second->name, it->second->size, it->second->members));
            ++instances[s.name];
            CHECK(s.members == it->second->members);
            CHECK(s.extent == it->second->size);
        }
        for (const test::SpirvStructArray& a : r.arrays) {
            INFO(shader << ": array of " << a.element << ", stride " << a.stride);
            REQUIRE(by_name.count(a.element));
            CHECK(a.stride == by_name.at(a.element)->size);
        }
    }
    for (const CppStruct& c : cpp) {
        INFO(c.name);
        CHECK(instances[c.name] > 0);  // every declared struct is checked against a shader's
    }
}
