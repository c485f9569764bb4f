#pragma once
// One render of one archive, as cylacc-render (and its --sweep) runs it: choose the structure,
// field, frame, camera and transfer function, render on the Vulkan device or on the CPU
// reference path, and report what it cost. The tool's main() only parses options into a
// RenderRequest and prints a RenderOutcome.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "format/scene_archive.h"
#include "format/structure_kind.h"
#include "runtime/camera.h"
#include "runtime/cpu_renderer.h"
#include "runtime/gpu_renderer.h"
#include "runtime/image.h"
#include "runtime/transfer_function.h"

namespace cylacc {

enum class RenderDevice { gpu, cpu };

struct RenderRequest {
    std::optional<StructureKind> structure;  // unset: the best stored one (cyl-bvh first)
    std::optional<std::string> field;        // unset: the archive's first field
    std::optional<std::uint32_t> frame;      // unset: the field's first stored frame
    std::uint32_t width = 512;
    std::uint32_t height = 512;
    double step = 0;                         // 0: the part's diagonal / 512
    double reference_step = 0;               // 0: likewise; fixes the look across steps
    CameraSpec camera;                       // empty: the default view of the part
    std::string tf = "viridis";              // built-in name or a file
    std::optional<std::pair<double, double>> range;  // unset: the field frame's min and max
    RenderDevice device = RenderDevice::gpu;
    Interpolation interpolation = Interpolation::kTrilinear;
    double termination_alpha = kDefaultTerminationAlpha;
    bool counters = true;                    // per-pixel counter channels
    bool validation = false;                 // Khronos validation layer on the Vulkan path
    std::string gpu_name;                    // device name substring; empty: the best device
    unsigned threads = 0;                    // CPU path; 0: all
};

struct RenderOutcome {
    Image image;
    RenderStats stats;
    StructureKind structure = StructureKind::cyl_bvh;
    std::string field;
    std::uint32_t frame = 0;
    std::pair<double, double> range{0, 1};
    Camera camera;
    AabbD part_bounds;
    std::string device;        // Vulkan device and driver, or "cpu (double precision), N threads"
    double archive_open_seconds = 0;  // map, container pass, checksums, content checks (set by the caller)
    std::string load;          // per-section load path (imported / staged), GPU only
    double load_seconds = 0;
    std::optional<double> gpu_seconds;
    std::uint32_t gpu_passes = 0;  // resumable-marching passes (GpuRenderResult::passes); 0 on the CPU
    double wall_seconds = 0;   // the render alone, without loading
    std::uint64_t not_converged = 0;
    std::uint64_t rays_cut_short = 0;
    std::uint64_t validation_messages = 0;
};

// The stored structure the request names, or the best one stored. Throws InputError naming the
// archive and the structures it holds when the requested one is absent.
StructureKind choose_structure(const SceneArchive& archive, std::optional<StructureKind> requested);

// The axis-frame box of the mesh positions: what rays are clipped to.
AabbD part_bounds(const CellMeshView& mesh);

RenderOutcome render_archive(const SceneArchive& archive, const RenderRequest& request);

nlohmann::json to_json(const RenderOutcome& outcome);
std::string to_text(const RenderOutcome& outcome);

}  // namespace cylacc
