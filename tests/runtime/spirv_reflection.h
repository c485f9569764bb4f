#pragma once
// The layouts glslang gave the structs of a SPIR-V module, read from the module itself: for every
// struct with Offset decorations (one that lives in a buffer or a push-constant block), its name,
// its members' names and offsets, each array member's stride and the struct's extent (where its
// last member ends); and the stride of every array of such a struct. Names are only there in a
// module compiled without optimisation (shaders/CMakeLists.txt, <name>_reflection()).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace cylacc::test {

struct SpirvMember {
    std::string name;
    std::size_t offset = 0;
    std::size_t array_stride = 0;  // 0: not an array
    friend bool operator==(const SpirvMember&, const SpirvMember&) = default;
};

struct SpirvStruct {
    std::string name;
    bool block = false;  // a block wrapper (buffer reference, push constants), not a shared struct
    std::vector<SpirvMember> members;
    std::size_t extent = 0;  // offset + size of the last member
};

struct SpirvStructArray {
    std::string element;  // the struct's name
    std::size_t stride = 0;
};

struct SpirvReflection {
    std::vector<SpirvStruct> structs;        // laid-out structs only
    std::vector<SpirvStructArray> arrays;    // arrays (sized or runtime) of laid-out structs
};

namespace spirv_detail {

enum Op : std::uint32_t {
    kOpName = 5, kOpMemberName = 6, kOpTypeBool = 20, kOpTypeInt = 21, kOpTypeFloat = 22, kOpTypeVector = 23,
    kOpTypeArray = 28, kOpTypeRuntimeArray = 29, kOpTypeStruct = 30, kOpTypePointer = 32, kOpConstant = 43,
    kOpDecorate = 71, kOpMemberDecorate = 72,
};
enum Decoration : std::uint32_t { kBlock = 2, kArrayStride = 6, kOffset = 35 };

inline std::string literal_string(const std::uint32_t* w, std::size_t words) {
    std::string s;
    for (std::size_t i = 0; i < words; ++i)
        for (int b = 0; b < 4; ++b) {
            const char c = static_cast<char>((w[i] >> (8 * b)) & 0xffu);
            if (c == '\0') return s;
            s += c;
        }
    return s;
}

// Everything about the module's types the layouts need, by result id.
struct Types {
    std::map<std::uint32_t, std::string> names;
    std::map<std::uint32_t, std::map<std::uint32_t, std::string>> member_names;
    std::map<std::uint32_t, std::vector<std::uint32_t>> struct_members;
    std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> offsets;
    std::map<std::uint32_t, bool> blocks;
    std::map<std::uint32_t, std::uint32_t> array_stride;
    std::map<std::uint32_t, std::uint32_t> array_element;
    std::map<std::uint32_t, std::uint32_t> array_length_id;  // absent: runtime array
    std::map<std::uint32_t, std::uint32_t> constants;
    std::map<std::uint32_t, std::size_t> scalar_bytes;                            // int, float, bool
    std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> vectors;  // component, count

    void read(std::uint32_t op, const std::uint32_t* w, std::uint32_t count) {
        switch (op) {
            case kOpName: names[w[1]] = literal_string(w + 2, count - 2); break;
            case kOpMemberName: member_names[w[1]][w[2]] = literal_string(w + 3, count - 3); break;
            case kOpTypeBool: scalar_bytes[w[1]] = 4; break;
            case kOpTypeInt:
            case kOpTypeFloat: scalar_bytes[w[1]] = w[2] / 8; break;
            case kOpTypeVector: vectors[w[1]] = {w[2], w[3]}; break;
            case kOpTypeArray: array_element[w[1]] = w[2]; array_length_id[w[1]] = w[3]; break;
            case kOpTypeRuntimeArray: array_element[w[1]] = w[2]; break;
            case kOpTypeStruct: struct_members[w[1]] = std::vector<std::uint32_t>(w + 2, w + count); break;
            case kOpConstant: constants[w[2]] = w[3]; break;
            case kOpDecorate:
                if (w[2] == kArrayStride) array_stride[w[1]] = w[3];
                if (w[2] == kBlock) blocks[w[1]] = true;
                break;
            case kOpMemberDecorate:
                if (w[3] == kOffset) offsets[w[1]][w[2]] = w[4];
                break;
            default: break;
        }
    }

    bool laid_out(std::uint32_t struct_id) const { return offsets.count(struct_id) != 0; }

    // The bytes a member of this type spans in a laid-out struct.
    std::size_t size_of(std::uint32_t type) const {
        if (auto s = scalar_bytes.find(type); s != scalar_bytes.end()) return s->second;
        if (auto v = vectors.find(type); v != vectors.end()) return size_of(v->second.first) * v->second.second;
        if (auto l = array_length_id.find(type); l != array_length_id.end())
            return array_stride.at(type) * constants.at(l->second);
        if (array_element.count(type)) return 0;  // a runtime array, sized by the buffer
        if (struct_members.count(type)) return extent(type);
        FAIL("SPIR-V type " << type << " has no size a struct member could have");
        return 0;
    }
    std::size_t extent(std::uint32_t struct_id) const {
        const std::vector<std::uint32_t>& members = struct_members.at(struct_id);
        if (members.empty()) return 0;
        const auto last = static_cast<std::uint32_t>(members.size() - 1);
        return offsets.at(struct_id).at(last) + size_of(members.back());
    }
};

}  // namespace spirv_detail

inline SpirvReflection reflect(std::span<const std::uint32_t> words) {
    REQUIRE(words.size() > 5);
    REQUIRE(words[0] == 0x07230203u);
    spirv_detail::Types t;
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
        REQUIRE(count > 0);
        REQUIRE(i + count <= words.size());
        t.read(op, &words[i], count);
        i += count;
    }
    SpirvReflection r;
    for (const auto& [id, members] : t.struct_members) {
        if (!t.laid_out(id)) continue;  // a private or function-local copy
        SpirvStruct s{t.names[id], t.blocks[id], {}, t.extent(id)};
        for (std::uint32_t m = 0; m < members.size(); ++m) {
            const std::uint32_t type = members[m];
            const std::size_t stride = t.array_element.count(type) ? t.array_stride.at(type) : 0;
            s.members.push_back({t.member_names[id][m], t.offsets.at(id).at(m), stride});
        }
        r.structs.push_back(std::move(s));
    }
    for (const auto& [id, element] : t.array_element)
        if (t.struct_members.count(element) && t.laid_out(element) && t.array_stride.count(id))
            r.arrays.push_back({t.names[element], t.array_stride.at(id)});
    return r;
}

}  // namespace cylacc::test
