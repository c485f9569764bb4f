#pragma once
// The finding codes of cylacc-validate's exact-bounds (X0xx) and oracle (O0xx) passes, in the
// order of schemas/ARCHIVE.md's table "Exact and oracle codes". The container (C, S) and
// content (K) codes live with their checks in format/.
#include <span>

#include "format/archive/archive_report.h"
#include "format/archive/archive_validate.h"

namespace cylacc {

std::span<const FindingCode> exact_oracle_finding_codes();

// add_validate_finding(report, "X001", message): a finding of a code from that table.
inline constexpr FindingReporter add_validate_finding{exact_oracle_finding_codes};

}  // namespace cylacc
