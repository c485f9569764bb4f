#include "preprocess/validate/archive_validator.h"

#include <chrono>
#include <sstream>

#include "format/archive/archive_reader.h"
#include "format/common/error.h"
#include "format/common/mapped_file.h"
#include "format/archive/scene_archive.h"
#include "preprocess/validate/content_pass.h"
#include "preprocess/validate/exact_pass.h"
#include "preprocess/validate/oracle_pass.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

nlohmann::json ValidateResult::to_json() const {
    nlohmann::json j = report.to_json();
    j["details"] = details;
    return j;
}

std::string ValidateResult::to_text() const {
    std::ostringstream s;
    s << report.to_text();
    for (const std::string& pass : report.passes())
        if (details.contains("seconds") && details["seconds"].contains(pass))
            s << "  pass " << pass << ": " << details["seconds"][pass].get<double>() << " s\n";
    return s.str();
}

ValidateResult validate_scene_archive(const std::filesystem::path& path, const ValidateConfig& config) {
    ValidateResult result{ValidationReport(path.string()), nlohmann::json::object()};
    ValidationReport& report = result.report;
    nlohmann::json& seconds = result.details["seconds"] = nlohmann::json::object();

    const MappedFile file(path);
    const std::span<const std::byte> bytes = file.bytes();
    auto t = Clock::now();
    report.mark_pass("container");
    const auto layout = check_container(bytes, config.limits, report);
    seconds["container"] = since(t);
    if (layout) result.details["sections"] = layout->entries.size();
    if (!layout || !report.ok() || config.container_only) return result;

    t = Clock::now();
    report.mark_pass("sections");
    check_table_padding(bytes, *layout, report);
    for (std::size_t i = 0; i < layout->entries.size(); ++i) check_section(bytes, *layout, i, config.limits, report);
    seconds["sections"] = since(t);
    if (!report.ok()) return result;

    t = Clock::now();
    report.mark_pass("content");
    std::optional<SceneArchive> scene =
        SceneArchive::check(Archive::from_bytes(bytes, path.string(), config.limits), report);
    std::vector<CellBounds<float>> recomputed;
    if (scene) recomputed = check_content_deep(*scene, report, config.threads);
    seconds["content"] = since(t);
    if (!scene || !report.ok()) return result;

    if (config.exact) {
        t = Clock::now();
        report.mark_pass("exact");
        const std::vector<CellBounds<float>> stored = stored_cell_bounds(*scene, recomputed);
        result.details["exact"] = run_exact_pass(scene->mesh(), stored, {config.exact_max_cells}, report);
        seconds["exact"] = since(t);
    }
    if (config.oracle_points != 0) {
        t = Clock::now();
        report.mark_pass("oracle");
        OraclePassConfig oracle;
        oracle.points = config.oracle_points;
        oracle.seed = config.seed;
        oracle.structure = config.structure;
        oracle.threads = config.threads;
        result.details["oracle"] = run_oracle_pass(*scene, oracle, report);
        seconds["oracle"] = since(t);
    }
    return result;
}

}  // namespace cylacc
