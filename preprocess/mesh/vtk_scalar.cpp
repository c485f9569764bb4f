#include "preprocess/mesh/vtk_scalar.h"

#include <bit>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <string>
#include <limits>
#include <type_traits>

namespace cylacc {
namespace {

static_assert(std::endian::native == std::endian::little, "the importers assume a little-endian host");

template <class U>
U byteswap(U v) {
    if constexpr (sizeof(U) == 1) return v;
    else if constexpr (sizeof(U) == 2) return static_cast<U>(__builtin_bswap16(v));
    else if constexpr (sizeof(U) == 4) return __builtin_bswap32(v);
    else return __builtin_bswap64(v);
}

template <std::size_t N> struct UintOfSize;
template <> struct UintOfSize<1> { using type = std::uint8_t; };
template <> struct UintOfSize<2> { using type = std::uint16_t; };
template <> struct UintOfSize<4> { using type = std::uint32_t; };
template <> struct UintOfSize<8> { using type = std::uint64_t; };

template <class S, class T>
std::string convert_typed(const char* bytes, std::size_t count, bool big_endian, T* out) {
    using U = typename UintOfSize<sizeof(S)>::type;
    if constexpr (std::is_same_v<T, std::int64_t> && std::is_floating_point_v<S>) {
        (void)bytes, (void)count, (void)big_endian, (void)out;
        return "holds floating-point values where integers are required";
    } else {
        for (std::size_t i = 0; i < count; ++i) {
            U u;
            std::memcpy(&u, bytes + i * sizeof(S), sizeof(S));
            if (big_endian) u = byteswap(u);
            S s;
            std::memcpy(&s, &u, sizeof(S));
            if constexpr (std::is_same_v<S, std::uint64_t> && std::is_same_v<T, std::int64_t>) {
                if (s > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
                    return "value " + std::to_string(s) + " at index " + std::to_string(i) + " is out of range";
            }
            out[i] = static_cast<T>(s);
        }
        return {};
    }
}

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\f' || c == '\v'; }

}  // namespace

std::size_t scalar_size(VtkScalarType type) {
    switch (type) {
        case VtkScalarType::Int8: case VtkScalarType::UInt8: return 1;
        case VtkScalarType::Int16: case VtkScalarType::UInt16: return 2;
        case VtkScalarType::Int32: case VtkScalarType::UInt32: case VtkScalarType::Float32: return 4;
        case VtkScalarType::Int64: case VtkScalarType::UInt64: case VtkScalarType::Float64: return 8;
    }
    return 1;
}

bool is_integer(VtkScalarType type) { return type != VtkScalarType::Float32 && type != VtkScalarType::Float64; }

const char* scalar_name(VtkScalarType type) {
    switch (type) {
        case VtkScalarType::Int8: return "Int8";
        case VtkScalarType::UInt8: return "UInt8";
        case VtkScalarType::Int16: return "Int16";
        case VtkScalarType::UInt16: return "UInt16";
        case VtkScalarType::Int32: return "Int32";
        case VtkScalarType::UInt32: return "UInt32";
        case VtkScalarType::Int64: return "Int64";
        case VtkScalarType::UInt64: return "UInt64";
        case VtkScalarType::Float32: return "Float32";
        case VtkScalarType::Float64: return "Float64";
    }
    return "?";
}

std::optional<VtkScalarType> parse_xml_scalar_type(std::string_view name) {
    struct Entry { std::string_view name; VtkScalarType type; };
    static constexpr Entry kTypes[] = {
        {"Int8", VtkScalarType::Int8}, {"UInt8", VtkScalarType::UInt8}, {"Int16", VtkScalarType::Int16},
        {"UInt16", VtkScalarType::UInt16}, {"Int32", VtkScalarType::Int32}, {"UInt32", VtkScalarType::UInt32},
        {"Int64", VtkScalarType::Int64}, {"UInt64", VtkScalarType::UInt64}, {"Float32", VtkScalarType::Float32},
        {"Float64", VtkScalarType::Float64},
        // Spellings of pre-2003 VTK XML files.
        {"Char", VtkScalarType::Int8}, {"UChar", VtkScalarType::UInt8}, {"Short", VtkScalarType::Int16},
        {"UShort", VtkScalarType::UInt16}, {"Int", VtkScalarType::Int32}, {"UInt", VtkScalarType::UInt32},
        {"Float", VtkScalarType::Float32}, {"Double", VtkScalarType::Float64},
    };
    for (const Entry& e : kTypes)
        if (e.name == name) return e.type;
    return std::nullopt;
}

template <class T>
std::string convert_bytes(VtkScalarType source, const char* bytes, std::size_t count, bool big_endian, T* out) {
    switch (source) {
        case VtkScalarType::Int8: return convert_typed<std::int8_t>(bytes, count, big_endian, out);
        case VtkScalarType::UInt8: return convert_typed<std::uint8_t>(bytes, count, big_endian, out);
        case VtkScalarType::Int16: return convert_typed<std::int16_t>(bytes, count, big_endian, out);
        case VtkScalarType::UInt16: return convert_typed<std::uint16_t>(bytes, count, big_endian, out);
        case VtkScalarType::Int32: return convert_typed<std::int32_t>(bytes, count, big_endian, out);
        case VtkScalarType::UInt32: return convert_typed<std::uint32_t>(bytes, count, big_endian, out);
        case VtkScalarType::Int64: return convert_typed<std::int64_t>(bytes, count, big_endian, out);
        case VtkScalarType::UInt64: return convert_typed<std::uint64_t>(bytes, count, big_endian, out);
        case VtkScalarType::Float32: return convert_typed<float>(bytes, count, big_endian, out);
        case VtkScalarType::Float64: return convert_typed<double>(bytes, count, big_endian, out);
    }
    return "has an unknown element type";
}

template <class T>
std::string parse_ascii(VtkScalarType source, std::string_view text, std::size_t& pos, std::size_t count, T* out) {
    const bool integral = is_integer(source);
    if constexpr (std::is_same_v<T, std::int64_t>) {
        if (!integral) return "holds floating-point values where integers are required";
    }
    const char* p = text.data() + pos;
    const char* end = text.data() + text.size();
    for (std::size_t i = 0; i < count; ++i) {
        while (p < end && is_space(*p)) ++p;
        if (p == end)
            return "has " + std::to_string(i) + " values where " + std::to_string(count) + " are expected";
        // from_chars rejects the leading '+' that some writers emit.
        if (*p == '+' && p + 1 < end && !is_space(p[1])) ++p;
        std::from_chars_result r{};
        if (integral) {
            std::int64_t v = 0;
            r = std::from_chars(p, end, v);
            if constexpr (std::is_same_v<T, std::int64_t>) out[i] = v;
            else out[i] = static_cast<T>(v);
        } else {
            double v = 0;
            r = std::from_chars(p, end, v);
            if constexpr (!std::is_same_v<T, std::int64_t>) out[i] = static_cast<T>(v);
        }
        if (r.ec == std::errc::result_out_of_range && !integral) {
            // Denormals and overflow: from_chars reports them but the nearest value is what
            // every other reader produces, so parse again leniently.
            out[i] = static_cast<T>(std::strtod(std::string(p, static_cast<std::size_t>(r.ptr - p)).c_str(), nullptr));
        } else if (r.ec != std::errc() || (r.ptr < end && !is_space(*r.ptr))) {
            const char* tok_end = p;
            while (tok_end < end && !is_space(*tok_end) && tok_end - p < 32) ++tok_end;
            return "has a malformed value '" + std::string(p, tok_end) + "' at index " + std::to_string(i);
        }
        p = r.ptr;
    }
    pos = static_cast<std::size_t>(p - text.data());
    return {};
}

template std::string convert_bytes(VtkScalarType, const char*, std::size_t, bool, double*);
template std::string convert_bytes(VtkScalarType, const char*, std::size_t, bool, float*);
template std::string convert_bytes(VtkScalarType, const char*, std::size_t, bool, std::int64_t*);
template std::string parse_ascii(VtkScalarType, std::string_view, std::size_t&, std::size_t, double*);
template std::string parse_ascii(VtkScalarType, std::string_view, std::size_t&, std::size_t, float*);
template std::string parse_ascii(VtkScalarType, std::string_view, std::size_t&, std::size_t, std::int64_t*);

}  // namespace cylacc
