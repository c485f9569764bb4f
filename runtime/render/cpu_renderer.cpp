#include "runtime/render/cpu_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "format/common/error.h"
#include "format/geometry/locate.h"

namespace cylacc {
namespace {

template <class T>
struct Frame {
    RayGenerator<T> rays;
    Aabb<T> box;
    RayMarchParams<T> params;
    bool shading = false;
};

std::uint32_t saturate32(std::uint64_t v) {
    return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

// The totals that add up over rays and threads; step, reference step and seconds are the frame's.
constexpr std::uint64_t RenderStats::*kAdditiveTotals[] = {
    &RenderStats::rays,         &RenderStats::rays_hit,      &RenderStats::rays_terminated,
    &RenderStats::rays_truncated, &RenderStats::samples,     &RenderStats::samples_found,
    &RenderStats::cells_tested, &RenderStats::internal_nodes_visited, &RenderStats::leaf_nodes_visited,
    &RenderStats::hint_hits,    &RenderStats::walk_steps,    &RenderStats::fallbacks};

void add_totals(RenderStats& total, const RenderStats& part) {
    for (std::uint64_t RenderStats::*m : kAdditiveTotals) total.*m += part.*m;
}

template <class T>
void render_rows(const Frame<T>& frame, const TransferFunction& tf, const TfTable& table,
                 const SampleFunction& sample, Image& image, const std::optional<CounterChannels>& channels,
                 std::atomic<std::uint32_t>& next_row, const std::atomic<bool>& stop, RenderStats& stats_out) {
    // Counted on this thread's stack and handed over at the end: the threads' RenderStats lie
    // side by side, and per-ray writes to one cache line would serialise them.
    RenderStats stats;
    const std::uint32_t width = image.width();
    for (std::uint32_t y = next_row.fetch_add(1); y < image.height() && !stop.load(std::memory_order_relaxed);
         y = next_row.fetch_add(1)) {
        for (std::uint32_t x = 0; x < width; ++x) {
            ++stats.rays;
            const Ray<T> ray = generate_ray(frame.rays, x, y);
            RayInterval<T> iv;
            if (!intersect_ray_aabb(ray.origin, ray.direction, frame.box, iv)) continue;
            ++stats.rays_hit;
            SampleCounters counters;
            counters.gradient_wanted = frame.shading;
            std::uint64_t found = 0;
            const auto shade = [&](T t, Rgba<T>& c) {
                const Vec3<T> p = ray.origin + t * ray.direction;
                const std::optional<double> value =
                    sample(Vec3d{static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)}, counters);
                if (!value) return false;
                ++found;
                if constexpr (std::is_same_v<T, double>)
                    c = tf.evaluate(*value);
                else
                    c = tf_table_lookup(table, static_cast<float>(*value));
                if (frame.shading) {
                    const Vec3d& g = counters.gradient;
                    c = shade_headlight(c, Vec3<T>{static_cast<T>(g.x), static_cast<T>(g.y), static_cast<T>(g.z)},
                                        ray.direction);
                }
                return true;
            };
            const RayMarchResult<T> r = march_ray(iv, frame.params, shade);
            image.rgba(x, y) = {static_cast<float>(r.color.r), static_cast<float>(r.color.g),
                                static_cast<float>(r.color.b), static_cast<float>(r.color.a)};
            const RenderStats ray_totals{.rays_terminated = r.terminated ? 1u : 0u,
                                         .rays_truncated = r.truncated ? 1u : 0u,
                                         .samples = r.samples,
                                         .samples_found = found,
                                         .cells_tested = counters.cells_tested,
                                         .internal_nodes_visited = counters.internal_nodes_visited,
                                         .leaf_nodes_visited = counters.leaf_nodes_visited,
                                         .hint_hits = counters.hint_hits,
                                         .walk_steps = counters.walk_steps,
                                         .fallbacks = counters.fallbacks};
            add_totals(stats, ray_totals);
            if (channels)
                channels->set(image.index(x, y), r.samples, saturate32(counters.cells_tested),
                              saturate32(counters.internal_nodes_visited), saturate32(counters.leaf_nodes_visited));
        }
    }
    stats_out = stats;
}

void check_part_bounds(const AabbD& b) {
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(b.lo[k]) || !std::isfinite(b.hi[k]) || !(b.lo[k] <= b.hi[k]))
            throw InputError("bounds", "the part's bounding box is empty or not finite");
}

}  // namespace

Image render_cpu(const Camera& camera, const AabbD& part_bounds, const TransferFunction& tf,
                 const SampleFunction& sample, const CpuRenderConfig& config, RenderStats* stats_out) {
    const RenderSettings& settings = config.settings;
    check_render_settings(settings);
    check_transfer_function(tf);
    check_part_bounds(part_bounds);
    const auto started = std::chrono::steady_clock::now();
    const SampleSpacing spacing = sample_spacing(settings, part_bounds);
    const double step = spacing.step, reference = spacing.reference_step;

    Image image(settings.width, settings.height);
    std::optional<CounterChannels> channels;
    if (settings.counters) channels = add_counter_channels(image);

    Frame<double> frame_d;
    Frame<float> frame_f;
    TfTable table;
    if (config.precision == RenderPrecision::kDouble) {
        frame_d.rays = make_ray_generator<double>(camera, settings.width, settings.height);
        frame_d.box = part_bounds;
        frame_d.params = {step, step / reference, settings.termination_alpha, settings.max_samples_per_ray};
        frame_d.shading = settings.shading;
    } else {
        frame_f.rays = make_ray_generator<float>(camera, settings.width, settings.height);
        frame_f.box = outward_float_box(part_bounds);
        frame_f.params = {static_cast<float>(step), static_cast<float>(step / reference),
                          static_cast<float>(std::min(settings.termination_alpha, 2.0)), settings.max_samples_per_ray};
        frame_f.shading = settings.shading;
        table = sample_table(tf);
    }

    unsigned threads = config.threads != 0 ? config.threads : std::max(1u, std::thread::hardware_concurrency());
    threads = std::min(threads, settings.height);
    std::vector<RenderStats> per_thread(threads);
    std::atomic<std::uint32_t> next_row{0};
    std::atomic<bool> stop{false};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto worker = [&](unsigned index) {
        try {
            if (config.precision == RenderPrecision::kDouble)
                render_rows(frame_d, tf, table, sample, image, channels, next_row, stop, per_thread[index]);
            else
                render_rows(frame_f, tf, table, sample, image, channels, next_row, stop, per_thread[index]);
        } catch (...) {
            const std::lock_guard lock(failure_mutex);
            if (!failure) failure = std::current_exception();
            stop = true;
        }
    };
    std::vector<std::thread> pool;
    for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker, i);
    worker(0);
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);

    if (stats_out != nullptr) {
        RenderStats total;
        for (const RenderStats& s : per_thread) add_totals(total, s);
        total.step = step;
        total.reference_step = reference;
        total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        *stats_out = total;
    }
    return image;
}

}  // namespace cylacc
