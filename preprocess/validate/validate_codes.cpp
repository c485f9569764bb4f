#include "preprocess/validate/validate_codes.h"

#include <array>

namespace cylacc {

std::span<const FindingCode> exact_oracle_finding_codes() {
    using pass::kExact;
    using pass::kOracle;
    // Keep equal to the table "Exact and oracle codes" in schemas/ARCHIVE.md (tests/validate
    // compares them).
    static constexpr std::array kCodes = {
        FindingCode{"X001", Severity::kError, kExact, "stored bounds fail to contain the exact bounds"},
        FindingCode{"X002", Severity::kInfo, kExact, "exact check ran on a sample of the cells"},
        FindingCode{"X003", Severity::kInfo, kExact, "exact check summary"},
        FindingCode{"X004", Severity::kWarning, kExact, "cells not certified valid stored without the inverted flag"},
        FindingCode{"X005", Severity::kInfo, kExact, "corner directions too close to a stored angle to decide"},
        FindingCode{"O001", Severity::kError, kOracle, "structure disagrees with the cell oracle"},
        FindingCode{"O002", Severity::kError, kOracle, "structure disagrees with the surface oracle"},
        FindingCode{"O003", Severity::kWarning, kOracle, "the two oracles disagree"},
        FindingCode{"O004", Severity::kInfo, kOracle, "agreement and throughput of a structure"},
        FindingCode{"O005", Severity::kWarning, kOracle, "boundary surface not closed: surface oracle unreliable"},
        FindingCode{"O006", Severity::kError, kOracle, "requested structure not in the archive"},
        FindingCode{"O007", Severity::kInfo, kOracle, "no structure to check"},
    };
    return kCodes;
}

}  // namespace cylacc
