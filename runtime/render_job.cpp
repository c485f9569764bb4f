#include "runtime/render_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "format/error.h"
#include "format/hex_predicate.h"
#include "format/locate.h"
#include "runtime/vulkan_context.h"

namespace cylacc {
namespace {

const FieldNameEntry& choose_field(const SceneArchive& archive, const std::optional<std::string>& requested) {
    const auto& fields = archive.fields();
    if (fields.empty())
        throw InputError(archive.subject(), "the archive holds no field to render (bake it with --fields)");
    if (!requested) return fields.front();
    std::string names;
    for (const FieldNameEntry& f : fields) {
        if (f.name == *requested) return f;
        names += (names.empty() ? "" : ", ") + f.name;
    }
    throw InputError("--field", "the archive has no field '" + *requested + "'; it has " + names);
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
    if (r.width < 1 || r.height < 1 || r.width > kMaxImageSide || r.height > kMaxImageSide)
        throw InputError("--size", "each side must be in [1, " + std::to_string(kMaxImageSide) + "], got " +
                                       std::to_string(r.width) + "x" + std::to_string(r.height));
    if (!std::isfinite(r.step) || r.step < 0)
        throw InputError("--step", "the sampling distance must be a positive number, got " + std::to_string(r.step));
    if (r.range && !(std::isfinite(r.range->first) && std::isfinite(r.range->second) && r.range->first < r.range->second))
        throw InputError("--range", "expected two finite numbers lo < hi");
}

// The CPU reference path's sample: the structure finds the cell exactly as the GPU does (float32
// positions and bounds, format/locate.h), then the parametric coordinates are recomputed in
// double on that cell and the field interpolated in double.
SampleFunction cpu_sample_function(const SceneArchive& archive, StructureKind kind, std::span<const float> values,
                                   Interpolation interpolation) {
    const CellMeshView mesh = archive.mesh();
    const std::optional<GridView> grid = archive.grid(kind);
    const std::optional<BvhView> bvh = archive.bvh(kind);
    return [mesh, grid, bvh, values, interpolation](const Vec3d& p, SampleCounters& counters) -> std::optional<double> {
        LocateCounters work;
        const Vec3f pf{float(p.x), float(p.y), float(p.z)};
        const std::uint32_t cell = grid ? locate(*grid, mesh, pf, work) : locate(*bvh, mesh, pf, work);
        counters.cells_tested += work.cells_tested;
        counters.internal_nodes_visited += work.internal_nodes_visited;
        counters.leaf_nodes_visited += work.leaf_nodes_visited;
        if (cell == kNoCell) return std::nullopt;
        const Hex& hex = mesh.hexes[cell];
        std::array<Vec3d, 8> corners;
        std::array<double, 8> corner_values;
        for (int k = 0; k < 8; ++k) {
            const Vec3f& v = mesh.positions[hex[k]];
            corners[k] = {v.x, v.y, v.z};
            corner_values[k] = values[hex[k]];
        }
        if (interpolation == Interpolation::kInverseDistance)
            return interpolate_inverse_distance(corners, corner_values, p);
        HexLocation<double> loc = locate_in_hex(corners, p);
        if (!loc.converged) {
            // The float predicate accepted p; take its coordinates rather than drop the sample.
            std::array<Vec3f, 8> cf;
            for (int k = 0; k < 8; ++k) cf[k] = mesh.positions[hex[k]];
            const HexLocation<float> lf = locate_in_hex(cf, pf);
            loc.uvw = {lf.uvw.x, lf.uvw.y, lf.uvw.z};
        }
        for (int a = 0; a < 3; ++a) loc.uvw[a] = std::clamp(loc.uvw[a], 0.0, 1.0);
        return interpolate_trilinear(corner_values, loc.uvw);
    };
}

}  // namespace

StructureKind choose_structure(const SceneArchive& archive, std::optional<StructureKind> requested) {
    const std::vector<StructureKind> stored = archive.structures();
    if (requested) {
        if (std::find(stored.begin(), stored.end(), *requested) != stored.end()) return *requested;
        std::string names;
        for (StructureKind k : stored) names += (names.empty() ? "" : ", ") + std::string(structure_name(k));
        throw InputError(archive.subject(), std::string("the archive holds no ") + structure_name(*requested) +
                                                (names.empty() ? "; it holds no structure at all"
                                                               : "; it holds " + names) +
                                                " (bake with --structures " + structure_name(*requested) + ")");
    }
    // The cylindrical structures do less work per sample on rotating-machinery meshes (the
    // paper's Tables 2 and 3), and a BVH visits fewer cells than a grid.
    for (StructureKind k : {StructureKind::cyl_bvh, StructureKind::cyl_grid, StructureKind::cart_bvh,
                            StructureKind::cart_grid})
        if (std::find(stored.begin(), stored.end(), k) != stored.end()) return k;
    throw InputError(archive.subject(), "the archive holds no acceleration structure (bake with --structures)");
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

RenderOutcome render_archive(const SceneArchive& archive, const RenderRequest& request) {
    check_request(request);
    RenderOutcome out;
    out.structure = choose_structure(archive, request.structure);
    const FieldNameEntry& field = choose_field(archive, request.field);
    out.field = field.name;
    out.frame = choose_frame(field, request.frame);
    const std::span<const float> values = archive.field_values(out.field, out.frame);
    out.range = request.range ? *request.range : value_range(values);

    TransferFunction tf = transfer_function_from_option(request.tf);
    if (request.range || !tf.has_range) tf.set_range(out.range.first, out.range.second);
    out.range = {tf.lo, tf.hi};

    const CellMeshView mesh = archive.mesh();
    out.part_bounds = part_bounds(mesh);
    out.camera = resolve_camera(request.camera, out.part_bounds, double(request.width) / double(request.height));

    if (request.device == RenderDevice::cpu) {
        CpuRenderConfig config;
        config.width = request.width;
        config.height = request.height;
        config.step = request.step;
        config.reference_step = request.reference_step;
        config.termination_alpha = request.termination_alpha;
        config.threads = request.threads;
        config.precision = RenderPrecision::kDouble;
        config.counter_channels = request.counters;
        const unsigned threads = request.threads ? request.threads : std::max(1u, std::thread::hardware_concurrency());
        out.device = "cpu reference (double precision), " + std::to_string(threads) + " threads";
        out.image = render_cpu(out.camera, out.part_bounds, tf,
                               cpu_sample_function(archive, out.structure, values, request.interpolation), config,
                               &out.stats);
        out.wall_seconds = out.stats.seconds;
        return out;
    }

    VulkanContext::Config context_config;
    context_config.validation = request.validation;
    context_config.device_name = request.gpu_name;
    VulkanContext context(context_config);

    GpuScene::Config scene_config;
    scene_config.upload.enclosing = archive.archive().bytes();  // sections import zero-copy where allowed
    scene_config.part_bounds = out.part_bounds;
    const std::optional<GridView> grid = archive.grid(out.structure);
    const std::optional<BvhView> bvh = archive.bvh(out.structure);
    const GpuScene scene = grid ? GpuScene::upload(context, mesh, values, *grid, scene_config)
                                : GpuScene::upload(context, mesh, values, *bvh, scene_config);
    GpuRenderer renderer(context);
    GpuRenderConfig config;
    config.width = request.width;
    config.height = request.height;
    config.step = request.step;
    config.reference_step = request.reference_step;
    config.termination_alpha = request.termination_alpha;
    config.interpolation = request.interpolation;
    config.counters = request.counters;
    GpuRenderResult result = renderer.render(scene, out.camera, tf, config);
    out.image = std::move(result.image);
    out.stats = result.stats.frame;
    out.device = result.device;
    out.load = result.load;
    out.load_seconds = result.load_seconds;
    out.gpu_seconds = result.gpu_seconds;
    out.gpu_passes = result.passes;
    out.wall_seconds = result.wall_seconds;
    out.not_converged = result.stats.not_converged;
    out.rays_cut_short = result.stats.rays_cut_short;
    out.validation_messages = context.validation_message_count();
    return out;
}

nlohmann::json to_json(const RenderOutcome& o) {
    const RenderStats& s = o.stats;
    const auto vec = [](const Vec3d& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    nlohmann::json j = {
        {"structure", structure_name(o.structure)},
        {"field", o.field},
        {"frame", o.frame},
        {"range", {o.range.first, o.range.second}},
        {"size", {o.image.width(), o.image.height()}},
        {"step", s.step},
        {"reference_step", s.reference_step},
        {"camera", {{"eye", vec(o.camera.eye)}, {"forward", vec(o.camera.forward)}, {"up", vec(o.camera.up)},
                    {"vertical_fov_deg", o.camera.vertical_fov_deg}}},
        {"device", o.device},
        {"archive_open_seconds", o.archive_open_seconds},
        {"load", o.load},
        {"load_seconds", o.load_seconds},
        {"wall_seconds", o.wall_seconds},
        {"counters",
         {{"rays", s.rays},
          {"rays_hit", s.rays_hit},
          {"rays_terminated", s.rays_terminated},
          {"rays_truncated", s.rays_truncated},
          {"rays_cut_short", o.rays_cut_short},
          {"samples", s.samples},
          {"samples_found", s.samples_found},
          {"cells_tested", s.cells_tested},
          {"internal_nodes_visited", s.internal_nodes_visited},
          {"leaf_nodes_visited", s.leaf_nodes_visited},
          {"not_converged", o.not_converged}}},
        {"validation_messages", o.validation_messages},
    };
    j["gpu_seconds"] = o.gpu_seconds ? nlohmann::json(*o.gpu_seconds) : nlohmann::json(nullptr);
    if (o.gpu_passes) j["gpu_passes"] = o.gpu_passes;
    return j;
}

std::string to_text(const RenderOutcome& o) {
    const RenderStats& s = o.stats;
    std::ostringstream out;
    const double found = s.samples_found ? double(s.samples_found) : 1.0;
    out << "device       " << o.device << "\n";
    if (o.archive_open_seconds > 0) out << "archive      opened and checked in " << o.archive_open_seconds << " s\n";
    if (!o.load.empty()) out << "load         " << o.load << " (" << o.load_seconds * 1e3 << " ms)\n";
    out << "render       " << structure_name(o.structure) << ", field " << o.field << " frame " << o.frame << ", "
        << o.image.width() << "x" << o.image.height() << ", step " << s.step << "\n"
        << "time         wall " << o.wall_seconds << " s";
    if (o.gpu_seconds) out << ", gpu " << *o.gpu_seconds << " s (timestamps)";
    if (o.gpu_passes) out << ", " << o.gpu_passes << " passes";
    out << "\nsamples      " << s.samples << " (" << s.samples_found << " in a cell) on " << s.rays_hit << " of "
        << s.rays << " rays; " << s.rays_terminated << " rays saturated\n"
        << "cells tested " << s.cells_tested << " (" << double(s.cells_tested) / found << " per located sample)\n";
    if (s.internal_nodes_visited || s.leaf_nodes_visited)
        out << "nodes        " << s.internal_nodes_visited << " internal, " << s.leaf_nodes_visited << " leaf ("
            << double(s.internal_nodes_visited) / found << " and " << double(s.leaf_nodes_visited) / found
            << " per located sample)\n";
    if (o.rays_cut_short) out << "warning      " << o.rays_cut_short << " rays cut short by the driver's loop limit\n";
    return out.str();
}

}  // namespace cylacc
