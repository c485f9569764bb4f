// cylacc-render: memory-maps a .cylacc archive and ray-casts it.
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/common/atomic_file.h"
#include "format/common/command_line.h"
#include "format/common/error.h"
#include "format/common/exit_status.h"
#include "format/common/progress.h"
#include "format/archive/scene_archive.h"
#include "runtime/image/exr_reader.h"
#include "runtime/image/image_writers.h"
#include "runtime/image/legend.h"
#include "runtime/render/render_command.h"
#include "runtime/render/render_job.h"
#include "runtime/render/render_legend.h"
#include "runtime/render/render_sweep.h"

namespace cylacc {
namespace {

SweepConfig make_sweep_config(const ParsedArgs& args) {
    for (const char* option : {"-o", "--png", "--legend", "--no-legend", "--font", "--step", "--structure",
                               "--interpolation", "--validation", "--turntable"})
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

// One image of a render: the request and where it goes.
struct SeriesImage {
    RenderRequest request;
    std::filesystem::path exr, png;  // png empty: none
};

// `path` with _NNNN before its extension when the series has more than one image.
std::filesystem::path numbered(const std::filesystem::path& path, std::size_t index, std::size_t count) {
    if (path.empty() || count == 1) return path;
    char digits[16];
    std::snprintf(digits, sizeof digits, "_%04zu", index);
    return path.parent_path() / (path.stem().string() + digits + path.extension().string());
}

// The images --turntable and --frame A-B ask for (one image without them), each a request a
// single render would take.
std::vector<SeriesImage> series_images(const ParsedArgs& args, const RenderRequest& base) {
    std::uint32_t first_frame = 0, last_frame = 0;
    const bool frame_range = args.has("--frame");
    if (frame_range) std::tie(first_frame, last_frame) = parse_frames(args.text("--frame"));
    const std::uint32_t views = args.has("--turntable") ? args.integer<std::uint32_t>("--turntable") : 1;
    if (views > 1 && base.camera.eye)
        throw UsageError("--turntable orbits the axis: give --camera azimuth=...:elevation=..., not eye=...");
    const std::size_t frames = frame_range ? std::size_t{last_frame} - first_frame + 1 : 1;
    std::vector<SeriesImage> images;
    for (std::size_t f = 0; f < frames; ++f)
        for (std::uint32_t v = 0; v < views; ++v) {
            SeriesImage image{base, {}, {}};
            if (frame_range) image.request.frame = static_cast<std::uint32_t>(first_frame + f);
            if (views > 1)
                image.request.camera.azimuth_deg =
                    base.camera.azimuth_deg.value_or(kDefaultAzimuthDeg) + 360.0 * double(v) / double(views);
            images.push_back(std::move(image));
        }
    for (std::size_t i = 0; i < images.size(); ++i) {
        images[i].exr = numbered(args.text("--output"), i, images.size());
        if (args.has("--png")) images[i].png = numbered(args.text("--png"), i, images.size());
    }
    return images;
}

// The legend's font, or none when the PNG goes without a legend (or there is no PNG). Loaded
// before anything renders, so that a missing font is the first and only error.
std::optional<Font> legend_font(const ParsedArgs& args) {
    if (args.has("--legend") && args.has("--no-legend")) throw UsageError("--legend and --no-legend contradict each other");
    for (const char* option : {"--legend", "--font"})
        if (args.has(option) && !args.has("--png"))
            throw UsageError(std::string(option) + " is for the PNG preview: give --png OUT.png");
    std::optional<Font> font;
    if (args.has("--png") && !args.has("--no-legend")) font.emplace(args.text("--font"));
    return font;
}

void write_preview(const RenderOutcome& outcome, const std::optional<Font>& font, const std::filesystem::path& png) {
    PreviewImage preview = srgb_preview(outcome.result.image);
    if (font) preview = with_legend(preview, render_legend(outcome), *font);
    write_png(preview, png);
}

// The image against an earlier render (--compare), printed and as the report's "compare".
nlohmann::json compare_report(const Image& image, const Image& reference, const std::string& path) {
    const ImageError e = compare_images(image, reference);
    std::cout << "compared with " << path << ": RMSE " << e.rmse << ", max error " << e.max_error
              << (e.psnr ? ", PSNR " + std::to_string(*e.psnr) + " dB" : ", identical") << "\n";
    return {{"reference", path}, {"rmse", e.rmse}, {"max_error", e.max_error},
            {"psnr", e.psnr ? nlohmann::json(*e.psnr) : nlohmann::json(nullptr)}};
}

int render(const ParsedArgs& args) {
    if (args.has("--sweep")) return sweep(args);
    for (const char* option : {"--steps", "--structures", "--interpolations", "--reference-step", "--out-dir"})
        if (args.has(option)) throw UsageError(std::string(option) + " needs --sweep");
    if (!args.has("-o")) throw UsageError("missing -o OUT.exr");
    const std::vector<SeriesImage> images = series_images(args, make_render_request(args));
    const std::optional<Font> font = legend_font(args);
    // The reference is read before anything renders, so that a bad one fails at once.
    std::optional<Image> reference;
    if (args.has("--compare")) {
        if (images.size() > 1) throw UsageError("--compare compares one render, not a series");
        const RenderSettings& settings = images.front().request.settings;
        reference = read_exr_rgba(args.text("--compare"));
        const auto size = [](std::uint32_t w, std::uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); };
        if (reference->width() != settings.width || reference->height() != settings.height)
            throw InputError(args.text("--compare"), "is " + size(reference->width(), reference->height()) +
                                                         ", the render " + size(settings.width, settings.height));
    }
    // Mapping is free; the time is the container pass, every section's checksum and the content
    // checks, which read the whole file once.
    const auto open_start = std::chrono::steady_clock::now();
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    const double open_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_start).count();
    // Every frame of a series is checked before the first image is written.
    for (const SeriesImage& image : images) choose_frame(archive, image.request);
    // A series renders every image through one device and upload, as the sweep does.
    std::optional<RenderContext> context;
    if (images.front().request.device == RenderDevice::gpu) context.emplace(archive, vulkan_config(images.front().request));
    Progress progress("render", images.size() > 1 && Progress::stderr_is_terminal());
    nlohmann::json reports = nlohmann::json::array();
    std::uint64_t validation_messages = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
        const SeriesImage& image = images[i];
        RenderOutcome outcome = context ? render_archive(*context, image.request) : render_archive(archive, image.request);
        outcome.archive_open_seconds = open_seconds;
        write_exr(outcome.result.image, image.exr);
        if (!image.png.empty()) write_preview(outcome, font, image.png);
        nlohmann::json report = to_json(outcome);
        if (reference) report["compare"] = compare_report(outcome.result.image, *reference, args.text("--compare"));
        if (images.size() > 1) report["output"] = {{"exr", image.exr.string()}, {"png", image.png.string()}};
        reports.push_back(std::move(report));
        if (args.has("--stats")) std::cout << to_text(outcome);
        validation_messages = outcome.validation_messages;
        progress.update(double(i + 1) / double(images.size()));
    }
    progress.finish();
    if (args.has("--json")) {
        nlohmann::json report = reports.front();
        if (images.size() > 1) {
            double total = 0;
            for (const nlohmann::json& r : reports) total += r["wall_seconds"].get<double>();
            report = {{"images", reports}, {"image_count", reports.size()}, {"total_wall_seconds", total}};
        }
        write_text_file(args.text("--json"), report.dump(2) + "\n");
    }
    if (validation_messages) {
        std::cerr << "cylacc-render: error: the validation layer reported " << validation_messages << " messages\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::render_tool_spec(), argc, argv, cylacc::render); }
