#pragma once
// The numeric element types of VTK arrays and their conversion from file bytes or ASCII text
// into the types cylacc computes with. Shared by the legacy and the XML readers.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cylacc {

enum class VtkScalarType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t scalar_size(VtkScalarType type);
bool is_integer(VtkScalarType type);
const char* scalar_name(VtkScalarType type);  // the XML spelling, "Float32"

// XML `type` attribute ("Float32", "Int64", ... and the old "Char"/"Int"/"Float" aliases).
std::optional<VtkScalarType> parse_xml_scalar_type(std::string_view name);

// Converts `count` values of type `source` stored at `bytes` (unaligned, in big-endian order
// when `big_endian`) into `out`. T is double, float or std::int64_t. Returns an empty string,
// or the problem (an int64 target needs an integer source; a UInt64 above the int64 range).
template <class T>
std::string convert_bytes(VtkScalarType source, const char* bytes, std::size_t count, bool big_endian, T* out);

// Parses `count` whitespace-separated numbers of type `source` from text[pos...] into `out`,
// advancing pos past the last. Returns an empty string, or the problem.
template <class T>
std::string parse_ascii(VtkScalarType source, std::string_view text, std::size_t& pos, std::size_t count, T* out);

}  // namespace cylacc
