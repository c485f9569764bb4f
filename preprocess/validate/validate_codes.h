#pragma once
// The finding codes of cylacc-validate's exact-bounds (X0xx) and oracle (O0xx) passes, in the
// order of schemas/ARCHIVE.md's table "Exact and oracle codes". The container (C, S) and
// content (K) codes live with their checks in format/.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "format/archive_report.h"
#include "format/archive_validate.h"

namespace cylacc {

std::span<const FindingCode> exact_oracle_finding_codes();

// Adds a finding of a code from exact_oracle_finding_codes() (aborts on an unknown code: a bug).
void add_validate_finding(ValidationReport& report, std::string_view code, std::string message,
                          std::optional<std::uint64_t> section = std::nullopt);

}  // namespace cylacc
