#pragma once
// Reading a .cylacc archive: Archive::open maps the file read-only and runs the container pass
// (header and table, O(sections)) before anything else; a file with any container error is
// refused with an InputError naming the path and the first problem. Section payloads are
// checked on demand (verify_section, load), so opening a multi-gigabyte archive costs a few
// page faults. Uncompressed sections are viewed in place; zstd sections are loaded.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "format/archive/archive_layout.h"
#include "format/archive/archive_validate.h"
#include "format/geometry/axis_frame.h"
#include "format/common/mapped_file.h"
#include "format/archive/section_kinds.h"

namespace cylacc {

// The archive element type of a C++ element: scalars map to themselves, Vec3<U> and
// std::array<U, N> to U (the stride says how many), any other struct is a record.
template <class T>
struct ElementTraits {
    static_assert(std::is_trivially_copyable_v<T> && std::is_class_v<T>,
                  "records are trivially copyable structs; scalars have their own specialisation");
    static constexpr archive::ElementType type = archive::ElementType::kRecord;
};
template <> struct ElementTraits<std::byte> { static constexpr auto type = archive::ElementType::kU8; };
template <> struct ElementTraits<std::uint8_t> { static constexpr auto type = archive::ElementType::kU8; };
template <> struct ElementTraits<char> { static constexpr auto type = archive::ElementType::kU8; };
template <> struct ElementTraits<std::uint32_t> { static constexpr auto type = archive::ElementType::kU32; };
template <> struct ElementTraits<std::int32_t> { static constexpr auto type = archive::ElementType::kI32; };
template <> struct ElementTraits<float> { static constexpr auto type = archive::ElementType::kF32; };
template <> struct ElementTraits<std::uint64_t> { static constexpr auto type = archive::ElementType::kU64; };
template <> struct ElementTraits<double> { static constexpr auto type = archive::ElementType::kF64; };
template <class U> struct ElementTraits<Vec3<U>> : ElementTraits<U> {};
template <class U, std::size_t N> struct ElementTraits<std::array<U, N>> : ElementTraits<U> {};

class Archive {
public:
    // Maps `path` and runs the container pass. Throws InputError(path, first problem).
    static Archive open(const std::filesystem::path& path, const ArchiveLimits& limits = {});
    // The same over bytes the caller keeps alive (fuzzing, in-memory tests); `subject` names
    // them in errors.
    static Archive from_bytes(std::span<const std::byte> bytes, std::string subject,
                              const ArchiveLimits& limits = {});

    const std::string& subject() const { return subject_; }
    // The whole file as mapped (or as given): the readable range around every section, which a
    // zero-copy device import may round out to.
    std::span<const std::byte> bytes() const { return bytes_; }
    const archive::ArchiveHeader& header() const { return layout_.header; }
    AxisFrame frame() const;
    std::span<const archive::SectionEntry> sections() const { return layout_.entries; }
    // The first section of `kind` with these ids, if any.
    std::optional<std::size_t> find(SectionKind kind, std::uint32_t frame_id = 0, std::uint32_t field_id = 0) const;

    // The stored bytes of a section, in place (compressed if its codec is zstd). Unverified.
    std::span<const std::byte> stored_bytes(std::size_t index) const;
    // Checks one section's checksum, padding and zstd frame; throws InputError on the first problem.
    void verify_section(std::size_t index) const;
    // verify_section for all, and the padding after the table.
    void verify() const;
    // The section's uncompressed bytes in a buffer, after verify_section's checks.
    std::vector<std::byte> load(std::size_t index) const;

    // A typed view of an uncompressed section in place, after checking the element type, the
    // stride (= sizeof(T)) and the alignment. Does not verify the checksum (see verify_section).
    template <class T>
    std::span<const T> view(std::size_t index) const {
        const archive::SectionEntry& e = entry(index);
        check_view(index, static_cast<std::uint8_t>(ElementTraits<T>::type), sizeof(T), alignof(T), true);
        return {reinterpret_cast<const T*>(bytes_.data() + e.offset), static_cast<std::size_t>(e.count)};
    }
    // The same over a buffer from load(), for compressed sections.
    template <class T>
    std::span<const T> view(std::size_t index, std::span<const std::byte> loaded) const {
        const archive::SectionEntry& e = entry(index);
        check_view(index, static_cast<std::uint8_t>(ElementTraits<T>::type), sizeof(T), alignof(T), false);
        check_loaded(index, loaded, alignof(T));
        return {reinterpret_cast<const T*>(loaded.data()), static_cast<std::size_t>(e.count)};
    }

private:
    Archive() = default;
    static Archive make(Archive archive, const ArchiveLimits& limits);
    const archive::SectionEntry& entry(std::size_t index) const;
    void check_view(std::size_t index, std::uint8_t type, std::size_t size, std::size_t align, bool in_place) const;
    void check_loaded(std::size_t index, std::span<const std::byte> loaded, std::size_t align) const;
    [[noreturn]] void fail(const ValidationReport& report) const;

    MappedFile file_;
    std::span<const std::byte> bytes_;
    std::string subject_;
    ContainerLayout layout_;
    ArchiveLimits limits_;
};

}  // namespace cylacc
