// One definition of every GPU-visible layout: this header compiles as C++20 and as GLSL (through
// glslc's GL_GOOGLE_include_directive), so a struct a shader reads and the struct the host fills
// are the same text, and so is every constant both sides use. Include guards instead of
// `#pragma once`, which GLSL's preprocessor lacks. Shaders read every struct through std430
// blocks (buffer references) or push constants.
//
// Two kinds of struct, with rules that make std430 (and push constants) equal the C++ layout:
//
// Dispatch structs (CYLACC_GPU_STRUCT ... CYLACC_GPU_STRUCT_END(name, rows)): what the host
// writes for one dispatch. Built from 16-byte rows only: vec4, uvec4, ivec4, u64vec2, or another
// struct whose rows follow these rules (an archive record made of whole rows, GridHeader, may be
// one); scalars travel in a row's components. Aligned to 16 in C++; the end macro checks in C++
// that the struct is `rows` rows, trivially copyable and standard-layout.
//
// Archive records (CYLACC_GPU_RECORD ... CYLACC_GPU_RECORD_END(name, bytes)): the elements of a
// section, which the shaders read in place, so their bytes are the archive's and C++ keeps their
// natural 4-byte alignment (the archive reader checks alignof). Members are
//   - 4-byte scalars (float, uint) and arrays of them (std430 strides a scalar array by 4);
//   - a vec3 only at a multiple of 16 bytes and followed by one 4-byte scalar, which together
//     fill a row (std430 aligns a vec3 to 16 and lets a scalar take its fourth component); a
//     record holding a vec3 is then a whole number of rows, as std430 rounds it up to one.
//
// Neither kind has a bool (4 bytes in GLSL, 1 in C++) or a vec3 anywhere else (C++ would not pad
// it). tests/runtime/gpu_shared_test.cpp reflects the shaders' SPIR-V and checks every member
// offset and array stride of every struct they read against offsetof and sizeof here.
//
// Functions both sides compile are written in the common subset (functional casts, no
// references, no overloading, arrays as parameters only where C++ may pass a pointer) and
// declared with CYLACC_GPU_FN; CYLACC_GPU_PRECISE marks what GLSL must not fuse into a
// multiply-add (C++ compiled as ISO C++ does not contract). Members start at zero in C++
// (CYLACC_GPU_ZERO); GLSL has no member initialisers.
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

#include "format/geometry/vec3.h"

namespace cylacc::gpu {

using vec3 = Vec3<float>;  // only inside a row of an archive record, as the rules above say
using vec4 = std::array<float, 4>;
using uvec4 = std::array<std::uint32_t, 4>;
using ivec4 = std::array<std::int32_t, 4>;
using u64vec2 = std::array<std::uint64_t, 2>;
using uint = std::uint32_t;  // so CYLACC_GPU_CONST(uint, ...) reads the same on both sides
using uint64_t = std::uint64_t;

static_assert(sizeof(vec4) == 16 && sizeof(uvec4) == 16 && sizeof(ivec4) == 16 && sizeof(u64vec2) == 16,
              "std::array of 4-byte (8-byte) scalars must have no padding for rows to match GLSL");
static_assert(sizeof(vec3) == 12 && alignof(vec3) == 4, "a vec3 leaves its row's fourth component free");

inline constexpr std::size_t kRowBytes = 16;

}  // namespace cylacc::gpu

#define CYLACC_GPU_NAMESPACE_BEGIN namespace cylacc::gpu {
#define CYLACC_GPU_NAMESPACE_END }
#define CYLACC_GPU_STRUCT(name) struct alignas(16) name
#define CYLACC_GPU_STRUCT_END(name, rows)                                                          \
    ;                                                                                              \
    static_assert(sizeof(name) == (rows) * ::cylacc::gpu::kRowBytes, #name " must be " #rows " rows"); \
    static_assert(std::is_trivially_copyable_v<name>, #name " is copied to the device as bytes"); \
    static_assert(std::is_standard_layout_v<name>, #name " needs offsetof")
#define CYLACC_GPU_RECORD(name) struct name
#define CYLACC_GPU_RECORD_END(name, bytes)                                                         \
    ;                                                                                              \
    static_assert(sizeof(name) == (bytes) && alignof(name) == 4, #name " is " #bytes " bytes, 4-aligned"); \
    static_assert(std::is_trivially_copyable_v<name>, #name " is stored and uploaded as bytes");  \
    static_assert(std::is_standard_layout_v<name>, #name " needs offsetof")
// A constant both sides see: `inline constexpr` in C++, `const` in GLSL.
#define CYLACC_GPU_CONST(type, name, value) inline constexpr type name = value
#define CYLACC_GPU_FN inline
#define CYLACC_GPU_PRECISE
#define CYLACC_GPU_ZERO {}

#else  // GLSL

#define CYLACC_GPU_NAMESPACE_BEGIN
#define CYLACC_GPU_NAMESPACE_END
#define CYLACC_GPU_STRUCT(name) struct name
#define CYLACC_GPU_STRUCT_END(name, rows) ;
#define CYLACC_GPU_RECORD(name) struct name
#define CYLACC_GPU_RECORD_END(name, bytes) ;
#define CYLACC_GPU_CONST(type, name, value) const type name = value
#define CYLACC_GPU_FN
#define CYLACC_GPU_PRECISE precise
#define CYLACC_GPU_ZERO

#endif

CYLACC_GPU_NAMESPACE_BEGIN

// How a shader finds one section (one device buffer) through buffer device address. A section
// small enough for one allocation is one chunk and `address.x` is its device address. A larger
// one is split into chunks of 2^chunk_shift elements each (runtime/vulkan/device_buffer.h), and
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
CYLACC_GPU_STRUCT_END(SectionBinding, 2);

CYLACC_GPU_NAMESPACE_END

#endif  // CYLACC_FORMAT_GPU_SHARED_H
