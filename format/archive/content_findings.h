#pragma once
// The findings of pass "content" (codes K0xx, schemas/ARCHIVE.md's table "Content codes"): the
// code table, and the tally through which a check over a whole section reports its failures.
// SceneArchive reports the codes it checks at open; cylacc-validate's deeper content checks
// (preprocess/validate) report the others.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "format/archive/archive_report.h"

namespace cylacc {

// Every code of pass "content", in the order of the table "Content codes".
std::span<const FindingCode> content_finding_codes();

// add_content_finding(report, "K010", message, section): a finding of a code from that table.
inline constexpr FindingReporter add_content_finding{content_finding_codes};

// Counts the failures of one check over a section and reports them, when it goes out of scope,
// as one finding: the first example and how many there were, so that a hostile file cannot
// flood the report.
class FindingTally {
public:
    FindingTally(ValidationReport& report, std::string_view code, std::optional<std::size_t> section)
        : report_(report), code_(code), section_(section) {}
    ~FindingTally() {
        if (count_ == 0) return;
        std::string message = first_;
        if (count_ > 1) message += " (and " + std::to_string(count_ - 1) + " more)";
        add_content_finding(report_, code_, message, section_);
    }
    FindingTally(const FindingTally&) = delete;
    FindingTally& operator=(const FindingTally&) = delete;

    // `describe` builds the message; it runs for the first failure only.
    template <class F>
    void fail(F&& describe) {
        if (count_++ == 0) first_ = describe();
    }
    std::size_t count() const { return count_; }

private:
    ValidationReport& report_;
    std::string_view code_;
    std::optional<std::size_t> section_;
    std::size_t count_ = 0;
    std::string first_;
};

}  // namespace cylacc
