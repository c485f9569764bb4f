#pragma once
// Writing a .cylacc archive: sections are added from spans, zstd-compressed when cold, laid out
// on 4096-byte boundaries after the header and table, checksummed, and written atomically (a
// temporary beside the target, renamed into place by AtomicFile::commit).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "format/archive/archive_layout.h"
#include "format/archive/archive_reader.h"  // ElementTraits
#include "format/geometry/axis_frame.h"
#include "format/archive/section_kinds.h"

namespace cylacc {

// Everything about a section except its bytes and their placement.
struct SectionSpec {
    std::uint32_t kind = 0;
    archive::ElementType element_type = archive::ElementType::kU8;
    std::uint32_t stride = 1;
    std::uint64_t count = 0;
    archive::Codec codec = archive::Codec::kNone;
    std::uint16_t flags = 0;  // archive::SectionFlags
    std::uint32_t frame_id = 0;
    std::uint32_t field_id = 0;
};

// Per-section choices for a known kind.
struct SectionPlacement {
    std::uint32_t frame_id = 0;  // field_values only
    std::uint32_t field_id = 0;  // field_values only
    bool cold = false;           // kAny kinds: compress instead of mapping on the GPU
};

class ArchiveWriter {
public:
    struct Config {
        int zstd_level = 3;  // zstd's own default: cold sections are small next to the GPU ones
    };

    explicit ArchiveWriter(const AxisFrame& frame) : ArchiveWriter(frame, Config{}) {}
    ArchiveWriter(const AxisFrame& frame, Config config) : frame_(frame), config_(config) {}

    // A section of a registered kind: element type, stride, codec and flags follow the registry.
    // Uncompressed bytes are not copied: `elements` must stay valid until write()/to_bytes().
    // Throws std::invalid_argument when T does not fit the kind. Returns the section index.
    template <class T>
    std::size_t add(SectionKind kind, std::span<const T> elements, SectionPlacement placement = {}) {
        return add_kind(kind, static_cast<std::uint8_t>(ElementTraits<T>::type), sizeof(T), elements.size(),
                        std::as_bytes(elements), placement);
    }
    // Any section, as given (future kinds, tests). `bytes` is count × stride uncompressed bytes,
    // compressed here when spec.codec is zstd; the same lifetime rule applies.
    std::size_t add_raw(const SectionSpec& spec, std::span<const std::byte> bytes);

    // The table entries as they will be written (offsets, sizes and checksums filled in).
    std::vector<archive::SectionEntry> entries() const;
    // The whole file image: what write() puts on disk.
    std::vector<std::byte> to_bytes() const;
    // Writes atomically; throws InputError(path, ...) on an I/O error.
    void write(const std::filesystem::path& path) const;

private:
    struct Pending {
        SectionSpec spec;
        std::span<const std::byte> stored;  // into the caller's data, or into `compressed`
        std::vector<std::byte> compressed;
    };
    std::size_t add_kind(SectionKind kind, std::uint8_t type, std::size_t size, std::size_t count,
                         std::span<const std::byte> bytes, SectionPlacement placement);
    template <class Sink>
    void emit(Sink& sink) const;

    AxisFrame frame_;
    Config config_;
    std::vector<Pending> sections_;
};

}  // namespace cylacc
