#pragma once
// Pass "oracle" (cylacc-validate --oracle N): N points drawn where point location goes wrong
// (preprocess/oracles/agreement.h) located through every structure of the archive by the CPU
// traversal of format/geometry/locate.h over the archive's own sections, and compared with the Embree
// cell oracle and the ray-parity surface oracle, which share no code with the structures. Each
// locator and the cell oracle are timed on the same points, one thread each.
#include <cstddef>
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "format/archive/archive_report.h"
#include "format/archive/scene_archive.h"
#include "format/archive/structure_kind.h"

namespace cylacc {

struct OraclePassConfig {
    std::size_t points = 20000;
    std::uint64_t seed = 0x5eed;
    std::optional<StructureKind> structure;  // only this one; unset: every structure stored
    unsigned threads = 0;                    // the oracles' batch queries; 0 = all hardware threads
    std::size_t max_listed = 20;             // mismatches listed per structure in the JSON report
};

// Adds O0xx findings; returns the numbers for the JSON report.
nlohmann::json run_oracle_pass(const SceneArchive& scene, const OraclePassConfig& config, ValidationReport& report);

}  // namespace cylacc
