#pragma once
// One render of one archive, as cylacc-render (and its --sweep) runs it: choose the structure,
// field, frame, camera and transfer function, render on the Vulkan device or on the CPU
// reference path, and report what it cost. The tool's main() only parses options into a
// RenderRequest and prints a RenderOutcome; the sweep renders many requests through one
// RenderContext.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "format/archive/scene_archive.h"
#include "format/archive/structure_kind.h"
#include "runtime/render/camera.h"
#include "runtime/render/cpu_renderer.h"
#include "runtime/render/gpu_renderer.h"
#include "runtime/image/image.h"
#include "runtime/render/render_context.h"
#include "runtime/render/render_result.h"
#include "runtime/render/render_settings.h"
#include "runtime/render/transfer_function.h"
#include "runtime/vulkan/vulkan_context.h"

namespace cylacc {

enum class RenderDevice { gpu, cpu };

struct RenderRequest {
    RenderSettings settings;                 // size, steps, termination, interpolation, counters
    std::optional<StructureKind> structure;  // unset: the best stored one (cyl-bvh first)
    std::optional<std::string> field;        // unset: the archive's first field
    std::optional<std::uint32_t> frame;      // unset: the field's first stored frame
    CameraSpec camera;                       // empty: the default view of the part
    std::string tf = "viridis";              // built-in name or a file
    std::optional<std::string> opacity;      // an opacity preset replacing the tf's opacity
    std::optional<std::pair<double, double>> range;  // unset: the field frame's min and max
    RenderDevice device = RenderDevice::gpu;
    bool validation = false;                 // Khronos validation layer on the Vulkan path
    std::string gpu_name;                    // device name substring; empty: the best device
    unsigned threads = 0;                    // CPU path; 0: all
};

struct RenderOutcome {
    RenderResult result;  // image, totals, timings, device and load path
    // What was rendered, every default resolved.
    StructureKind structure = StructureKind::cyl_bvh;
    std::string field;
    std::uint32_t frame = 0;
    // The archive's time of the frame; unset when the field's times are only its frame numbers
    // (what the bake stores when the input gave no times).
    std::optional<double> frame_time;
    std::pair<double, double> range{0, 1};
    TransferFunction tf;    // with its range set
    Camera camera;
    AabbD part_bounds;
    double archive_open_seconds = 0;  // map, container pass, checksums, content checks (set by the caller)
    std::uint64_t validation_messages = 0;  // of the context, up to the end of this render
};

// The stored frame a request renders (its field's first without --frame). Throws InputError
// naming the stored frames when the requested one is absent, as render_archive does.
std::uint32_t choose_frame(const SceneArchive& archive, const RenderRequest& request);

// The axis-frame box of the mesh positions: what rays are clipped to.
AabbD part_bounds(const CellMeshView& mesh);
// The archive's: the mesh's, or for a periodic sector the box of the whole wheel.
AabbD part_bounds(const SceneArchive& archive);

// The Vulkan device a request names: its gpu_name and validation.
VulkanContext::Config vulkan_config(const RenderRequest& request);

// Checks the request (InputError naming the option), resolves every default, and renders on the
// CPU or, through a RenderContext made for this one render, on the Vulkan device.
RenderOutcome render_archive(const SceneArchive& archive, const RenderRequest& request);
// The same for context.archive(), the GPU path through `context`, whose device then stands for
// the request's gpu_name and validation: many renders, one device and one upload per scene.
RenderOutcome render_archive(RenderContext& context, const RenderRequest& request);

nlohmann::json to_json(const RenderOutcome& outcome);
std::string to_text(const RenderOutcome& outcome);

}  // namespace cylacc
