#include "format/archive/archive_validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <tuple>

#include "format/archive/archive_codec.h"
#include "format/archive/checksum.h"
#include "format/common/mapped_file.h"
#include "format/archive/section_kinds.h"

namespace cylacc {
namespace {

using archive::ArchiveHeader;
using archive::Codec;
using archive::SectionEntry;
using archive::kAlignment;

using pass::kContainer;
using pass::kSections;

// Keep equal to the table "Validation codes" in schemas/ARCHIVE.md (a test compares them).
constexpr std::array kCodes = {
    FindingCode{"C001", Severity::kError, kContainer, "bad magic"},
    FindingCode{"C002", Severity::kError, kContainer, "unsupported major version"},
    FindingCode{"C003", Severity::kError, kContainer, "unknown required feature bits"},
    FindingCode{"C004", Severity::kError, kContainer, "reserved header bytes not zero"},
    FindingCode{"C005", Severity::kError, kContainer, "header checksum mismatch"},
    FindingCode{"C006", Severity::kError, kContainer, "file shorter than the header"},
    FindingCode{"C007", Severity::kInfo, kContainer, "unknown optional feature bits (ignored)"},
    FindingCode{"C008", Severity::kInfo, kContainer, "newer minor version (additions ignored)"},
    FindingCode{"C010", Severity::kError, kContainer, "file size mismatch"},
    FindingCode{"C011", Severity::kError, kContainer, "file size not a multiple of 4096"},
    FindingCode{"C012", Severity::kError, kContainer, "bytes after the last section's padding"},
    FindingCode{"C013", Severity::kError, kSections, "padding after the section table not zero"},
    FindingCode{"C020", Severity::kError, kContainer, "section table offset invalid"},
    FindingCode{"C021", Severity::kError, kContainer, "section table entry size invalid"},
    FindingCode{"C022", Severity::kError, kContainer, "too many sections"},
    FindingCode{"C023", Severity::kError, kContainer, "section table outside the file"},
    FindingCode{"C024", Severity::kError, kContainer, "section table checksum mismatch"},
    FindingCode{"C030", Severity::kError, kContainer, "axis frame not finite and orthonormal"},
    FindingCode{"S001", Severity::kError, kContainer, "unknown required section kind"},
    FindingCode{"S002", Severity::kInfo, kContainer, "unknown optional section kind (ignored)"},
    FindingCode{"S003", Severity::kError, kSections, "section checksum mismatch"},
    FindingCode{"S004", Severity::kError, kContainer, "unknown codec"},
    FindingCode{"S005", Severity::kError, kContainer, "invalid element type or stride"},
    FindingCode{"S006", Severity::kError, kContainer, "sizes disagree (count, stride, stored, uncompressed)"},
    FindingCode{"S007", Severity::kError, kContainer, "section outside the file"},
    FindingCode{"S008", Severity::kError, kContainer, "section offset not a multiple of 4096"},
    FindingCode{"S009", Severity::kError, kContainer, "section overlaps or precedes the one before"},
    FindingCode{"S010", Severity::kError, kContainer, "hole before the section"},
    FindingCode{"S011", Severity::kError, kContainer, "reserved entry bytes not zero"},
    FindingCode{"S012", Severity::kError, kContainer, "unknown section flags"},
    FindingCode{"S013", Severity::kError, kContainer, "storage not allowed for the kind"},
    FindingCode{"S014", Severity::kError, kContainer, "element type or stride differs from the kind"},
    FindingCode{"S015", Severity::kError, kContainer, "duplicate section"},
    FindingCode{"S016", Severity::kError, kContainer, "declared uncompressed size above the cap"},
    FindingCode{"S017", Severity::kError, kSections, "zstd frame invalid or of the wrong size"},
    FindingCode{"S018", Severity::kError, kSections, "padding after the section not zero"},
    FindingCode{"S019", Severity::kError, kContainer, "frame or field id on a kind without them"},
};

constexpr FindingReporter add{archive_finding_codes};

std::string num(std::uint64_t v) { return std::to_string(v); }
std::string hex(std::uint64_t v) {
    char text[24];
    std::snprintf(text, sizeof text, "0x%llx", static_cast<unsigned long long>(v));
    return text;
}

// Saturating: callers only compare the result against the file size.
std::uint64_t align_up(std::uint64_t v) {
    return v > UINT64_MAX - (kAlignment - 1) ? UINT64_MAX : (v + kAlignment - 1) / kAlignment * kAlignment;
}

template <std::size_t N>
bool all_zero(const std::array<std::uint8_t, N>& bytes) {
    return std::all_of(bytes.begin(), bytes.end(), [](std::uint8_t b) { return b == 0; });
}

bool all_zero(std::span<const std::byte> bytes) {
    return std::all_of(bytes.begin(), bytes.end(), [](std::byte b) { return b == std::byte{0}; });
}

// What the damage to a bad magic looks like, for the message.
std::string describe_bad_magic(std::span<const std::byte> file) {
    const auto* b = reinterpret_cast<const unsigned char*>(file.data());
    if (file.size() >= 4 && b[1] == 'C' && b[2] == 'Y' && b[3] == 'L') {
        if (b[0] != 0x89) return "the high bit of the first byte was stripped (7-bit transfer)";
        return "the line-ending bytes were changed (text-mode transfer)";
    }
    return "not a .cylacc archive";
}

void check_axis_frame(const ArchiveHeader& h, ValidationReport& report) {
    const std::array<const std::array<double, 3>*, 3> basis = {&h.axis_e1, &h.axis_e2, &h.axis_e3};
    bool finite = true;
    for (double v : h.axis_origin) finite = finite && std::isfinite(v);
    for (const auto* e : basis)
        for (double v : *e) finite = finite && std::isfinite(v);
    if (!finite) {
        add(report, "C030", "axis frame has a non-finite component");
        return;
    }
    // The frame is stored in double from an orthonormalisation in double: 1e-9 is far above its
    // rounding and far below any real mistake.
    constexpr double kTolerance = 1e-9;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const auto& a = *basis[static_cast<std::size_t>(i)];
            const auto& b = *basis[static_cast<std::size_t>(j)];
            const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            if (std::abs(d - (i == j ? 1.0 : 0.0)) > kTolerance) {
                add(report, "C030", "axis frame e" + std::to_string(i + 1) + "·e" + std::to_string(j + 1) + " = " +
                                        std::to_string(d) + ", not " + (i == j ? "1" : "0"));
                return;
            }
        }
    }
    const auto& e1 = h.axis_e1;
    const auto& e2 = h.axis_e2;
    const auto& e3 = h.axis_e3;
    const double det = e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) - e1[1] * (e2[0] * e3[2] - e2[2] * e3[0]) +
                       e1[2] * (e2[0] * e3[1] - e2[1] * e3[0]);
    if (det < 0) add(report, "C030", "axis frame is left-handed (e1 × e2 = −e3)");
}

// What an entry says about its section's kind: known kind, flags, reserved bytes, codec, element
// type and stride, and the storage its kind allows.
void check_entry_kind(const SectionEntry& e, std::size_t i, const std::string& label, bool check_reserved,
                      ValidationReport& report) {
    const auto kind = find_section_kind(e.kind);
    const bool required = (e.flags & archive::kSectionRequired) != 0;
    if (!kind) {
        if (required)
            add(report, "S001", label + ": required section kind " + hex(e.kind) + " is unknown to this reader", i);
        else
            add(report, "S002", label + ": optional section kind " + hex(e.kind) + " is unknown; ignored", i);
    }
    if (check_reserved && (e.flags & ~archive::kKnownSectionFlags) != 0)
        add(report, "S012", label + ": unknown flag bits " + hex(e.flags & ~archive::kKnownSectionFlags), i);
    if (check_reserved && (e.reserved0 != 0 || !all_zero(e.reserved1)))
        add(report, "S011", label + ": reserved bytes are not zero", i);

    const bool known_codec = e.codec == static_cast<std::uint8_t>(Codec::kNone) ||
                             e.codec == static_cast<std::uint8_t>(Codec::kZstd);
    if (!known_codec) add(report, "S004", label + ": codec " + num(e.codec) + " is unknown", i);
    const bool compressed = e.codec != static_cast<std::uint8_t>(Codec::kNone);

    const std::uint32_t component = archive::element_type_size(e.element_type);
    if (component == 0)
        add(report, "S005", label + ": element type " + num(e.element_type) + " is unknown", i);
    else if (e.stride == 0 || e.stride % component != 0)
        add(report, "S005", label + ": stride " + num(e.stride) + " is not a positive multiple of the " +
                                archive::element_type_name(e.element_type) + " size " + num(component), i);

    if (kind) {
        if (e.element_type != static_cast<std::uint8_t>(kind->element_type) || e.stride != kind->stride)
            add(report, "S014", label + ": element type " + archive::element_type_name(e.element_type) +
                                    " stride " + num(e.stride) + ", the kind requires " +
                                    archive::element_type_name(static_cast<std::uint8_t>(kind->element_type)) +
                                    " stride " + num(kind->stride), i);
        const bool gpu = (e.flags & archive::kSectionGpuBindable) != 0;
        if (kind->storage == SectionStorage::kGpu && (compressed || !gpu))
            add(report, "S013", label + ": must be uncompressed and GPU-bindable", i);
        if (kind->storage == SectionStorage::kCold && gpu)
            add(report, "S013", label + ": a cold kind cannot be GPU-bindable", i);
        if (!kind->per_field_frame && (e.frame_id != 0 || e.field_id != 0))
            add(report, "S019", label + ": frame id " + num(e.frame_id) + " and field id " + num(e.field_id) +
                                    " must be 0 for this kind", i);
    }
    if (compressed && (e.flags & archive::kSectionGpuBindable) != 0)
        add(report, "S013", label + ": a compressed section cannot be GPU-bindable", i);
}

// What an entry says about its section's bytes: sizes that agree, a decompressed size under the
// cap, and a place inside the file on a 4096 boundary.
void check_entry_extent(const SectionEntry& e, std::size_t i, const std::string& label, std::uint64_t file_size,
                        const ArchiveLimits& limits, ValidationReport& report) {
    const bool compressed = e.codec != static_cast<std::uint8_t>(Codec::kNone);
    std::uint64_t bytes = 0;
    if (__builtin_mul_overflow(e.count, std::uint64_t{e.stride}, &bytes))
        add(report, "S006", label + ": count " + num(e.count) + " × stride " + num(e.stride) + " overflows", i);
    else if (bytes != e.uncompressed_size)
        add(report, "S006", label + ": count " + num(e.count) + " × stride " + num(e.stride) + " = " + num(bytes) +
                                " bytes, but the uncompressed size is " + num(e.uncompressed_size), i);
    if (!compressed && e.stored_size != e.uncompressed_size)
        add(report, "S006", label + ": uncompressed section stores " + num(e.stored_size) +
                                " bytes but declares " + num(e.uncompressed_size), i);
    if (compressed && e.uncompressed_size > limits.max_uncompressed_bytes)
        add(report, "S016", label + ": declares " + num(e.uncompressed_size) +
                                " uncompressed bytes, above the cap of " + num(limits.max_uncompressed_bytes), i);

    if (e.offset > file_size)
        add(report, "S007", label + ": offset " + num(e.offset) + " is beyond the end of the file (" +
                                num(file_size) + " bytes)", i);
    else if (e.stored_size > file_size - e.offset)
        add(report, "S007", label + ": stored size " + num(e.stored_size) + " exceeds the file (ends at " +
                                (e.stored_size > UINT64_MAX - e.offset ? std::string("beyond 2^64")
                                                                       : num(e.offset + e.stored_size)) +
                                " of " + num(file_size) + " bytes)", i);
    if (e.offset % kAlignment != 0)
        add(report, "S008", label + ": offset " + num(e.offset) + " is not a multiple of 4096", i);
}

// The per-entry checks that need no payload byte.
void check_entry(const SectionEntry& e, std::size_t i, std::uint64_t file_size, bool check_reserved,
                 const ArchiveLimits& limits, ValidationReport& report) {
    const std::string label = section_label(i, e.kind);
    check_entry_kind(e, i, label, check_reserved, report);
    check_entry_extent(e, i, label, file_size, limits, report);
}

// C006, C001: whether the file can be a .cylacc archive at all.
bool check_magic(std::span<const std::byte> file, ValidationReport& report) {
    const std::uint64_t size = file.size();
    if (size < archive::kMagic.size() ||
        std::memcmp(file.data(), archive::kMagic.data(), archive::kMagic.size()) != 0) {
        if (size < archive::kMagic.size())
            add(report, "C006", "file is " + num(size) + " bytes, shorter than the 256-byte header");
        else
            add(report, "C001", "bad magic: " + describe_bad_magic(file));
        return false;
    }
    if (size < archive::kHeaderSize) {
        add(report, "C006", "file is " + num(size) + " bytes, shorter than the 256-byte header (truncated?)");
        return false;
    }
    return true;
}

// The header of a major version this reader reads: checksum, minor version, feature bits,
// reserved bytes, file size, axis frame. Returns whether reserved bytes and bits must be zero.
bool check_header_fields(std::span<const std::byte> file, const ArchiveHeader& h, ValidationReport& report) {
    const std::uint64_t size = file.size();
    if (checksum64(file.first(archive::kHeaderChecksumOffset)) != h.header_checksum)
        add(report, "C005", "header checksum " + hex(h.header_checksum) + " does not match the header bytes (" +
                                hex(checksum64(file.first(archive::kHeaderChecksumOffset))) + ")");
    // A newer minor may give reserved bytes and bits a meaning; only a reader of the same or a
    // later minor can insist that they are zero.
    const bool check_reserved = h.minor <= archive::kMinorVersion;
    if (!check_reserved)
        add(report, "C008", "minor version " + num(h.minor) + " is newer than this reader's " +
                                num(archive::kMinorVersion) + "; unknown additions are ignored");
    if ((h.required_features & ~archive::kKnownRequiredFeatures) != 0)
        add(report, "C003", "required feature bits " + hex(h.required_features & ~archive::kKnownRequiredFeatures) +
                                " are unknown to this reader");
    if ((h.optional_features & ~archive::kKnownOptionalFeatures) != 0)
        add(report, "C007", "optional feature bits " + hex(h.optional_features & ~archive::kKnownOptionalFeatures) +
                                " are unknown; ignored");
    if (check_reserved && (h.reserved0 != 0 || !all_zero(h.reserved1)))
        add(report, "C004", "reserved header bytes are not zero");
    if (h.file_size != size)
        add(report, "C010", "header records a file size of " + num(h.file_size) + " bytes, the file has " +
                                num(size) + (size < h.file_size ? " (truncated)" : ""));
    if (size % kAlignment != 0)
        add(report, "C011", "file size " + num(size) + " is not a multiple of 4096 (truncated?)");
    check_axis_frame(h, report);
    return check_reserved;
}

// C020, C021, C022: whether the section table can be read where and as the header says.
bool check_table_shape(const ArchiveHeader& h, bool check_reserved, const ArchiveLimits& limits,
                       ValidationReport& report) {
    bool table_readable = true;
    if (h.section_table_offset != archive::kTableOffset) {
        add(report, "C020", "section table offset " + num(h.section_table_offset) + " is not 256");
        table_readable = false;
    }
    const std::uint32_t entry_size = h.section_entry_size;
    const bool entry_size_ok = check_reserved ? entry_size == archive::kEntrySize
                                              : entry_size >= archive::kEntrySize && entry_size % 8 == 0 &&
                                                    entry_size <= kAlignment;
    if (!entry_size_ok) {
        add(report, "C021", "section table entry size " + num(entry_size) + " is invalid (1.0 entries are 96 bytes)");
        table_readable = false;
    }
    if (h.section_count > limits.max_sections) {
        add(report, "C022", "section count " + num(h.section_count) + " exceeds the cap of " + num(limits.max_sections));
        table_readable = false;
    }
    return table_readable;
}

// Reads every entry of `table` into `layout` and checks it alone (check_entry), against the
// section before it (overlap, hole) and against all before it (duplicate); then the bytes after
// the last section.
void check_entries(std::span<const std::byte> file, std::span<const std::byte> table, bool check_reserved,
                   const ArchiveLimits& limits, ContainerLayout& layout, ValidationReport& report) {
    const std::uint64_t size = file.size();
    const std::uint32_t entry_size = layout.header.section_entry_size;
    layout.entries.resize(layout.header.section_count);
    std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> seen;
    std::uint64_t previous_end = layout.table_end;  // within the file: only in-file ends are taken
    std::string previous_name = "the section table";
    for (std::size_t i = 0; i < layout.entries.size(); ++i) {
        SectionEntry& e = layout.entries[i];
        std::memcpy(&e, table.data() + i * entry_size, sizeof e);
        check_entry(e, i, size, check_reserved, limits, report);
        const std::string label = section_label(i, e.kind);
        if (e.offset < previous_end)
            add(report, "S009", label + ": offset " + num(e.offset) + " overlaps " + previous_name + " (ends at " +
                                    num(previous_end) + ")", i);
        else if (e.offset > align_up(previous_end))
            add(report, "S010", label + ": offset " + num(e.offset) + " leaves a hole after " + previous_name +
                                    " (next boundary " + num(align_up(previous_end)) + ")", i);
        if (!seen.insert({e.kind, e.frame_id, e.field_id}).second)
            add(report, "S015", label + ": a section of this kind with frame " + num(e.frame_id) + " and field " +
                                    num(e.field_id) + " comes earlier", i);
        if (e.offset <= size && e.stored_size <= size - e.offset && e.offset + e.stored_size >= previous_end) {
            previous_end = e.offset + e.stored_size;
            previous_name = label;
        }
    }
    if (size > align_up(previous_end) && size % kAlignment == 0)
        add(report, "C012", "file has " + num(size - align_up(previous_end)) + " bytes after the padding of " +
                                previous_name);
}

}  // namespace

std::span<const FindingCode> archive_finding_codes() { return kCodes; }

std::string section_label(std::size_t index, std::uint32_t kind) {
    return "section " + std::to_string(index) + " (" + section_kind_name(kind) + ")";
}

std::optional<ContainerLayout> check_container(std::span<const std::byte> file, const ArchiveLimits& limits,
                                               ValidationReport& report) {
    if (!check_magic(file, report)) return std::nullopt;
    ContainerLayout layout;
    ArchiveHeader& h = layout.header;
    std::memcpy(&h, file.data(), sizeof h);
    if (h.major != archive::kMajorVersion) {
        add(report, "C002", "major version " + num(h.major) + " is not supported (this reader reads " +
                                num(archive::kMajorVersion) + ".x)");
        return std::nullopt;
    }
    const bool check_reserved = check_header_fields(file, h, report);
    if (!check_table_shape(h, check_reserved, limits, report)) return std::nullopt;

    // Both factors are capped above, so the product cannot overflow 64 bits.
    const std::uint64_t table_bytes = std::uint64_t{h.section_count} * h.section_entry_size;
    layout.table_end = archive::kTableOffset + table_bytes;
    if (layout.table_end > file.size()) {
        add(report, "C023", "section table of " + num(h.section_count) + " entries ends at " + num(layout.table_end) +
                                ", beyond the end of the file (" + num(file.size()) + " bytes)");
        return std::nullopt;
    }
    const auto table = file.subspan(archive::kTableOffset, table_bytes);
    if (checksum64(table) != h.table_checksum)
        add(report, "C024", "section table checksum " + hex(h.table_checksum) + " does not match the table (" +
                                hex(checksum64(table)) + ")");
    check_entries(file, table, check_reserved, limits, layout, report);
    return layout;
}

void check_section(std::span<const std::byte> file, const ContainerLayout& layout, std::size_t index,
                   const ArchiveLimits& limits, ValidationReport& report, std::vector<std::byte>* decoded) {
    const SectionEntry& e = layout.entries.at(index);
    const std::string label = section_label(index, e.kind);
    // check_container reported these already; a caller that goes on regardless still gets no
    // out-of-range read.
    if (e.offset > file.size() || e.stored_size > file.size() - e.offset) return;
    const auto stored = file.subspan(e.offset, e.stored_size);
    const std::uint64_t sum = checksum64(stored);
    if (sum != e.checksum) {
        add(report, "S003", label + ": checksum " + hex(sum) + " of the stored bytes does not match the table (" +
                                hex(e.checksum) + ")", index);
        return;
    }
    const std::uint64_t end = e.offset + e.stored_size;
    const std::uint64_t padding_end = std::min<std::uint64_t>(align_up(end), file.size());
    if (!all_zero(file.subspan(end, padding_end - end)))
        add(report, "S018", label + ": padding bytes " + num(end) + ".." + num(padding_end) + " are not zero", index);
    if (e.codec == static_cast<std::uint8_t>(Codec::kZstd) && e.uncompressed_size <= limits.max_uncompressed_bytes) {
        std::vector<std::byte> scratch;
        std::vector<std::byte>& out = decoded != nullptr ? *decoded : scratch;
        const std::string problem = zstd_decompress_exact(stored, e.uncompressed_size, out);
        if (!problem.empty()) add(report, "S017", label + ": " + problem, index);
    }
}

void check_table_padding(std::span<const std::byte> file, const ContainerLayout& layout, ValidationReport& report) {
    const std::uint64_t end = std::min<std::uint64_t>(align_up(layout.table_end), file.size());
    if (layout.table_end <= end && !all_zero(file.subspan(layout.table_end, end - layout.table_end)))
        add(report, "C013", "padding bytes " + num(layout.table_end) + ".." + num(end) + " after the table are not zero");
}

ValidationReport validate_archive_bytes(std::span<const std::byte> file, std::string subject,
                                        const ArchiveLimits& limits) {
    ValidationReport report(std::move(subject));
    report.mark_pass(std::string(kContainer));
    const auto layout = check_container(file, limits, report);
    if (!layout || !report.ok()) return report;
    report.mark_pass(std::string(kSections));
    check_table_padding(file, *layout, report);
    for (std::size_t i = 0; i < layout->entries.size(); ++i) check_section(file, *layout, i, limits, report);
    return report;
}

ValidationReport validate_archive(const std::filesystem::path& path, const ArchiveLimits& limits) {
    const MappedFile file(path);
    return validate_archive_bytes(file.bytes(), path.string(), limits);
}

}  // namespace cylacc
