#pragma once
// The result of validating an archive: findings with stable codes, from any pass (container and
// sections here; content, exact bounds and oracles elsewhere). cylacc-validate prints it as text
// or as JSON (schemas/validate-report.schema.json) and exits non-zero when it holds an error.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace cylacc {

enum class Severity : std::uint8_t { kInfo, kWarning, kError };
std::string_view severity_name(Severity severity);

struct Finding {
    std::string code;                      // stable, e.g. "S003"; listed in the pass's spec
    Severity severity = Severity::kError;
    std::string pass;                      // "container", "sections", "content", ...
    std::string message;                   // names the section and the numbers involved
    std::optional<std::uint64_t> section;  // index in the section table, if about one section
    friend bool operator==(const Finding&, const Finding&) = default;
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

}  // namespace cylacc
