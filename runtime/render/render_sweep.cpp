#include "runtime/render/render_sweep.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "format/common/error.h"
#include "runtime/render/render_context.h"
#include "runtime/image/svg_plot.h"

namespace cylacc {
namespace {

// The default sweep: from a quarter of the default sampling to twice as fine.
constexpr double kDefaultStepFactors[] = {4.0, 2.0, 1.0, 0.5};
// The default reference samples this much finer than the finest swept step.
constexpr double kReferenceRefinement = 4.0;

std::string fixed(double v, const char* format = "%.4g") {
    char buf[48];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

// The swept lists with defaults filled in, checked, steps coarse to fine.
struct SweepPlan {
    std::vector<double> steps;
    std::vector<StructureKind> structures;
    std::vector<Interpolation> interpolations;
    std::vector<bool> coherence;  // structure-only, then coherent where the archive allows
    double reference_step = 0;
};

// "cyl-grid", or "cyl-grid+walk" for a coherent render: the row's name in the table and the plot.
std::string row_name(const SweepRow& r) { return std::string(structure_name(r.structure)) + (r.coherent ? "+walk" : ""); }

SweepPlan plan_sweep(const SceneArchive& archive, const SweepConfig& config, double default_step) {
    SweepPlan plan;
    plan.steps = config.steps;
    if (plan.steps.empty())
        for (double f : kDefaultStepFactors) plan.steps.push_back(default_step * f);
    for (double s : plan.steps)
        if (!(std::isfinite(s) && s > 0))
            throw InputError("--steps", "every sampling distance must be a positive number, got " + fixed(s));
    std::sort(plan.steps.begin(), plan.steps.end(), std::greater<>());
    if (std::adjacent_find(plan.steps.begin(), plan.steps.end()) != plan.steps.end())
        throw InputError("--steps", "a sampling distance is listed twice");

    plan.structures = config.structures;
    if (plan.structures.empty()) plan.structures = archive.structures();
    if (plan.structures.empty())
        throw InputError(archive.subject(), "the archive holds no acceleration structure (bake with --structures)");
    for (StructureKind k : plan.structures) choose_structure(archive, k);  // throws naming what is stored

    plan.interpolations = config.interpolations;
    if (plan.interpolations.empty()) plan.interpolations = {Interpolation::kTrilinear};
    plan.coherence = {false};
    if (config.view.settings.coherent && !archive.cell_neighbours().empty()) plan.coherence.push_back(true);

    plan.reference_step = config.reference_step > 0 ? config.reference_step : plan.steps.back() / kReferenceRefinement;
    if (!(std::isfinite(config.reference_step) && config.reference_step >= 0))
        throw InputError("--reference-step", "the reference sampling distance must be a positive number");
    if (plan.reference_step > plan.steps.back())
        throw InputError("--reference-step", "the reference step " + fixed(plan.reference_step) +
                                                 " is coarser than the finest swept step " + fixed(plan.steps.back()) +
                                                 "; a reference must sample at least as finely");
    return plan;
}

}  // namespace

ImageError compare_images(const Image& image, const Image& reference) {
    assert(image.width() == reference.width() && image.height() == reference.height());
    const auto& a = image.rgba_pixels();
    const auto& b = reference.rgba_pixels();
    double sum = 0, worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 4; ++c) {
            const double d = std::abs(double(a[i][c]) - double(b[i][c]));
            sum += d * d;
            worst = std::max(worst, d);
        }
    ImageError e;
    e.rmse = a.empty() ? 0.0 : std::sqrt(sum / double(4 * a.size()));
    e.max_error = worst;
    if (e.rmse > 0) e.psnr = -20.0 * std::log10(e.rmse);  // 20·log10(peak / RMSE), peak 1
    return e;
}

double sweep_time(const SweepReport& report, const SweepRow& row) {
    return report.uses_gpu_seconds && row.gpu_seconds ? *row.gpu_seconds : row.wall_seconds;
}

void mark_pareto_front(SweepReport& report) {
    // -1: a is clearly the smaller error, 0: a tie, 1: b is.
    const auto compare_errors = [](double a, double b) {
        if (std::abs(a - b) <= kRmseTieTolerance * std::max(a, b)) return 0;
        return a < b ? -1 : 1;
    };
    for (SweepRow& r : report.rows) {
        const double t = sweep_time(report, r);
        r.pareto = std::none_of(report.rows.begin(), report.rows.end(), [&](const SweepRow& o) {
            const double ot = sweep_time(report, o);
            const int errors = compare_errors(o.error.rmse, r.error.rmse);
            return ot <= t && errors <= 0 && (ot < t || errors < 0);
        });
    }
}

SweepReport run_sweep(const SceneArchive& archive, const SweepConfig& config) {
    check_render_settings(config.view.settings);
    const double default_step = default_step_for(part_bounds(archive.mesh()));
    const SweepPlan plan = plan_sweep(archive, config, default_step);

    SweepReport report;
    report.archive = archive.subject();
    report.opacity_step = default_step;
    report.reference_step = plan.reference_step;
    report.reference_structure = choose_structure(archive, std::nullopt);

    const std::size_t total =
        plan.interpolations.size() * (1 + plan.structures.size() * plan.coherence.size() * plan.steps.size());
    std::size_t done = 0;
    const auto advance = [&] {
        ++done;
        if (config.progress) config.progress(double(done) / double(total));
    };

    // The references, one per interpolation; the first also resolves field, frame, range and camera.
    RenderRequest base = config.view;
    base.settings.reference_step = report.opacity_step;
    std::vector<Image> reference_images;
    for (Interpolation interpolation : plan.interpolations) {
        RenderRequest r = base;
        r.device = RenderDevice::cpu;
        r.structure = report.reference_structure;
        r.settings.step = plan.reference_step;
        r.settings.interpolation = interpolation;
        r.settings.counters = false;
        RenderOutcome o = render_archive(archive, r);
        report.field = o.field;
        report.frame = o.frame;
        report.range = o.range;
        report.camera = o.camera;
        report.reference_device = o.result.device;
        report.references.push_back({interpolation, o.result.wall_seconds, o.result.stats.frame, std::nullopt});
        if (!reference_images.empty())
            report.references.back().versus_first = compare_images(o.result.image, reference_images.front());
        reference_images.push_back(std::move(o.result.image));
        advance();
    }
    report.width = base.settings.width;
    report.height = base.settings.height;
    // Pin what the references resolved so every swept render shows exactly the same thing.
    base.field = report.field;
    base.frame = report.frame;
    base.range = report.range;
    base.settings.counters = true;

    // On the GPU one context for the whole sweep (its kernels are cached), one scene per
    // structure, and one untimed render per structure and interpolation first, so no timed
    // render pays for pipeline creation, shader compilation or first-touch of the buffers.
    std::optional<RenderContext> gpu;
    if (base.device == RenderDevice::gpu) gpu.emplace(archive, vulkan_config(base));
    const auto render = [&](const RenderRequest& r) { return gpu ? render_archive(*gpu, r) : render_archive(archive, r); };
    for (StructureKind kind : plan.structures)
        for (const bool coherent : plan.coherence)
        for (std::size_t i = 0; i < plan.interpolations.size(); ++i) {
            RenderRequest r = base;
            r.structure = kind;
            r.settings.coherent = coherent;
            r.settings.interpolation = plan.interpolations[i];
            r.settings.step = plan.steps.front();
            if (gpu) (void)render(r);  // the warm-up
            for (double step : plan.steps) {
                r.settings.step = step;
                const RenderOutcome o = render(r);
                report.device = o.result.device;
                SweepRow row;
                row.structure = kind;
                row.coherent = coherent;
                row.interpolation = plan.interpolations[i];
                row.step = step;
                row.gpu_seconds = o.result.gpu_seconds;
                row.wall_seconds = o.result.wall_seconds;
                row.error = compare_images(o.result.image, reference_images[i]);
                row.stats = o.result.stats.frame;
                row.rays_cut_short = o.result.stats.rays_cut_short;
                report.rows.push_back(std::move(row));
                advance();
            }
        }

    report.uses_gpu_seconds =
        !report.rows.empty() && std::all_of(report.rows.begin(), report.rows.end(),
                                            [](const SweepRow& r) { return r.gpu_seconds.has_value(); });
    mark_pareto_front(report);
    return report;
}

nlohmann::json to_json(const SweepReport& report) {
    const auto vec = [](const Vec3d& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
    nlohmann::json references = nlohmann::json::array();
    for (const SweepReference& r : report.references)
        references.push_back(
            {{"interpolation", interpolation_name(r.interpolation)},
             {"wall_seconds", r.wall_seconds},
             {"samples", r.stats.samples},
             {"versus_first", r.versus_first ? nlohmann::json{{"rmse", r.versus_first->rmse},
                                                              {"max_error", r.versus_first->max_error},
                                                              {"psnr", optional(r.versus_first->psnr)}}
                                             : nlohmann::json(nullptr)}});
    nlohmann::json rows = nlohmann::json::array();
    for (const SweepRow& r : report.rows)
        rows.push_back({{"structure", structure_name(r.structure)},
                        {"coherent", r.coherent},
                        {"interpolation", interpolation_name(r.interpolation)},
                        {"step", r.step},
                        {"gpu_seconds", optional(r.gpu_seconds)},
                        {"wall_seconds", r.wall_seconds},
                        {"rmse", r.error.rmse},
                        {"max_error", r.error.max_error},
                        {"psnr", optional(r.error.psnr)},
                        {"samples", r.stats.samples},
                        {"samples_found", r.stats.samples_found},
                        {"cells_tested", r.stats.cells_tested},
                        {"internal_nodes_visited", r.stats.internal_nodes_visited},
                        {"leaf_nodes_visited", r.stats.leaf_nodes_visited},
                        {"hint_hits", r.stats.hint_hits},
                        {"walk_steps", r.stats.walk_steps},
                        {"fallbacks", r.stats.fallbacks},
                        {"rays_cut_short", r.rays_cut_short},
                        {"pareto", r.pareto}});
    return {
        {"report", "cylacc-render-sweep"},
        {"report_version", 1},
        {"archive", report.archive},
        {"device", report.device},
        {"field", report.field},
        {"frame", report.frame},
        {"range", {report.range.first, report.range.second}},
        {"size", {report.width, report.height}},
        {"camera", {{"eye", vec(report.camera.eye)}, {"forward", vec(report.camera.forward)},
                    {"up", vec(report.camera.up)}, {"vertical_fov_deg", report.camera.vertical_fov_deg}}},
        {"opacity_step", report.opacity_step},
        {"time", report.uses_gpu_seconds ? "gpu_seconds" : "wall_seconds"},
        {"reference", {{"step", report.reference_step},
                       {"structure", structure_name(report.reference_structure)},
                       {"device", report.reference_device},
                       {"renders", references}}},
        {"rows", rows},
    };
}

std::string to_csv(const SweepReport& report) {
    std::ostringstream s;
    s << "structure,coherent,interpolation,step,gpu_seconds,wall_seconds,rmse,max_error,psnr,samples,samples_found,"
         "cells_tested,internal_nodes_visited,leaf_nodes_visited,hint_hits,walk_steps,fallbacks,rays_cut_short,pareto\n";
    for (const SweepRow& r : report.rows) {
        s << structure_name(r.structure) << "," << (r.coherent ? "true" : "false") << "," << interpolation_name(r.interpolation) << "," << fixed(r.step, "%.9g")
          << "," << (r.gpu_seconds ? fixed(*r.gpu_seconds, "%.9g") : "") << "," << fixed(r.wall_seconds, "%.9g") << ","
          << fixed(r.error.rmse, "%.9g") << "," << fixed(r.error.max_error, "%.9g") << ","
          << (r.error.psnr ? fixed(*r.error.psnr, "%.9g") : "") << "," << r.stats.samples << ","
          << r.stats.samples_found << "," << r.stats.cells_tested << "," << r.stats.internal_nodes_visited << ","
          << r.stats.leaf_nodes_visited << "," << r.stats.hint_hits << "," << r.stats.walk_steps << ","
          << r.stats.fallbacks << "," << r.rays_cut_short << "," << (r.pareto ? "true" : "false") << "\n";
    }
    return s.str();
}

std::string to_text(const SweepReport& report) {
    std::ostringstream s;
    s << "sweep        " << report.archive << ", field " << report.field << " frame " << report.frame << ", "
      << report.width << "x" << report.height << "\n"
      << "device       " << report.device << "\n"
      << "reference    step " << fixed(report.reference_step) << " through " << structure_name(report.reference_structure)
      << " on the " << report.reference_device << ":";
    for (const SweepReference& r : report.references)
        s << " " << interpolation_name(r.interpolation) << " " << fixed(r.wall_seconds, "%.3f") << " s";
    for (const SweepReference& r : report.references)
        if (r.versus_first)
            s << "\nreferences   " << interpolation_name(r.interpolation) << " against "
              << interpolation_name(report.references.front().interpolation) << ": rmse "
              << fixed(r.versus_first->rmse, "%.6f") << ", max error " << fixed(r.versus_first->max_error, "%.6f");
    s << "\nopacity per  " << fixed(report.opacity_step) << " (the same for every render)\n"
      << "front        * marks the Pareto front over " << (report.uses_gpu_seconds ? "GPU" : "wall") << " time and RMSE\n\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-15s %-9s %10s %10s %10s %10s %10s %7s %12s %9s %s\n", "structure", "interp",
                  "step", "gpu ms", "wall ms", "rmse", "max err", "psnr", "samples", "cells/smp", "");
    s << line;
    for (const SweepRow& r : report.rows) {
        const double found = r.stats.samples_found ? double(r.stats.samples_found) : 1.0;
        std::snprintf(line, sizeof line, "%-15s %-9s %10.4g %10s %10.2f %10.3e %10.3e %7s %12llu %9.2f %s\n",
                      row_name(r).c_str(), interpolation_name(r.interpolation), r.step,
                      r.gpu_seconds ? fixed(*r.gpu_seconds * 1e3, "%.2f").c_str() : "-", r.wall_seconds * 1e3,
                      r.error.rmse, r.error.max_error, r.error.psnr ? fixed(*r.error.psnr, "%.1f").c_str() : "inf",
                      static_cast<unsigned long long>(r.stats.samples), double(r.stats.cells_tested) / found,
                      r.pareto ? "*" : "");
        s << line;
    }
    for (const SweepRow& r : report.rows)
        if (r.rays_cut_short)
            s << "warning      " << row_name(r) << " " << interpolation_name(r.interpolation) << " step "
              << fixed(r.step) << ": " << r.rays_cut_short
              << " rays cut short by the driver's loop limit; their pixels are incomplete\n";
    return s.str();
}

std::string to_svg(const SweepReport& report) {
    LogLogPlot plot;
    plot.title = std::filesystem::path(report.archive).filename().string() + ": RMSE against render time (reference step " +
                 fixed(report.reference_step) + ")";
    plot.x_label = report.uses_gpu_seconds ? "GPU time per frame, timestamps (s)" : "wall time per frame (s)";
    plot.y_label = "RMSE of linear premultiplied RGBA";
    // Every structure at one step has all but the same error, so the renders of a step lie on
    // one level: its label goes once, beside the fastest of them, instead of on top of itself.
    std::map<std::pair<Interpolation, double>, const SweepRow*> fastest_of_step;
    for (const SweepRow& r : report.rows) {
        const SweepRow*& f = fastest_of_step[{r.interpolation, r.step}];
        if (f == nullptr || sweep_time(report, r) < sweep_time(report, *f)) f = &r;
    }
    std::vector<const SweepRow*> front;
    for (const SweepRow& r : report.rows) {
        const std::string name = row_name(r) + " " + interpolation_name(r.interpolation);
        if (plot.curves.empty() || plot.curves.back().name != name) plot.curves.push_back({name, {}});
        const bool labelled = fastest_of_step[{r.interpolation, r.step}] == &r;
        plot.curves.back().points.push_back(
            {sweep_time(report, r), r.error.rmse, labelled ? "step " + fixed(r.step, "%.3g") : "", r.pareto});
        if (r.pareto) front.push_back(&r);
    }
    std::sort(front.begin(), front.end(),
              [&](const SweepRow* a, const SweepRow* b) { return sweep_time(report, *a) < sweep_time(report, *b); });
    for (const SweepRow* r : front) plot.front.push_back({sweep_time(report, *r), r->error.rmse, "", false});
    return render_svg(plot);
}

}  // namespace cylacc
