#include "runtime/render/render_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "format/common/error.h"
#include "format/geometry/hex_predicate.h"
#include "format/geometry/locate.h"
#include "runtime/vulkan/vulkan_context.h"

namespace cylacc {
namespace {

// The field spec a request renders (format/archive/field_spec.h): --field, or the archive's
// first field as a whole (a vector's magnitude).
FieldSpec choose_field_spec(const SceneArchive& archive, const std::optional<std::string>& requested) {
    const auto& fields = archive.fields();
    if (fields.empty())
        throw InputError(archive.subject(), "the archive holds no field to render (bake it with --fields)");
    if (!requested) return FieldSpec{fields.front().name, FieldPart::kDefault, 0, {}};
    return resolve_field_spec(archive, *requested);
}

const FieldNameEntry& choose_field(const SceneArchive& archive, const std::optional<std::string>& requested) {
    return archive.field(choose_field_spec(archive, requested).name);
}

std::uint32_t choose_frame(const FieldNameEntry& field, const std::optional<std::uint32_t>& requested) {
    if (field.frames.empty()) throw InputError("--field", "field '" + field.name + "' has no stored frame");
    if (!requested) return field.frames.front().id;
    for (const FieldFrame& f : field.frames)
        if (f.id == *requested) return f.id;
    // List the stored frames as ranges, "0-79" or "0,10,20-29".
    std::string ids;
    for (std::size_t i = 0; i < field.frames.size();) {
        std::size_t j = i;
        while (j + 1 < field.frames.size() && field.frames[j + 1].id == field.frames[j].id + 1) ++j;
        ids += (ids.empty() ? "" : ",") + std::to_string(field.frames[i].id);
        if (j > i) ids += "-" + std::to_string(field.frames[j].id);
        i = j + 1;
    }
    throw InputError("--frame", "field '" + field.name + "' has no frame " + std::to_string(*requested) +
                                    "; stored frames: " + ids);
}

std::pair<double, double> value_range(std::span<const float> values) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (float v : values)
        if (std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    if (!(lo <= hi)) return {0.0, 1.0};
    return {lo, hi};
}

void check_request(const RenderRequest& r) {
    check_render_settings(r.settings);
    if (r.range && !(std::isfinite(r.range->first) && std::isfinite(r.range->second) && r.range->first < r.range->second))
        throw InputError("--range", "expected two finite numbers lo < hi");
}

// The CPU reference path's sample: the structure finds the cell exactly as the GPU does (float32
// positions and bounds, format/geometry/locate.h), then the parametric coordinates are recomputed in
// double on that cell and the field interpolated in double.
// With `neighbours` (empty: none) each sample walks from the ray's hint first (locate_hinted).
// In a periodic archive the sample is folded into the stored sector as the shader folds it
// (locate_periodic, in float), and the double recomputation takes the point turned back by its
// copy's angle in double; a gradient is turned forward again, and so is a world vector component
// (SampledField's turn parts).
SampleFunction cpu_sample_function(const SceneArchive& archive, StructureKind kind, const SampledField& field,
                                   Interpolation interpolation, std::span<const std::uint32_t> neighbours) {
    const CellMeshView mesh = archive.mesh();
    const std::optional<GridView> grid = archive.grid(kind);
    const std::optional<BvhView> bvh = archive.bvh(kind);
    const std::span<const PeriodicTurn> turns = archive.periodic_turns();
    const std::vector<ExactTurn> exact = make_exact_turns(static_cast<std::uint32_t>(turns.size()));
    const std::span<const float> values = field.values();
    const std::span<const float> cos_part = field.turn_cos_part, sin_part = field.turn_sin_part;
    return [mesh, grid, bvh, turns, exact, values, cos_part, sin_part, interpolation, neighbours](
               const Vec3d& p_copy, SampleCounters& counters) -> std::optional<double> {
        LocateCounters work;
        const Vec3f pf{float(p_copy.x), float(p_copy.y), float(p_copy.z)};
        const PeriodicCell hint{counters.hint, counters.hint_copy};
        const PeriodicCell found = grid ? locate_periodic(*grid, mesh, turns, neighbours, pf, hint, work)
                                        : locate_periodic(*bvh, mesh, turns, neighbours, pf, hint, work);
        const std::uint32_t cell = found.cell;
        counters.hint = cell;
        counters.hint_copy = found.copy;
        counters.add(work);
        if (cell == kNoCell) return std::nullopt;
        const bool periodic = !exact.empty();
        const ExactTurn turn = periodic ? exact[found.copy] : ExactTurn{};
        const Vec3d p = periodic ? periodic_unturn(p_copy, turn) : p_copy;
        const Vec3f pf_sector = periodic ? periodic_unturn(pf, turns[found.copy]) : pf;
        // copy k's value of one stored slot: the sector's, or a world component turned with the copy
        const auto value_at = [&](std::size_t i) {
            double v = values[i];
            if (!cos_part.empty()) v += (turn.cos_turn - 1) * double(cos_part[i]) + turn.sin_turn * double(sin_part[i]);
            return v;
        };
        const Hex& hex = mesh.hexes[cell];
        // A piecewise-constant cell field: the cell's value, and no gradient inside the cell.
        if (interpolation == Interpolation::kCellConstant) {
            if (counters.gradient_wanted) counters.gradient = {0, 0, 0};
            return value_at(cell);
        }
        const std::array<Vec3d, 8> corners = stored_corners(mesh, cell);  // hi + lo for a cell in double
        std::array<double, 8> corner_values;
        for (int k = 0; k < 8; ++k) corner_values[k] = value_at(hex[k]);
        if (interpolation == Interpolation::kInverseDistance && !counters.gradient_wanted)
            return interpolate_inverse_distance(corners, corner_values, p);
        HexLocation<double> loc = locate_in_hex(corners, p);
        if (!loc.converged) {
            // The structure's predicate accepted p; take its coordinates rather than drop the sample.
            LocateCounters unused;
            const std::optional<HexLocation<float>> lf = locate_test_cell_at(mesh, cell, pf_sector, unused);
            if (lf) loc.uvw = {lf->uvw.x, lf->uvw.y, lf->uvw.z};
        }
        for (int a = 0; a < 3; ++a) loc.uvw[a] = std::clamp(loc.uvw[a], 0.0, 1.0);
        if (counters.gradient_wanted) {
            counters.gradient = trilinear_gradient(corners, corner_values, loc.uvw);
            if (periodic) counters.gradient = periodic_turn(counters.gradient, turn);
        }
        // Shading takes the trilinear gradient whatever the interpolation (the shader does too).
        if (interpolation == Interpolation::kInverseDistance) return interpolate_inverse_distance(corners, corner_values, p);
        return interpolate_trilinear(corner_values, loc.uvw);
    };
}

// A request with every default resolved: the outcome's what-was-rendered part, the field frame's
// values (the transfer function with its range is the outcome's).
struct ResolvedRender {
    RenderOutcome outcome;
    SampledField sampled;  // the values: the archive's, or evaluated from a field spec
    std::span<const float> values() const { return sampled.values(); }
};

ResolvedRender resolve(const SceneArchive& archive, const RenderRequest& request) {
    check_request(request);
    ResolvedRender r;
    RenderOutcome& out = r.outcome;
    out.structure = choose_structure(archive, request.structure);
    const FieldSpec spec = choose_field_spec(archive, request.field);
    const FieldNameEntry& field = archive.field(spec.name);
    out.field = request.field ? *request.field : field.name;
    out.frame = choose_frame(field, request.frame);
    const bool timed = std::any_of(field.frames.begin(), field.frames.end(),
                                   [](const FieldFrame& f) { return f.time != double(f.id); });
    for (const FieldFrame& f : field.frames)
        if (timed && f.id == out.frame) out.frame_time = f.time;
    r.sampled = sample_field(archive, field, spec, out.frame, request.settings.interpolation);
    out.range = request.range ? *request.range : value_range(r.values());

    out.tf = transfer_function_from_option(request.tf);
    if (request.opacity) out.tf.opacity = opacity_preset(*request.opacity);
    if (request.range || !out.tf.has_range) out.tf.set_range(out.range.first, out.range.second);
    out.range = {out.tf.lo, out.tf.hi};

    out.part_bounds = part_bounds(archive);
    out.camera = resolve_camera(request.camera, out.part_bounds,
                                double(request.settings.width) / double(request.settings.height),
                                // a periodic sector's vertices are not the wheel's: framed by its box
                                archive.periodic_turns().empty() ? archive.mesh().positions : std::span<const Vec3f>{});
    return r;
}

RenderOutcome render_on_cpu(const SceneArchive& archive, const RenderRequest& request, ResolvedRender r) {
    RenderOutcome& out = r.outcome;
    const CpuRenderConfig config{request.settings, request.threads, RenderPrecision::kDouble};
    const unsigned threads = request.threads ? request.threads : std::max(1u, std::thread::hardware_concurrency());
    out.result.device = "cpu reference (double precision), " + std::to_string(threads) + " threads";
    const std::span<const std::uint32_t> neighbours =
        request.settings.coherent ? archive.cell_neighbours() : std::span<const std::uint32_t>{};
    out.result.image = render_cpu(out.camera, out.part_bounds, out.tf,
                                  cpu_sample_function(archive, out.structure, r.sampled, request.settings.interpolation,
                                                      neighbours),
                                  config, &out.result.stats.frame);
    out.result.stats.frame.coherent = !neighbours.empty();
    out.result.wall_seconds = out.result.stats.frame.seconds;
    return std::move(out);
}

RenderOutcome render_on_gpu(RenderContext& context, const RenderRequest& request, ResolvedRender r) {
    RenderOutcome& out = r.outcome;
    GpuRenderConfig config;
    config.settings = request.settings;
    out.result = context.render(out.structure, out.field, out.frame, out.part_bounds, out.camera, out.tf, config);
    out.validation_messages = context.vulkan().validation_message_count();
    return std::move(out);
}

}  // namespace

std::uint32_t choose_frame(const SceneArchive& archive, const RenderRequest& request) {
    return choose_frame(choose_field(archive, request.field), request.frame);
}

AabbD part_bounds(const SceneArchive& archive) {
    const AabbD sector = part_bounds(archive.mesh());
    if (archive.periodic_turns().empty()) return sector;
    // The whole wheel: every copy lies within the largest radius of the sector's vertices, between
    // its lowest and highest h; the box of that cylinder holds them all.
    double r_max = 0;
    for (const Vec3f& p : archive.mesh().positions) r_max = std::max(r_max, std::hypot(double(p.x), double(p.y)));
    return {{-r_max, -r_max, sector.lo.z}, {r_max, r_max, sector.hi.z}};
}

AabbD part_bounds(const CellMeshView& mesh) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    AabbD box{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
    for (const Vec3f& p : mesh.positions)
        for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::min(box.lo[a], double(p[a]));
            box.hi[a] = std::max(box.hi[a], double(p[a]));
        }
    return box;
}

VulkanContext::Config vulkan_config(const RenderRequest& request) {
    VulkanContext::Config config;
    config.validation = request.validation;
    config.device_name = request.gpu_name;
    return config;
}

RenderOutcome render_archive(const SceneArchive& archive, const RenderRequest& request) {
    ResolvedRender r = resolve(archive, request);
    if (request.device == RenderDevice::cpu) return render_on_cpu(archive, request, std::move(r));
    RenderContext context(archive, vulkan_config(request));
    return render_on_gpu(context, request, std::move(r));
}

RenderOutcome render_archive(RenderContext& context, const RenderRequest& request) {
    ResolvedRender r = resolve(context.archive(), request);
    if (request.device == RenderDevice::cpu) return render_on_cpu(context.archive(), request, std::move(r));
    return render_on_gpu(context, request, std::move(r));
}

nlohmann::json to_json(const RenderOutcome& o) {
    const RenderResult& r = o.result;
    const RenderStats& s = r.stats.frame;
    const auto vec = [](const Vec3d& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    const ImageSpan span = covered_span(r.image);
    nlohmann::json j = {
        {"structure", structure_name(o.structure)},
        {"field", o.field},
        {"frame", o.frame},
        {"range", {o.range.first, o.range.second}},
        {"size", {r.image.width(), r.image.height()}},
        {"image_span", {span.width_fraction, span.height_fraction}},
        {"step", s.step},
        {"reference_step", s.reference_step},
        {"camera", {{"eye", vec(o.camera.eye)}, {"forward", vec(o.camera.forward)}, {"up", vec(o.camera.up)},
                    {"vertical_fov_deg", o.camera.vertical_fov_deg}}},
        {"device", r.device},
        {"archive_open_seconds", o.archive_open_seconds},
        {"load", r.load},
        {"load_seconds", r.load_seconds},
        {"wall_seconds", r.wall_seconds},
        {"counters",
         {{"rays", s.rays},
          {"rays_hit", s.rays_hit},
          {"rays_terminated", s.rays_terminated},
          {"rays_truncated", s.rays_truncated},
          {"rays_cut_short", r.stats.rays_cut_short},
          {"samples", s.samples},
          {"samples_found", s.samples_found},
          {"cells_tested", s.cells_tested},
          {"internal_nodes_visited", s.internal_nodes_visited},
          {"leaf_nodes_visited", s.leaf_nodes_visited},
          {"hint_hits", s.hint_hits},
          {"walk_steps", s.walk_steps},
          {"fallbacks", s.fallbacks},
          {"not_converged", r.stats.not_converged}}},
        {"coherent", s.coherent},
        {"validation_messages", o.validation_messages},
    };
    j["gpu_seconds"] = r.gpu_seconds ? nlohmann::json(*r.gpu_seconds) : nlohmann::json(nullptr);
    if (r.passes) j["gpu_passes"] = r.passes;
    if (o.frame_time) j["time"] = *o.frame_time;
    return j;
}

std::string to_text(const RenderOutcome& o) {
    const RenderResult& r = o.result;
    const RenderStats& s = r.stats.frame;
    std::ostringstream out;
    const double found = s.samples_found ? double(s.samples_found) : 1.0;
    out << "device       " << r.device << "\n";
    if (o.archive_open_seconds > 0) out << "archive      opened and checked in " << o.archive_open_seconds << " s\n";
    if (!r.load.empty()) out << "load         " << r.load << " (" << r.load_seconds * 1e3 << " ms)\n";
    out << "render       " << structure_name(o.structure) << ", field " << o.field << " frame " << o.frame << ", "
        << r.image.width() << "x" << r.image.height() << ", step " << s.step << "\n"
        << "time         wall " << r.wall_seconds << " s";
    if (r.gpu_seconds) out << ", gpu " << *r.gpu_seconds << " s (timestamps)";
    if (r.passes) out << ", " << r.passes << " passes";
    out << "\nsamples      " << s.samples << " (" << s.samples_found << " in a cell) on " << s.rays_hit << " of "
        << s.rays << " rays; " << s.rays_terminated << " rays saturated\n"
        << "cells tested " << s.cells_tested << " (" << double(s.cells_tested) / found << " per located sample)\n";
    if (s.internal_nodes_visited || s.leaf_nodes_visited)
        out << "nodes        " << s.internal_nodes_visited << " internal, " << s.leaf_nodes_visited << " leaf ("
            << double(s.internal_nodes_visited) / found << " and " << double(s.leaf_nodes_visited) / found
            << " per located sample)\n";
    if (s.coherent)
        out << "coherence    " << s.hint_hits << " samples in their hint cell (" << 100.0 * double(s.hint_hits) / found
            << "% of located), " << s.walk_steps << " steps to a neighbour, " << s.fallbacks
            << " walks handed to the structure\n";
    if (r.stats.rays_cut_short)
        out << "warning      " << r.stats.rays_cut_short << " rays cut short by the driver's loop limit\n";
    return out.str();
}

}  // namespace cylacc
