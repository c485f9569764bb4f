#include "format/archive/archive_report.h"

#include <algorithm>
#include <cstdlib>

namespace cylacc {

std::string_view severity_name(Severity severity) {
    switch (severity) {
    case Severity::kInfo: return "info";
    case Severity::kWarning: return "warning";
    case Severity::kError: return "error";
    }
    return "error";
}

void FindingReporter::operator()(ValidationReport& report, std::string_view code, std::string message,
                                 std::optional<std::uint64_t> section) const {
    const std::span<const FindingCode> table = codes();
    const auto row = std::find_if(table.begin(), table.end(), [&](const FindingCode& c) { return c.code == code; });
    if (row == table.end()) std::abort();
    report.add({std::string(code), row->severity, std::string(row->pass), std::move(message), section});
}

std::size_t ValidationReport::count(Severity severity) const {
    return static_cast<std::size_t>(std::count_if(findings_.begin(), findings_.end(),
                                                  [&](const Finding& f) { return f.severity == severity; }));
}

bool ValidationReport::has(std::string_view code) const {
    return std::any_of(findings_.begin(), findings_.end(), [&](const Finding& f) { return f.code == code; });
}

const Finding* ValidationReport::first_error() const {
    auto it = std::find_if(findings_.begin(), findings_.end(),
                           [](const Finding& f) { return f.severity == Severity::kError; });
    return it == findings_.end() ? nullptr : &*it;
}

std::string ValidationReport::to_text() const {
    std::string text;
    for (const Finding& f : findings_) {
        text += std::string(severity_name(f.severity)) + " " + f.code + " [" + f.pass + "] " + f.message + "\n";
    }
    text += subject_ + ": " + std::to_string(count(Severity::kError)) + " errors, " +
            std::to_string(count(Severity::kWarning)) + " warnings, " + std::to_string(count(Severity::kInfo)) +
            " notes (" + (ok() ? "valid" : "invalid") + ")\n";
    return text;
}

nlohmann::json ValidationReport::to_json() const {
    nlohmann::json findings = nlohmann::json::array();
    for (const Finding& f : findings_) {
        findings.push_back({{"code", f.code},
                            {"severity", severity_name(f.severity)},
                            {"pass", f.pass},
                            {"section", f.section ? nlohmann::json(*f.section) : nlohmann::json(nullptr)},
                            {"message", f.message}});
    }
    return {{"report", "cylacc-validate"},
            {"report_version", 1},
            {"subject", subject_},
            {"passes", passes_},
            {"ok", ok()},
            {"summary",
             {{"errors", count(Severity::kError)},
              {"warnings", count(Severity::kWarning)},
              {"info", count(Severity::kInfo)}}},
            {"findings", std::move(findings)}};
}

}  // namespace cylacc
