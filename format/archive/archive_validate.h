#pragma once
// Validation of the .cylacc container, in two passes with stable finding codes (the table in
// schemas/ARCHIVE.md, "Validation codes"):
//   container  header and section table only, O(sections): what Archive::open runs before it
//              hands out a single section;
//   sections   each section's stored bytes: checksum, padding, zstd frame; O(file size), run on
//              demand (Archive::verify_section) or by cylacc-validate.
// Later passes (content, exact bounds, oracles) live with the code that knows the content and
// add their findings to the same ValidationReport.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "format/archive/archive_layout.h"
#include "format/archive/archive_report.h"

namespace cylacc {

// Caps that keep a hostile file from costing more than the caller allows.
struct ArchiveLimits {
    // Tables longer than this are refused before one entry is read (1.0 writers use ~30).
    std::uint32_t max_sections = 1u << 16;
    // The largest zstd section decompressed; cold sections are metadata, boundary surfaces and
    // single frames of a field, far below this.
    std::uint64_t max_uncompressed_bytes = std::uint64_t{2} << 30;
};

// The header and table as read, after a container pass that found no error.
struct ContainerLayout {
    archive::ArchiveHeader header{};
    std::vector<archive::SectionEntry> entries;
    std::uint64_t table_end = 0;  // first byte after the table
};

// Every code the container and sections passes can report, in spec order.
std::span<const FindingCode> archive_finding_codes();

// Pass "container". Adds findings to `report`; returns the layout when the header and table
// could be read at all (there may still be errors: check report.ok()).
std::optional<ContainerLayout> check_container(std::span<const std::byte> file, const ArchiveLimits& limits,
                                               ValidationReport& report);

// Pass "sections" for one section of a layout from check_container. When `decoded` is given
// and the section is zstd, the decompressed bytes are left there.
void check_section(std::span<const std::byte> file, const ContainerLayout& layout, std::size_t index,
                   const ArchiveLimits& limits, ValidationReport& report,
                   std::vector<std::byte>* decoded = nullptr);

// Pass "sections" for the padding between the table and the first section.
void check_table_padding(std::span<const std::byte> file, const ContainerLayout& layout, ValidationReport& report);

// Both passes; the sections pass runs only when the container pass found no error.
ValidationReport validate_archive_bytes(std::span<const std::byte> file, std::string subject,
                                        const ArchiveLimits& limits = {});
// Maps the file first; a file that cannot be opened throws InputError.
ValidationReport validate_archive(const std::filesystem::path& path, const ArchiveLimits& limits = {});

// "section 3 (positions)": how messages name a section.
std::string section_label(std::size_t index, std::uint32_t kind);

}  // namespace cylacc
