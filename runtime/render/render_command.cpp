#include "runtime/render/render_command.h"

#include <cctype>
#include <cstdlib>
#include <limits>
#include <tuple>

#include "format/common/error.h"
#include "runtime/image/legend.h"
#include "runtime/render/transfer_function.h"

namespace cylacc {
namespace {

const RenderRequest kDefaults;

std::string size_text(std::uint32_t width, std::uint32_t height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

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
        "  cylacc-render rotor.cylacc --sweep --size 128x128 --structures cyl-bvh,cart-grid --out-dir sweep\n"
        "  cylacc-render cavity.cylacc -o u.exr --field U:x --interpolation constant\n"
        "  cylacc-render cavity.cylacc --sweep --field U --interpolations trilinear,constant --out-dir sweep",
    .options =
        {
            option::text("--output", "OUT.exr",
                         "The OpenEXR image to write: linear RGBA, plus per-pixel work counters. A series (--turntable, "
                         "--frame A-B) writes OUT_0000.exr, OUT_0001.exr, ... and PNGs named alike.")
                .with_alias("-o"),
            option::text("--png", "OUT.png",
                         "Also write an 8-bit sRGB preview over black, with a colour legend below the picture: the "
                         "field, frame and time, the transfer function's colour bar and the mapped range."),
            option::flag("--legend", "Draw the legend on the PNG preview (the default with --png)."),
            option::flag("--no-legend", "Leave the legend off the PNG preview: the picture alone."),
            option::text("--font", "FILE", "The TrueType font of the legend's text.").with_default(kDefaultFontPath),
            option::choice("--structure", "The acceleration structure samples are located through.",
                           choice_names(kAllStructures, structure_name))
                .with_default_text("the best stored (cyl-bvh first)"),
            option::text("--field", "NAME[:PART]",
                         "The field to render; a vector's PART: magnitude (its default), x, y, z, or its radial, "
                         "tangential or axial component in the archive's axis frame; a tensor's xx ... zz.")
                .with_default_text("the archive's first"),
            option::text("--frame", "K|A-B",
                         "The frame (time step) to render; A-B renders frames A to B into numbered images.")
                .with_default_text("the field's first stored frame"),
            option::integer("--turntable", "N",
                            "Render N views around the axis (azimuth from the --camera orbit's, or the default, in "
                            "steps of 360/N degrees) into numbered images.",
                            1, 3600),
            option::text("--size", "WxH", "Image size in pixels.").with_default(size_text(kDefaults.settings.width, kDefaults.settings.height)),
            option::number("--step", "D", "Sampling distance along rays, in the mesh's units.", NumberSign::positive)
                .with_default_text("part diagonal / 512"),
            option::text("--camera", "SPEC",
                         "eye=x,y,z[:target=x,y,z][:up=x,y,z][:fov=deg] or azimuth=deg:elevation=deg[:distance=d]")
                .with_default_text("azimuth=30:elevation=25, framing the part"),
            option::text("--tf", "NAME|FILE", "Transfer function: viridis, inferno, coolwarm, grayscale, or a JSON file (cylacc's or a ParaView colour map export).")
                .with_default(kDefaults.tf),
            option::choice("--opacity", "Opacity preset replacing the transfer function's: ramp, flat, bands "
                                        "(isosurface-like peaks), high, low (only the extremes).",
                           opacity_preset_names())
                .with_default_text("the transfer function's (built-in maps: ramp)"),
            option::text("--range", "LO,HI", "Field values mapped to the ends of the transfer function.")
                .with_default_text("the frame's min and max"),
            option::choice("--device", "Vulkan device or the CPU reference renderer.", choice_names(kDevices, device_name))
                .with_default(device_name(kDefaults.device)),
            option::text("--gpu", "NAME", "Use the Vulkan device whose name contains NAME.").with_default_text("the best device"),
            option::choice("--interpolation",
                           "Trilinear, or the paper's inverse distance weighting; a cell field is averaged to the "
                           "vertices first (ParaView's Cell Data to Point Data). constant: a cell field's value in "
                           "the located cell, piecewise constant as the solver holds it.",
                           choice_names(kInterpolations, interpolation_name))
                .with_default(interpolation_name(kDefaults.settings.interpolation)),
            option::flag("--shading",
                         "Light each sample by a headlight on the field's gradient (the trilinear interpolant's "
                         "derivative in its cell), so that surfaces of the field show their shape."),
            option::flag("--no-early-termination", "March every ray to the end (counters then depend only on the view)."),
            option::flag("--no-counters", "Leave the per-pixel counter channels out of the EXR."),
            option::flag("--no-coherence",
                         "Ask the structure for every sample instead of walking from the ray's previous cell across the "
                         "archive's cell_neighbours (same image, more work). With --sweep: sweep only that way, "
                         "instead of both."),
            option::flag("--validation", "Run with the Khronos validation layer and report its messages."),
            option::threads("Threads of the CPU renderer; 0 = all.", kDefaults.threads),
            option::flag("--stats", "Print the device, load path, timings and the paper's counters."),
            option::text("--compare", "REF.exr",
                         "Compare the image with an earlier render of the same size: RMSE, largest error and "
                         "PSNR over R, G, B and A, printed and in --json."),
            option::text("--json", "FILE", "Write the same as JSON (schemas/render-report.schema.json); with --sweep, the sweep report.")
                .with_default_text("with --sweep, OUT-DIR/sweep.json"),
            option::flag("--sweep", "Measure error against run time over sampling distances instead of writing one image."),
            option::number_list("--steps", "LIST", "Sweep: sampling distances.", NumberSign::positive)
                .with_distinct_items()
                .with_default_text("the default step x 4,2,1,0.5"),
            option::choice_list("--structures", "LIST", "Sweep: structures.", choice_names(kAllStructures, structure_name))
                .with_words({"all"})
                .with_distinct_items()
                .with_default_text("all stored"),
            option::choice_list("--interpolations", "LIST", "Sweep: interpolations (trilinear,constant compares a cell field averaged and as stored).", choice_names(kInterpolations, interpolation_name))
                .with_distinct_items()
                .with_default(interpolation_name(kDefaults.settings.interpolation)),
            option::number("--reference-step", "D", "Sweep: the reference render's sampling distance.", NumberSign::positive)
                .with_default_text("finest swept step / 4"),
            option::text("--out-dir", "DIR", "Sweep: where sweep.csv, sweep.json and sweep.svg go.").with_default("."),
        },
    .min_positionals = 1,
    .max_positionals = 1,
};

// A whole number that fits 32 bits, else InputError(option, expected).
std::uint32_t parse_whole_number(const std::string& digits, const char* option, const std::string& expected) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(digits.c_str(), &end, 10);
    if (digits.empty() || !std::isdigit(static_cast<unsigned char>(digits[0])) || end != digits.c_str() + digits.size() ||
        v > std::numeric_limits<std::uint32_t>::max())
        throw InputError(option, expected);
    return static_cast<std::uint32_t>(v);
}

// "WxH" as two integers; what sizes a renderer accepts is the render settings' check.
std::pair<std::uint32_t, std::uint32_t> parse_size(const std::string& text) {
    const auto side = [&](const std::string& digits) {
        return parse_whole_number(digits, "--size", "expected WxH, two whole numbers of pixels, got '" + text + "'");
    };
    const std::size_t x = text.find('x');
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

}  // namespace

const ToolSpec& render_tool_spec() { return kRender; }

std::pair<std::uint32_t, std::uint32_t> parse_frames(const std::string& text) {
    const auto number = [&](const std::string& digits) {
        return parse_whole_number(digits, "--frame", "expected a frame K or a range A-B of whole numbers, got '" + text + "'");
    };
    const std::size_t dash = text.find('-');
    if (dash == std::string::npos) return {number(text), number(text)};
    const std::uint32_t first = number(text.substr(0, dash)), last = number(text.substr(dash + 1));
    if (first > last) throw InputError("--frame", "the range " + text + " runs backwards");
    return {first, last};
}

RenderRequest make_render_request(const ParsedArgs& args) {
    RenderRequest r;
    if (args.has("--structure")) r.structure = named_value(args.text("--structure"), kAllStructures, structure_name);
    r.field = args.optional_value("--field");
    if (args.has("--frame")) r.frame = parse_frames(args.text("--frame")).first;
    std::tie(r.settings.width, r.settings.height) = parse_size(args.text("--size"));
    if (args.has("--step")) r.settings.step = args.number("--step");
    if (args.has("--camera")) r.camera = parse_camera_option(args.text("--camera"));
    r.tf = args.text("--tf");
    r.opacity = args.optional_value("--opacity");
    if (args.has("--range")) r.range = parse_range(args.text("--range"));
    r.device = named_value(args.text("--device"), kDevices, device_name);
    r.settings.interpolation = named_value(args.text("--interpolation"), kInterpolations, interpolation_name);
    if (args.has("--no-early-termination")) r.settings.termination_alpha = 2.0;
    r.settings.counters = !args.has("--no-counters");
    r.settings.coherent = !args.has("--no-coherence");
    r.settings.shading = args.has("--shading");
    r.validation = args.has("--validation");
    r.gpu_name = args.value("--gpu");
    r.threads = args.integer<unsigned>("--threads");
    return r;
}

}  // namespace cylacc
