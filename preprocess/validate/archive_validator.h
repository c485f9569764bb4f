#pragma once
// cylacc-validate as a library: the passes in order, each run only when the ones before it
// found no error, their findings in one ValidationReport, their numbers in a JSON object.
//   container  header and table (format/archive/archive_validate.h)
//   sections   checksums, padding, zstd frames of every section
//   content    SceneArchive's checks (format/archive/scene_archive.h), then check_content_deep
//   exact      with `exact`: the stored bounds against CGAL (exact_pass.h)
//   oracle     with `oracle_points` > 0: every structure against the oracles (oracle_pass.h)
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "format/archive/archive_report.h"
#include "format/archive/archive_validate.h"
#include "format/archive/structure_kind.h"

namespace cylacc {

struct ValidateConfig {
    bool container_only = false;     // stop after the container pass (header and table only)
    bool exact = false;
    std::size_t exact_max_cells = 1'000'000;  // beyond: an evenly strided sample of this many
    std::size_t oracle_points = 0;   // 0: no oracle pass
    std::optional<StructureKind> structure;   // oracle pass: only this structure
    std::uint64_t seed = 0x5eed;     // oracle points
    unsigned threads = 0;            // 0: all hardware threads
    ArchiveLimits limits;
};

struct ValidateResult {
    ValidationReport report;
    nlohmann::json details = nlohmann::json::object();  // "seconds" per pass, "sections", "exact", "oracle"

    bool ok() const { return report.ok(); }
    // The report's JSON (schemas/validate-report.schema.json) with "details" added.
    nlohmann::json to_json() const;
    // The report's text, then one line per pass with its time.
    std::string to_text() const;
};

// Throws InputError only when the file cannot be opened at all; everything else is a finding.
ValidateResult validate_scene_archive(const std::filesystem::path& path, const ValidateConfig& config = {});

}  // namespace cylacc
