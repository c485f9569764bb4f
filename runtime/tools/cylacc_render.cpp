// cylacc-render: memory-maps a .cylacc archive and ray-casts it.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "format/atomic_file.h"
#include "format/command_line.h"
#include "format/error.h"
#include "format/exit_status.h"
#include "format/progress.h"
#include "format/scene_archive.h"
#include "runtime/image_writers.h"
#include "runtime/render_job.h"
#include "runtime/render_sweep.h"

namespace cylacc {
namespace {

const ToolSpec kRender{
    .name = "cylacc-render",
    .summary = "ray-cast a .cylacc archive on a Vulkan device (or the CPU) into EXR and PNG",
    .usage = "ARCHIVE -o OUT.exr [options]  |  ARCHIVE --sweep [options]",
    .description =
        "Memory-maps the archive, checks it, and renders one field of one frame as a volume: samples\n"
        "evenly spaced along each ray inside the part's bounds, each located in its hexahedron through\n"
        "the chosen acceleration structure, interpolated, mapped through the transfer function and\n"
        "composited front to back. Without options it gives the default view of the part.\n"
        "\n"
        "The GPU path runs on any Vulkan device (Mesa's lavapipe on machines without a GPU). The CPU\n"
        "path (--device cpu) is the double-precision reference the GPU is checked against.\n"
        "Camera coordinates are in the archive's axis frame (the world frame unless baked with --axis).\n"
        "\n"
        "--sweep renders the view over several sampling distances, structures and interpolations,\n"
        "times each render (after one untimed warm-up per structure and interpolation) and compares it\n"
        "with a reference: the double-precision CPU renderer at a much finer step, the same image for\n"
        "every structure. Every render uses one opacity normalisation length, so only the sampling\n"
        "changes. It prints a table and writes sweep.csv, sweep.json (schemas/sweep-report.schema.json)\n"
        "and sweep.svg (RMSE against time, log-log, with the Pareto front marked) into --out-dir.\n"
        "\n"
        "Examples:\n"
        "  cylacc-render rotor.cylacc -o rotor.exr --png rotor.png --stats\n"
        "  cylacc-render rotor.cylacc -o top.exr --camera azimuth=0:elevation=89 --tf coolwarm\n"
        "  cylacc-render rotor.cylacc -o ref.exr --device cpu --structure cyl-grid --json ref.json\n"
        "  cylacc-render rotor.cylacc --sweep --size 128x128 --structures cyl-bvh,cart-grid --out-dir sweep",
    .options =
        {
            {"-o", "OUT.exr", "The OpenEXR image to write: linear RGBA, plus per-pixel work counters."},
            {"--png", "OUT.png", "Also write an 8-bit sRGB preview over black."},
            {"--structure", "NAME", "cart-grid, cyl-grid, cart-bvh or cyl-bvh.", "the best stored (cyl-bvh first)"},
            {"--field", "NAME", "The field to render.", "the archive's first"},
            {"--frame", "K", "The frame (time step) to render.", "the field's first stored frame"},
            {"--size", "WxH", "Image size in pixels.", "512x512"},
            {"--step", "D", "Sampling distance along rays, in the mesh's units.", "part diagonal / 512"},
            {"--camera", "SPEC",
             "eye=x,y,z[:target=x,y,z][:up=x,y,z][:fov=deg] or azimuth=deg:elevation=deg[:distance=d]",
             "azimuth=30:elevation=25, framing the part"},
            {"--tf", "NAME|FILE", "Transfer function: viridis, inferno, coolwarm, grayscale, or a JSON file.", "viridis"},
            {"--range", "LO,HI", "Field values mapped to the ends of the transfer function.", "the frame's min and max"},
            {"--device", "gpu|cpu", "Vulkan device or the CPU reference renderer.", "gpu"},
            {"--gpu", "NAME", "Use the Vulkan device whose name contains NAME.", "the best device"},
            {"--interpolation", "trilinear|idw", "Trilinear, or the paper's inverse distance weighting.", "trilinear"},
            {"--no-early-termination", "", "March every ray to the end (counters then depend only on the view)."},
            {"--no-counters", "", "Leave the per-pixel counter channels out of the EXR."},
            {"--validation", "", "Run with the Khronos validation layer and report its messages."},
            {"--threads", "N", "Threads of the CPU renderer.", "all"},
            {"--stats", "", "Print the device, load path, timings and the paper's counters."},
            {"--json", "FILE",
             "Write the same as JSON (schemas/render-report.schema.json); with --sweep, the sweep report.",
             "with --sweep, OUT-DIR/sweep.json"},
            {"--sweep", "", "Measure error against run time over sampling distances instead of writing one image."},
            {"--steps", "LIST", "Sweep: comma-separated sampling distances.", "the default step x 4,2,1,0.5"},
            {"--structures", "LIST", "Sweep: comma-separated structures, or all.", "all stored"},
            {"--interpolations", "LIST", "Sweep: comma-separated trilinear, idw.", "trilinear"},
            {"--reference-step", "D", "Sweep: the reference render's sampling distance.", "finest swept step / 4"},
            {"--out-dir", "DIR", "Sweep: where sweep.csv, sweep.json and sweep.svg go.", "the current directory"},
        },
    .min_positionals = 1,
    .max_positionals = 1,
};

std::pair<std::uint32_t, std::uint32_t> parse_size(const std::string& text) {
    const std::size_t x = text.find('x');
    char* end = nullptr;
    const auto side = [&](const std::string& s) {
        const long v = std::strtol(s.c_str(), &end, 10);
        if (s.empty() || end != s.c_str() + s.size() || v < 1 || v > 16384)
            throw InputError("--size", "expected WxH with sides in [1, 16384], got '" + text + "'");
        return static_cast<std::uint32_t>(v);
    };
    if (x == std::string::npos) throw InputError("--size", "expected WxH, got '" + text + "'");
    return {side(text.substr(0, x)), side(text.substr(x + 1))};
}

std::pair<double, double> parse_range(const std::string& text) {
    const std::size_t comma = text.find(',');
    char* end = nullptr;
    const auto number = [&](const std::string& s) {
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size()) throw InputError("--range", "expected LO,HI, got '" + text + "'");
        return v;
    };
    if (comma == std::string::npos) throw InputError("--range", "expected LO,HI, got '" + text + "'");
    return {number(text.substr(0, comma)), number(text.substr(comma + 1))};
}

RenderRequest make_request(const ParsedArgs& args) {
    RenderRequest r;
    if (const auto s = args.optional_value("--structure")) {
        r.structure = parse_structure_name(*s);
        if (!r.structure) throw InputError("--structure", "unknown structure '" + *s + "'; expected cart-grid, cyl-grid, cart-bvh or cyl-bvh");
    }
    r.field = args.optional_value("--field");
    if (args.has("--frame")) {
        const long long k = args.integer("--frame", 0);
        if (k < 0 || k > 0xffffffffLL) throw InputError("--frame", "expected a frame number >= 0");
        r.frame = static_cast<std::uint32_t>(k);
    }
    if (args.has("--size")) std::tie(r.width, r.height) = parse_size(args.value("--size"));
    r.step = args.number("--step", 0);
    if (args.has("--step") && !(r.step > 0)) throw InputError("--step", "the sampling distance must be positive, got " + args.value("--step"));
    if (args.has("--camera")) r.camera = parse_camera_option(args.value("--camera"));
    r.tf = args.value("--tf", "viridis");
    if (args.has("--range")) r.range = parse_range(args.value("--range"));
    const std::string device = args.value("--device", "gpu");
    if (device == "cpu") r.device = RenderDevice::cpu;
    else if (device != "gpu") throw InputError("--device", "expected gpu or cpu, got '" + device + "'");
    const std::string interpolation = args.value("--interpolation", "trilinear");
    if (interpolation == "idw") r.interpolation = Interpolation::kInverseDistance;
    else if (interpolation != "trilinear") throw InputError("--interpolation", "expected trilinear or idw, got '" + interpolation + "'");
    if (args.has("--no-early-termination")) r.termination_alpha = 2.0;
    r.counters = !args.has("--no-counters");
    r.validation = args.has("--validation");
    r.gpu_name = args.value("--gpu");
    const long long threads = args.integer("--threads", 0);
    if (threads < 0 || threads > 1024) throw InputError("--threads", "expected 0..1024");
    r.threads = static_cast<unsigned>(threads);
    return r;
}

// A comma-separated list of non-empty items; `option` names it in the error.
std::vector<std::string> parse_list(const ParsedArgs& args, std::string_view option) {
    const std::string text = args.value(option);
    std::vector<std::string> items;
    std::size_t begin = 0;
    while (true) {
        const std::size_t comma = text.find(',', begin);
        items.push_back(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
        if (items.back().empty())
            throw InputError(std::string(option), "expected a comma-separated list without empty items, got '" + text + "'");
        if (comma == std::string::npos) break;
        begin = comma + 1;
    }
    std::vector<std::string> sorted = items;
    std::sort(sorted.begin(), sorted.end());
    if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
        throw InputError(std::string(option), "'" + *twice + "' is listed twice");
    return items;
}

double parse_distance(const std::string& text, const std::string& option) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || !(v > 0))
        throw InputError(option, "expected a positive sampling distance, got '" + text + "'");
    return v;
}

SweepConfig make_sweep_config(const ParsedArgs& args) {
    for (const char* option : {"-o", "--png", "--step", "--structure", "--interpolation", "--validation"})
        if (args.has(option))
            throw UsageError(std::string(option) + " does not go with --sweep (it sweeps --steps, --structures "
                                                   "and --interpolations and writes into --out-dir)");
    SweepConfig config;
    config.view = make_request(args);
    if (args.has("--steps"))
        for (const std::string& s : parse_list(args, "--steps")) config.steps.push_back(parse_distance(s, "--steps"));
    if (args.has("--structures") && args.value("--structures") != "all")
        for (const std::string& s : parse_list(args, "--structures")) {
            const std::optional<StructureKind> k = parse_structure_name(s);
            if (!k) throw InputError("--structures", "unknown structure '" + s + "'; expected cart-grid, cyl-grid, cart-bvh or cyl-bvh");
            config.structures.push_back(*k);
        }
    if (args.has("--interpolations"))
        for (const std::string& s : parse_list(args, "--interpolations")) {
            if (s == "trilinear") config.interpolations.push_back(Interpolation::kTrilinear);
            else if (s == "idw") config.interpolations.push_back(Interpolation::kInverseDistance);
            else throw InputError("--interpolations", "expected trilinear or idw, got '" + s + "'");
        }
    if (args.has("--reference-step")) config.reference_step = parse_distance(args.value("--reference-step"), "--reference-step");
    return config;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    AtomicFile file(path);
    file.write(text.data(), text.size());
    file.commit();
}

int sweep(const ParsedArgs& args) {
    SweepConfig config = make_sweep_config(args);
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    Progress progress("sweep");
    config.progress = [&](double fraction) { progress.update(fraction); };
    const SweepReport report = run_sweep(archive, config);
    progress.finish();

    const std::filesystem::path dir = args.value("--out-dir", ".");
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError(dir.string(), "cannot create the output directory: " + error.message());
    write_text_file(dir / "sweep.csv", to_csv(report));
    write_text_file(args.has("--json") ? std::filesystem::path(args.value("--json")) : dir / "sweep.json",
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
    const RenderRequest request = make_request(args);
    // Mapping is free; the time is the container pass, every section's checksum and the content
    // checks, which read the whole file once.
    const auto open_start = std::chrono::steady_clock::now();
    const SceneArchive archive = SceneArchive::open(args.positionals()[0]);
    const double open_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_start).count();
    RenderOutcome outcome = render_archive(archive, request);
    outcome.archive_open_seconds = open_seconds;
    write_exr(outcome.image, args.value("-o"));
    if (args.has("--png")) write_png(outcome.image, args.value("--png"));
    if (args.has("--json")) {
        const std::string text = to_json(outcome).dump(2) + "\n";
        AtomicFile file(args.value("--json"));
        file.write(text.data(), text.size());
        file.commit();
    }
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

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kRender, argc, argv, cylacc::render); }
