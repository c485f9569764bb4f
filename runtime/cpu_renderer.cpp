#include "runtime/cpu_renderer.h"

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

#include "format/error.h"

namespace cylacc {
namespace {

template <class T>
struct Frame {
    RayGenerator<T> rays;
    Aabb<T> box;
    RayMarchParams<T> params;
};

std::uint32_t saturate32(std::uint64_t v) {
    return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

struct Channels {
    ImageChannel* samples = nullptr;
    ImageChannel* cells = nullptr;
    ImageChannel* internal = nullptr;
    ImageChannel* leaves = nullptr;
};

template <class T>
void render_rows(const Frame<T>& frame, const TransferFunction& tf, const TfTable& table,
                 const SampleFunction& sample, Image& image, const Channels& channels,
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
                return true;
            };
            const RayMarchResult<T> r = march_ray(iv, frame.params, shade);
            image.rgba(x, y) = {static_cast<float>(r.color.r), static_cast<float>(r.color.g),
                                static_cast<float>(r.color.b), static_cast<float>(r.color.a)};
            stats.rays_terminated += r.terminated ? 1 : 0;
            stats.rays_truncated += r.truncated ? 1 : 0;
            stats.samples += r.samples;
            stats.samples_found += found;
            stats.cells_tested += counters.cells_tested;
            stats.internal_nodes_visited += counters.internal_nodes_visited;
            stats.leaf_nodes_visited += counters.leaf_nodes_visited;
            const std::size_t i = image.index(x, y);
            if (channels.samples != nullptr) {
                channels.samples->uints[i] = r.samples;
                channels.cells->uints[i] = saturate32(counters.cells_tested);
                channels.internal->uints[i] = saturate32(counters.internal_nodes_visited);
                channels.leaves->uints[i] = saturate32(counters.leaf_nodes_visited);
            }
        }
    }
    stats_out = stats;
}

void add(RenderStats& total, const RenderStats& s) {
    total.rays += s.rays;
    total.rays_hit += s.rays_hit;
    total.rays_terminated += s.rays_terminated;
    total.rays_truncated += s.rays_truncated;
    total.samples += s.samples;
    total.samples_found += s.samples_found;
    total.cells_tested += s.cells_tested;
    total.internal_nodes_visited += s.internal_nodes_visited;
    total.leaf_nodes_visited += s.leaf_nodes_visited;
}

void check_config(const AabbD& b, const TransferFunction& tf, const CpuRenderConfig& c) {
    check_render_settings(c.width, c.height, c.step, c.reference_step, c.termination_alpha, tf);
    if (c.max_samples_per_ray == 0) throw InputError("--max-samples", "at least one sample per ray is needed");
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(b.lo[k]) || !std::isfinite(b.hi[k]) || !(b.lo[k] <= b.hi[k]))
            throw InputError("bounds", "the part's bounding box is empty or not finite");
}

}  // namespace

void check_render_settings(std::uint32_t width, std::uint32_t height, double step, double reference_step,
                           double termination_alpha, const TransferFunction& tf) {
    if (width == 0 || height == 0 || width > kMaxImageSide || height > kMaxImageSide)
        throw InputError("--size", "width and height must be in [1, " + std::to_string(kMaxImageSide) + "], got " +
                                       std::to_string(width) + "x" + std::to_string(height));
    if (!(step >= 0.0) || !std::isfinite(step))
        throw InputError("--step", "the sampling step must be positive and finite");
    if (!(reference_step >= 0.0) || !std::isfinite(reference_step))
        throw InputError("--reference-step", "the reference step must be positive and finite");
    if (!(termination_alpha > 0.0))
        throw InputError("--termination-alpha", "the termination threshold must be positive");
    if (!tf.has_range) throw InputError("--tf", "the transfer function has no value range (set_range)");
    if (tf.color.empty() || tf.opacity.empty())
        throw InputError("--tf", "the transfer function needs colour and opacity points");
}

double default_step_for(const AabbD& part_bounds) {
    const double diagonal = length(part_bounds.hi - part_bounds.lo);
    return diagonal > 0.0 ? diagonal / kDefaultSamplesPerDiagonal : 1.0;
}

Image render_cpu(const Camera& camera, const AabbD& part_bounds, const TransferFunction& tf,
                 const SampleFunction& sample, const CpuRenderConfig& config, RenderStats* stats_out) {
    check_config(part_bounds, tf, config);
    const auto started = std::chrono::steady_clock::now();
    const double step = config.step > 0.0 ? config.step : default_step_for(part_bounds);
    const double reference = config.reference_step > 0.0 ? config.reference_step : default_step_for(part_bounds);

    Image image(config.width, config.height);
    Channels channels;
    if (config.counter_channels) {
        channels.samples = &image.add_channel(kChannelSamplesTaken, ChannelType::kUint);
        channels.cells = &image.add_channel(kChannelCellsTested, ChannelType::kUint);
        channels.internal = &image.add_channel(kChannelInternalNodes, ChannelType::kUint);
        channels.leaves = &image.add_channel(kChannelLeafNodes, ChannelType::kUint);
    }

    Frame<double> frame_d;
    Frame<float> frame_f;
    TfTable table;
    if (config.precision == RenderPrecision::kDouble) {
        frame_d.rays = make_ray_generator<double>(camera, config.width, config.height);
        frame_d.box = part_bounds;
        frame_d.params = {step, step / reference, config.termination_alpha, config.max_samples_per_ray};
    } else {
        frame_f.rays = make_ray_generator<float>(camera, config.width, config.height);
        frame_f.box = outward_float_box(part_bounds);
        frame_f.params = {static_cast<float>(step), static_cast<float>(step / reference),
                          static_cast<float>(std::min(config.termination_alpha, 2.0)), config.max_samples_per_ray};
        table = sample_table(tf);
    }

    unsigned threads = config.threads != 0 ? config.threads : std::max(1u, std::thread::hardware_concurrency());
    threads = std::min(threads, config.height);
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
        for (const RenderStats& s : per_thread) add(total, s);
        total.step = step;
        total.reference_step = reference;
        total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        *stats_out = total;
    }
    return image;
}

}  // namespace cylacc
