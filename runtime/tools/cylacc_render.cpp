// cylacc-render: memory-maps a .cylacc archive and ray-casts it.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "format/common/atomic_file.h"
#include "format/common/command_line.h"
#include "format/common/error.h"
#include "format/common/exit_status.h"
#include "format/common/progress.h"
#include "format/archive/scene_archive.h"
#include "runtime/image/exr_reader.h"
#include "runtime/image/image_writers.h"
#include "runtime/render/render_command.h"
#include "runtime/render/render_job.h"
#include "runtime/render/render_sweep.h"

namespace cylacc {
namespace {

SweepConfig make_sweep_config(const ParsedArgs& args) {
    for (const char* option : {"-o", "--png", "--step", "--structure", "--interpolation", "--validation"})
        if (args.has(option))
            throw UsageError(std::string(option) + " does not go with --sweep (it sweeps --steps, --structures "
                                                   "and --interpolations and writes into --out-dir)");
    SweepConfig config;
    config.view = make_render_request(args);
    if (args.has("--steps")) config.steps = args.numbers("--steps");
    if (args.has("--structures") && args.text("--structures") != "all")
        for (const std::string& s : args.list("--structures"))
            config.structures.push_back(named_value(s, kAllStructures, structure_name));
    for (const std::string& s : args.list("--interpolations"))
        config.interpolations.push_back(named_value(s, kInterpolations, interpolation_name));
    if (args.has("--reference-step")) config.reference_step = args.number("--reference-step");
    return config;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    AtomicFile file(path);
    file.write(text.data(), text.size());
    file.commit();
}

int sweep(const ParsedArgs& args) {
    if (args.has("--compare")) throw UsageError("--compare compares one render; the sweep compares each with its reference");
    SweepConfig config = make_sweep_config(args);
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    Progress progress("sweep");
    config.progress = [&](double fraction) { progress.update(fraction); };
    const SweepReport report = run_sweep(archive, config);
    progress.finish();

    const std::filesystem::path dir = args.text("--out-dir");
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError(dir.string(), "cannot create the output directory: " + error.message());
    write_text_file(dir / "sweep.csv", to_csv(report));
    write_text_file(args.has("--json") ? std::filesystem::path(args.text("--json")) : dir / "sweep.json",
                    to_json(report).dump(2) + "\n");
    write_text_file(dir / "sweep.svg", to_svg(report));
    std::cout << to_text(report);
    return kExitOk;
}

int render(const ParsedArgs& args) {
    if (args.has("--sweep")) return sweep(args);
    for (const char* option : {"--steps", "--structures", "--interpolations", "--reference-step", "--out-dir"})
        if (args.has(option)) throw UsageError(std::string(option) + " needs --sweep");
    if (!args.has("-o")) throw UsageError("missing -o OUT.exr");
    const RenderRequest request = make_render_request(args);
    // Mapping is free; the time is the container pass, every section's checksum and the content
    // checks, which read the whole file once.
    const auto open_start = std::chrono::steady_clock::now();
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    const double open_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_start).count();
    // The reference is read before the render, so that a bad one fails at once.
    std::optional<Image> reference;
    if (args.has("--compare")) {
        reference = read_exr_rgba(args.text("--compare"));
        const auto size = [](std::uint32_t w, std::uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); };
        if (reference->width() != request.settings.width || reference->height() != request.settings.height)
            throw InputError(args.text("--compare"), "is " + size(reference->width(), reference->height()) +
                                                         ", the render " +
                                                         size(request.settings.width, request.settings.height));
    }
    RenderOutcome outcome = render_archive(archive, request);
    outcome.archive_open_seconds = open_seconds;
    write_exr(outcome.result.image, args.text("--output"));
    if (args.has("--png")) write_png(outcome.result.image, args.text("--png"));
    nlohmann::json report = to_json(outcome);
    if (reference) {
        const ImageError e = compare_images(outcome.result.image, *reference);
        report["compare"] = {{"reference", args.text("--compare")}, {"rmse", e.rmse}, {"max_error", e.max_error},
                             {"psnr", e.psnr ? nlohmann::json(*e.psnr) : nlohmann::json(nullptr)}};
        std::cout << "compared with " << args.text("--compare") << ": RMSE " << e.rmse << ", max error "
                  << e.max_error << (e.psnr ? ", PSNR " + std::to_string(*e.psnr) + " dB" : ", identical") << "\n";
    }
    if (args.has("--json")) write_text_file(args.text("--json"), report.dump(2) + "\n");
    if (args.has("--stats")) std::cout << to_text(outcome);
    if (outcome.validation_messages) {
        std::cerr << "cylacc-render: error: the validation layer reported " << outcome.validation_messages
                  << " messages\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::render_tool_spec(), argc, argv, cylacc::render); }
