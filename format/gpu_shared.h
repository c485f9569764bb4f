// One definition of every GPU-visible layout: this header compiles as C++20 and as GLSL (through
// glslc's GL_GOOGLE_include_directive), so a struct a shader reads and the struct the host fills
// are the same text. Include guards instead of `#pragma once`, which GLSL's preprocessor lacks.
//
// Rules that make std430 (and std140, and push constants) equal the C++ layout:
//   - a struct is built from 16-byte rows only: vec4, uvec4, ivec4, u64vec2, or another such
//     struct; scalars travel in a row's components;
//   - no vec3 (std430 pads it to 16 but C++ does not), no bool (4 bytes in GLSL, 1 in C++);
//   - every struct is declared with CYLACC_GPU_STRUCT and closed with CYLACC_GPU_STRUCT_END,
//     which in C++ checks that it is a whole number of rows and trivially copyable.
// Each struct's size and row offsets are also `static_assert`ed where it is defined and pinned
// by tests/runtime/gpu_shared_test.cpp.
//
// A shader that includes this header must enable, before the include:
//   #extension GL_EXT_shader_explicit_arithmetic_types_int64 : require   (u64vec2, uint64_t)
#ifndef CYLACC_FORMAT_GPU_SHARED_H
#define CYLACC_FORMAT_GPU_SHARED_H

#ifdef __cplusplus

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace cylacc::gpu {

using vec4 = std::array<float, 4>;
using uvec4 = std::array<std::uint32_t, 4>;
using ivec4 = std::array<std::int32_t, 4>;
using u64vec2 = std::array<std::uint64_t, 2>;
using uint = std::uint32_t;  // so CYLACC_GPU_CONST(uint, ...) reads the same on both sides

static_assert(sizeof(vec4) == 16 && sizeof(uvec4) == 16 && sizeof(ivec4) == 16 && sizeof(u64vec2) == 16,
              "std::array of 4-byte (8-byte) scalars must have no padding for rows to match GLSL");

inline constexpr std::size_t kRowBytes = 16;

}  // namespace cylacc::gpu

#define CYLACC_GPU_NAMESPACE_BEGIN namespace cylacc::gpu {
#define CYLACC_GPU_NAMESPACE_END }
#define CYLACC_GPU_STRUCT(name) struct alignas(16) name
#define CYLACC_GPU_STRUCT_END(name)                                                                  \
    ;                                                                                                \
    static_assert(sizeof(name) % ::cylacc::gpu::kRowBytes == 0, #name " must be whole 16-byte rows"); \
    static_assert(std::is_trivially_copyable_v<name>, #name " is copied to the device as bytes");   \
    static_assert(std::is_standard_layout_v<name>, #name " needs offsetof")
// A constant both sides see: `inline constexpr` in C++, `const` in GLSL.
#define CYLACC_GPU_CONST(type, name, value) inline constexpr type name = value

#else  // GLSL

#define CYLACC_GPU_NAMESPACE_BEGIN
#define CYLACC_GPU_NAMESPACE_END
#define CYLACC_GPU_STRUCT(name) struct name
#define CYLACC_GPU_STRUCT_END(name) ;
#define CYLACC_GPU_CONST(type, name, value) const type name = value

#endif

CYLACC_GPU_NAMESPACE_BEGIN

// How a shader finds one section (one device buffer) through buffer device address. A section
// small enough for one allocation is one chunk and `address.x` is its device address. A larger
// one is split into chunks of 2^chunk_shift elements each (runtime/device_buffer.h), and
// `address.x` is then the device address of a table of u64 chunk addresses; elements never
// straddle chunks because a chunk holds a whole number of elements. shaders/device_address.glsl
// turns (binding, element index) into an address.
//
//   row 0  address.x  u64  section address, or chunk table address when split
//          address.y  u64  element count
//   row 1  element.x  u32  element stride in bytes
//          element.y  u32  chunk_shift: log2 elements per chunk; kSectionUnsplit = one chunk
//          element.zw u32  reserved, zero
CYLACC_GPU_CONST(uint, kSectionUnsplit, 32u);

CYLACC_GPU_STRUCT(SectionBinding) {
    u64vec2 address;
    uvec4 element;
}
CYLACC_GPU_STRUCT_END(SectionBinding);

CYLACC_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(cylacc::gpu::SectionBinding) == 32);
static_assert(offsetof(cylacc::gpu::SectionBinding, address) == 0);
static_assert(offsetof(cylacc::gpu::SectionBinding, element) == 16);
#endif

#endif  // CYLACC_FORMAT_GPU_SHARED_H
