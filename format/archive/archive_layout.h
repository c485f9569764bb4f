#pragma once
// The on-disk layout of a .cylacc archive, version 1.2. schemas/ARCHIVE.md is the specification;
// these structs are its C++ form and tests/format/archive_layout_test.cpp checks every field's
// offset against the spec's tables (and tests/format/ksy_parse_test.py checks schemas/cylacc.ksy).
// All integers and floats are little-endian; the structs are read and written with memcpy on
// little-endian hosts only (static_assert below).
//
//   offset 0        ArchiveHeader (256 bytes)
//   offset 256      SectionEntry[section_count] (section_entry_size bytes each)
//   zero padding to the next multiple of 4096
//   section 0 stored bytes, zero padding to the next multiple of 4096
//   section 1 ...
//   end of file: a multiple of 4096, equal to header.file_size
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace cylacc::archive {

static_assert(std::endian::native == std::endian::little,
              "the archive is little-endian and read in place");

// PNG's trick: a byte above 0x7F catches 7-bit transfers, CR LF catches line-ending conversion,
// 0x1A stops a DOS `type`, and the final LF catches LF -> CR LF conversion.
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'C', 'Y', 'L', '\r', '\n', 0x1A, '\n'};
inline constexpr std::uint16_t kMajorVersion = 1;  // bumped when an existing layout changes
// Bumped when something is added (1.1: cell_neighbours; 1.2: field_tuples and field_tuple_names;
// 1.3: periodic_turns; 1.4: position_residuals; 1.5: double_cells).
inline constexpr std::uint16_t kMinorVersion = 5;
inline constexpr std::uint64_t kAlignment = 4096;  // every section starts on this boundary
inline constexpr std::uint64_t kTableOffset = 256; // the table follows the header directly

// Feature bits. Version 1.0 defines none: a reader rejects any required bit it does not know and
// ignores unknown optional bits.
inline constexpr std::uint64_t kKnownRequiredFeatures = 0;
inline constexpr std::uint64_t kKnownOptionalFeatures = 0;

enum class Codec : std::uint8_t {
    kNone = 0,
    kZstd = 1,  // exactly one zstd frame with its content size recorded
};

// The scalar type of an element's components; an element is `stride` bytes of them.
enum class ElementType : std::uint8_t {
    kInvalid = 0,  // never valid: catches zeroed entries
    kU8 = 1,       // raw bytes (JSON, opaque payloads)
    kU32 = 2,
    kI32 = 3,
    kF32 = 4,
    kU64 = 5,
    kF64 = 6,
    kRecord = 7,   // a struct whose layout the section kind defines; stride = its size
};

enum SectionFlags : std::uint16_t {
    kSectionRequired = 1u << 0,     // a reader that does not know the kind must refuse the file
    kSectionGpuBindable = 1u << 1,  // mapped in place by the renderer: codec must be none
};
inline constexpr std::uint16_t kKnownSectionFlags = kSectionRequired | kSectionGpuBindable;

struct ArchiveHeader {
    std::array<std::uint8_t, 8> magic;
    std::uint16_t major;
    std::uint16_t minor;
    std::uint32_t section_entry_size;
    std::uint64_t required_features;
    std::uint64_t optional_features;
    std::uint64_t file_size;
    std::uint64_t section_table_offset;
    std::uint32_t section_count;
    std::uint32_t reserved0;
    std::array<double, 3> axis_origin;
    std::array<double, 3> axis_e1;
    std::array<double, 3> axis_e2;
    std::array<double, 3> axis_e3;
    std::uint64_t table_checksum;
    std::array<std::uint8_t, 88> reserved1;
    std::uint64_t header_checksum;  // xxHash3-64 of bytes [0, 248)
};

struct SectionEntry {
    std::uint32_t kind;
    std::uint16_t flags;
    std::uint8_t codec;
    std::uint8_t element_type;
    std::uint32_t stride;
    std::uint32_t frame_id;
    std::uint32_t field_id;
    std::uint32_t reserved0;
    std::uint64_t count;
    std::uint64_t offset;
    std::uint64_t stored_size;
    std::uint64_t uncompressed_size;
    std::uint64_t checksum;  // xxHash3-64 of the stored bytes
    std::array<std::uint8_t, 32> reserved1;
    friend bool operator==(const SectionEntry&, const SectionEntry&) = default;
};

inline constexpr std::uint32_t kHeaderSize = 256;
inline constexpr std::uint32_t kEntrySize = 96;
inline constexpr std::uint32_t kHeaderChecksumOffset = 248;

// Neither struct has padding: its members' sizes add up to its size, so each member lies where
// the members before it end, at the offsets the spec's tables list (the layout test compares them
// field by field). The header checksum covers the bytes before header_checksum.
static_assert(sizeof(ArchiveHeader) == kHeaderSize);
static_assert(sizeof(ArchiveHeader::magic) + sizeof(ArchiveHeader::major) + sizeof(ArchiveHeader::minor) +
                  sizeof(ArchiveHeader::section_entry_size) + sizeof(ArchiveHeader::required_features) +
                  sizeof(ArchiveHeader::optional_features) + sizeof(ArchiveHeader::file_size) +
                  sizeof(ArchiveHeader::section_table_offset) + sizeof(ArchiveHeader::section_count) +
                  sizeof(ArchiveHeader::reserved0) + sizeof(ArchiveHeader::axis_origin) +
                  sizeof(ArchiveHeader::axis_e1) + sizeof(ArchiveHeader::axis_e2) + sizeof(ArchiveHeader::axis_e3) +
                  sizeof(ArchiveHeader::table_checksum) + sizeof(ArchiveHeader::reserved1) +
                  sizeof(ArchiveHeader::header_checksum) ==
              kHeaderSize);
static_assert(offsetof(ArchiveHeader, header_checksum) == kHeaderChecksumOffset);
static_assert(sizeof(SectionEntry) == kEntrySize);
static_assert(std::has_unique_object_representations_v<SectionEntry>);  // integers only: no padding

// Size in bytes of one component of `type`; 1 for kRecord (a record's stride is its size);
// 0 for kInvalid and unknown values.
constexpr std::uint32_t element_type_size(std::uint8_t type) {
    switch (static_cast<ElementType>(type)) {
    case ElementType::kU8: return 1;
    case ElementType::kU32: return 4;
    case ElementType::kI32: return 4;
    case ElementType::kF32: return 4;
    case ElementType::kU64: return 8;
    case ElementType::kF64: return 8;
    case ElementType::kRecord: return 1;
    case ElementType::kInvalid: return 0;
    }
    return 0;
}

constexpr const char* element_type_name(std::uint8_t type) {
    switch (static_cast<ElementType>(type)) {
    case ElementType::kU8: return "u8";
    case ElementType::kU32: return "u32";
    case ElementType::kI32: return "i32";
    case ElementType::kF32: return "f32";
    case ElementType::kU64: return "u64";
    case ElementType::kF64: return "f64";
    case ElementType::kRecord: return "record";
    case ElementType::kInvalid: return "invalid";
    }
    return "unknown";
}

}  // namespace cylacc::archive
