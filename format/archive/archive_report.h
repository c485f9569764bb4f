#pragma once
// The result of validating an archive: findings with stable codes, from any pass (container and
// sections here; content, exact bounds and oracles elsewhere). cylacc-validate prints it as text
// or as JSON (schemas/validate-report.schema.json) and exits non-zero when it holds an error.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace cylacc {

enum class Severity : std::uint8_t { kInfo, kWarning, kError };
std::string_view severity_name(Severity severity);

// The passes' names, as findings and reports carry them, in the order cylacc-validate runs them.
namespace pass {
inline constexpr std::string_view kContainer = "container";
inline constexpr std::string_view kSections = "sections";
inline constexpr std::string_view kContent = "content";
inline constexpr std::string_view kExact = "exact";
inline constexpr std::string_view kOracle = "oracle";
}  // namespace pass

struct Finding {
    std::string code;                      // stable, e.g. "S003"; listed in the pass's spec
    Severity severity = Severity::kError;
    std::string pass;                      // "container", "sections", "content", ...
    std::string message;                   // names the section and the numbers involved
    std::optional<std::uint64_t> section;  // index in the section table, if about one section
    friend bool operator==(const Finding&, const Finding&) = default;
};

// One row of a pass's code table (each table is schemas/ARCHIVE.md's, in its order).
struct FindingCode {
    std::string_view code;
    Severity severity;
    std::string_view pass;
    std::string_view summary;
};

class ValidationReport {
public:
    explicit ValidationReport(std::string subject = {}) : subject_(std::move(subject)) {}

    void add(Finding finding) { findings_.push_back(std::move(finding)); }
    void mark_pass(std::string pass) { passes_.push_back(std::move(pass)); }

    bool ok() const { return count(Severity::kError) == 0; }
    std::size_t count(Severity severity) const;
    bool has(std::string_view code) const;
    const Finding* first_error() const;

    const std::string& subject() const { return subject_; }
    const std::vector<std::string>& passes() const { return passes_; }
    const std::vector<Finding>& findings() const { return findings_; }

    // One line per finding, "error S003 section 2: ...", then a summary line.
    std::string to_text() const;
    nlohmann::json to_json() const;

private:
    std::string subject_;
    std::vector<std::string> passes_;
    std::vector<Finding> findings_;
};

// Adds findings of the codes of one pass's table (`codes` returns it), with the severity and pass
// of their rows. Each pass has one, add_content_finding for instance. Aborts on a code the table
// lacks: every code a check reports is in its pass's table, so that is a bug.
struct FindingReporter {
    std::span<const FindingCode> (*codes)();
    void operator()(ValidationReport& report, std::string_view code, std::string message,
                    std::optional<std::uint64_t> section = std::nullopt) const;
};

}  // namespace cylacc
