#pragma once
// What the benchmark programs share: the machine they ran on, clocks and resident memory, the
// paper's sampling distances, a pump part as the structures see it, the structures built by kind
// and measured, and the sample points a 768×768 view takes along its rays.
//
// The view samples are those the renderer takes (runtime/render/cpu_renderer.h, float path): the
// default camera of the part, RayGenerator<float>, the float slab test against the part's box,
// samples at t_k = (k + ½)·step from the eye for every k with t_k in [t0, t1), p = o + t·d in
// float. No early termination, so the count depends only on the view and the step. A frame's
// samples can run to tens of millions; `stride` K keeps every K-th pixel in x and y (the
// pixels K·i + K/2), and frame totals are then the subset's per-sample means times the full
// frame's sample count, which is counted exactly.
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/bounds/seam_placement.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/structures/structure_builder.h"
#include "preprocess/structures/structure_stats.h"
#include "preprocess/synthetic/synthetic_pump.h"
#include "runtime/render/camera.h"
#include "runtime/render/cpu_renderer.h"
#include "runtime/render/ray_sampling.h"

namespace cylacc::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---- The machine.

inline std::string first_line_with(const char* path, const char* key) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return line;
    return {};
}

struct MachineInfo {
    std::string cpu = "unknown";
    unsigned hardware_threads = 0;
    double memory_gib = 0.0;
    double load1 = 0.0, load5 = 0.0, load15 = 0.0;
    std::string kernel;

    nlohmann::json to_json() const {
        return {{"cpu", cpu},     {"hardware_threads", hardware_threads},
                {"memory_gib", memory_gib}, {"load_average", {load1, load5, load15}}, {"kernel", kernel}};
    }
    std::string line() const {
        char buf[512];
        std::snprintf(buf, sizeof buf, "%s, %u hardware threads, %.1f GiB memory, load average %.2f %.2f %.2f, %s",
                      cpu.c_str(), hardware_threads, memory_gib, load1, load5, load15, kernel.c_str());
        return buf;
    }
};

inline MachineInfo machine_info() {
    MachineInfo m;
    const std::string model = first_line_with("/proc/cpuinfo", "model name");
    if (!model.empty()) m.cpu = model.substr(model.find(':') + 2);
    m.hardware_threads = std::thread::hardware_concurrency();
    const std::string total = first_line_with("/proc/meminfo", "MemTotal:");
    if (!total.empty()) m.memory_gib = std::stod(total.substr(9)) / (1024.0 * 1024.0);
    std::ifstream("/proc/loadavg") >> m.load1 >> m.load5 >> m.load15;
    utsname u{};
    if (uname(&u) == 0) m.kernel = std::string(u.sysname) + " " + u.release + " " + u.machine;
    return m;
}

// ---- Resident memory (Linux /proc; MiB).

inline double status_mib(const char* key) {
    const std::string line = first_line_with("/proc/self/status", key);
    return line.empty() ? 0.0 : std::stod(line.substr(std::string(key).size())) / 1024.0;
}
inline double resident_mib() { return status_mib("VmRSS:"); }
inline double peak_mib() { return status_mib("VmHWM:"); }
// The largest peak seen before any reset_peak(), since a reset clears the kernel's record.
inline double g_run_peak_mib = 0.0;
// Resets VmHWM to the current resident size, so that peak_mib() is the peak since this call.
inline void reset_peak() {
    g_run_peak_mib = std::max(g_run_peak_mib, peak_mib());
    std::ofstream("/proc/self/clear_refs") << "5";
}
inline double run_peak_mib() { return std::max(g_run_peak_mib, peak_mib()); }

// ---- The paper's inputs.

// Sampling distances of the paper's section 7.3 (metres, as the pump's coordinates).
inline double paper_step(PumpPart part) {
    switch (part) {
        case PumpPart::diffuser:
        case PumpPart::diffuser_passage: return 1.12e-3;
        case PumpPart::inlet: return 3.8e-4;
        case PumpPart::rotor:
        case PumpPart::rotor_passage: return 1.5e-3;
    }
    return 1e-3;
}

// ---- A part as the structures see it.

struct PreparedPart {
    std::string name;
    PumpPart part = PumpPart::rotor;
    double scale = 1.0;
    CellMesh mesh;  // float32 positions in the axis frame (world z axis: the pump's frame)
    std::vector<CellBounds<float>> bounds;
    AabbD box;      // AABB of the stored positions
    double mesh_seconds = 0.0, bounds_seconds = 0.0;
};

inline AabbD positions_box(const CellMesh& mesh) {
    AabbD b{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity()},
            {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity()}};
    for (const Vec3f& p : mesh.positions)
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], static_cast<double>(p[a]));
            b.hi[a] = std::max(b.hi[a], static_cast<double>(p[a]));
        }
    return b;
}

// The cells of `make_mesh()` as cylacc-bake stores them: in the world frame (the pump's: axis z
// through the origin), turned about z when that puts θ = 0 in an empty arc
// (preprocess/bounds/seam_placement.h; the pump covers the circle and is never turned), with
// their stored bounds, each step timed.
template <class MakeHexMesh>
PreparedPart prepare(std::string name, MakeHexMesh make_mesh, unsigned threads) {
    PreparedPart p;
    p.name = std::move(name);
    auto t = Clock::now();
    p.mesh = make_cell_mesh(make_mesh(), AxisFrame{});
    p.mesh_seconds = seconds_since(t);
    t = Clock::now();
    p.bounds = compute_stored_bounds(p.mesh.view(), threads);
    // A turned mesh (a sector) is made again rather than keeping every input mesh, the full-scale
    // pump's included, alive through the bounds.
    if (const SeamPlacement seam = place_seam(p.bounds, p.mesh.frame); seam.turn != 0) {
        p.mesh = make_cell_mesh(make_mesh(), seam.frame);
        p.bounds = compute_stored_bounds(p.mesh.view(), threads);
    }
    p.bounds_seconds = seconds_since(t);
    p.box = positions_box(p.mesh);
    return p;
}

inline PreparedPart prepare_part(PumpPart part, double scale, unsigned threads) {
    PreparedPart p = prepare(std::string(pump_part_name(part)), [&] {
        return make_pump_part(part, {.scale = scale, .frame_count = 1, .threads = threads, .fields = false});
    }, threads);
    p.part = part;
    p.scale = scale;
    return p;
}

// A mesh file cylacc-bake reads (.vtk, .vtu, .pvd), prepared like a pump part and named by the
// file's stem; with skip_non_hex its other cells are dropped, as cylacc-bake --skip-non-hex does.
inline PreparedPart prepare_mesh_file(const std::filesystem::path& path, unsigned threads, bool skip_non_hex = false) {
    return prepare(path.stem().string(), [&] {
        return read_mesh(path, {.skip_non_hex = skip_non_hex, .lazy_frames = true});
    }, threads);
}

// The stored mesh as a HexMesh whose vertices are the float32 positions taken exactly as
// doubles, so that a peer reading it sees the very geometry the structures were built on.
inline HexMesh stored_mesh_as_hex_mesh(const PreparedPart& p) {
    HexMesh hm;
    hm.name = p.name;
    hm.vertices.reserve(p.mesh.positions.size());
    for (const Vec3f& v : p.mesh.positions) hm.vertices.push_back({v.x, v.y, v.z});
    hm.hexes = p.mesh.hexes;
    return hm;
}

// ---- The structures, built by kind and measured.

// A structure with its paper rows and the resident memory its build took.
struct Structure {
    BuiltStructure built;
    StructureStats stats;
    double build_peak_mib = 0.0;  // resident peak during the build, above the resident size before it

    std::string name() const { return stats.name(); }  // "cartesian_grid", ...: the benchmarks' JSON keys
    std::uint64_t bytes() const { return built.bytes(); }
    // Locates points[i] into out[i] on `threads` threads, adding the work to `counters`; with
    // `neighbours`, coherently (each point walks from the previous one's cell).
    void locate(const CellMeshView& mesh, std::span<const Vec3f> points, std::span<std::uint32_t> out,
                LocateCounters& counters, unsigned threads, std::span<const std::uint32_t> neighbours = {}) const {
        built.locate_batch(mesh, points, out, counters, threads, neighbours);
    }
};

// Builds `kind` over the part's stored bounds and measures its build. StructureParams' defaults
// are the paper's parameters; the caller sets the threads and any parameter a sweep varies.
inline Structure build_measured(StructureKind kind, const PreparedPart& part, const StructureParams& params) {
    reset_peak();
    const double before = resident_mib();
    BuiltStructure built = build_structure(kind, part.bounds, params);
    const double peak = peak_mib() - before;
    StructureStats stats = built.stats(part.mesh.view(), part.bounds);
    return {std::move(built), std::move(stats), peak};
}

// The kind named by its key ("cartesian_grid", ...), as the benchmarks' options give it.
inline StructureKind structure_kind_by_key(const std::string& key) {
    const auto kind = parse_structure_key(key);
    if (!kind) throw std::runtime_error("unknown structure '" + key + "'");
    return *kind;
}

// ---- The view's samples.

struct ViewConfig {
    std::uint32_t width = 768;   // the paper's image size (section 7)
    std::uint32_t height = 768;
    double step = 0.0;           // sampling distance, axis-frame units
    std::uint32_t stride = 1;    // keep pixels (K·i + K/2, K·j + K/2)
};

struct ViewSamples {
    ViewConfig view;
    std::vector<Vec3f> points;          // the subset's samples, ray by ray, front to back
    std::uint64_t rays = 0, rays_hit = 0;   // of the subset
    std::uint64_t frame_samples = 0;    // samples of the full frame (every pixel)
    std::uint64_t frame_rays_hit = 0;
    std::uint64_t truncated_rays = 0;   // rays stopped by the per-ray sample cap (full frame)

    double frame_scale() const { return points.empty() ? 0.0 : double(frame_samples) / double(points.size()); }
};

namespace detail {

// Visits the samples of pixel (x, y): emit(p) per sample; returns false where the ray misses.
template <class Emit>
bool march_pixel(const RayGenerator<float>& gen, const AabbF& box, float step, std::uint32_t x, std::uint32_t y,
                 bool& truncated, Emit&& emit) {
    const Ray<float> ray = generate_ray(gen, x, y);
    RayInterval<float> iv;
    if (!intersect_ray_aabb(ray.origin, ray.direction, box, iv)) return false;
    const std::uint32_t first = first_sample_index(iv.t0, step);
    truncated = false;
    for (std::uint32_t i = 0;; ++i) {
        const std::uint32_t k = first + i;
        if (k >= kMaxSampleIndex || i == kDefaultMaxSamplesPerRay) {
            truncated = true;
            break;
        }
        const float t = sample_t(k, step);
        if (!(t < iv.t1)) break;
        emit(ray.origin + t * ray.direction);
    }
    return true;
}

}  // namespace detail

// Samples of the full frame (every pixel), counted without storing them.
inline void count_frame(const AabbD& box, const ViewConfig& view, ViewSamples& out) {
    const Camera cam = default_camera_for(box, double(view.width) / double(view.height));
    const RayGenerator<float> gen = make_ray_generator<float>(cam, view.width, view.height);
    const AabbF fbox = outward_float_box(box);
    const float step = static_cast<float>(view.step);
    out.frame_samples = out.frame_rays_hit = out.truncated_rays = 0;
    for (std::uint32_t y = 0; y < view.height; ++y)
        for (std::uint32_t x = 0; x < view.width; ++x) {
            bool truncated = false;
            std::uint64_t n = 0;
            if (detail::march_pixel(gen, fbox, step, x, y, truncated, [&](Vec3f) { ++n; })) ++out.frame_rays_hit;
            out.frame_samples += n;
            out.truncated_rays += truncated ? 1 : 0;
        }
}

inline ViewSamples make_view_samples(const AabbD& box, const ViewConfig& view) {
    if (view.stride == 0 || view.width == 0 || view.height == 0 || !(view.step > 0.0))
        throw std::runtime_error("view: stride, size and step must be positive");
    ViewSamples s;
    s.view = view;
    const Camera cam = default_camera_for(box, double(view.width) / double(view.height));
    const RayGenerator<float> gen = make_ray_generator<float>(cam, view.width, view.height);
    const AabbF fbox = outward_float_box(box);
    const float step = static_cast<float>(view.step);
    const std::uint32_t k = view.stride;
    for (std::uint32_t y = k / 2; y < view.height; y += k)
        for (std::uint32_t x = k / 2; x < view.width; x += k) {
            ++s.rays;
            bool truncated = false;
            if (detail::march_pixel(gen, fbox, step, x, y, truncated, [&](Vec3f p) { s.points.push_back(p); }))
                ++s.rays_hit;
        }
    count_frame(box, view, s);
    return s;
}

// The largest stride whose subset still holds at least `min_samples` samples (1: the full frame).
inline std::uint32_t stride_for(const AabbD& box, ViewConfig view, std::uint64_t min_samples) {
    ViewSamples full;
    count_frame(box, view, full);
    if (full.frame_samples <= min_samples) return 1;
    auto subset = [&](std::uint32_t k) {
        const Camera cam = default_camera_for(box, double(view.width) / double(view.height));
        const RayGenerator<float> gen = make_ray_generator<float>(cam, view.width, view.height);
        const AabbF fbox = outward_float_box(box);
        std::uint64_t n = 0;
        for (std::uint32_t y = k / 2; y < view.height; y += k)
            for (std::uint32_t x = k / 2; x < view.width; x += k) {
                bool truncated = false;
                detail::march_pixel(gen, fbox, static_cast<float>(view.step), x, y, truncated, [&](Vec3f) { ++n; });
            }
        return n;
    };
    std::uint32_t k = std::max<std::uint32_t>(
        1, static_cast<std::uint32_t>(std::floor(std::sqrt(double(full.frame_samples) / double(min_samples)))));
    while (k > 1 && subset(k) < min_samples) --k;
    return k;
}

// ---- Printing.

inline double ratio(double num, double den) { return den != 0.0 ? num / den : 0.0; }

}  // namespace cylacc::bench
