#pragma once
// What a render gives back, whichever renderer made it: the image, the frame's totals (the
// paper's indicators, section 7), the kernel's own counts, timings and where it ran.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "runtime/image/image.h"

namespace cylacc {

// Names of the per-pixel counter channels (UINT, saturating at 2^32 − 1).
inline constexpr const char* kChannelSamplesTaken = "samples_taken";
inline constexpr const char* kChannelCellsTested = "cells_tested";
inline constexpr const char* kChannelInternalNodes = "internal_nodes_visited";
inline constexpr const char* kChannelLeafNodes = "leaf_nodes_visited";

// The four counter channels of an image, one UINT value per pixel each.
struct CounterChannels {
    ImageChannel* samples = nullptr;
    ImageChannel* cells = nullptr;
    ImageChannel* internal = nullptr;
    ImageChannel* leaves = nullptr;

    void set(std::size_t pixel, std::uint32_t samples_taken, std::uint32_t cells_tested,
             std::uint32_t internal_nodes, std::uint32_t leaf_nodes) const;
};
// Adds them to `image`, in kChannel* order.
CounterChannels add_counter_channels(Image& image);

// Frame totals.
struct RenderStats {
    std::uint64_t rays = 0;
    std::uint64_t rays_hit = 0;         // rays that met the part's box
    std::uint64_t rays_terminated = 0;  // stopped early, pixel saturated
    std::uint64_t rays_truncated = 0;   // stopped by max_samples_per_ray
    std::uint64_t samples = 0;          // sample positions, one point-location query each
    std::uint64_t samples_found = 0;    // samples the sample function gave a value
    std::uint64_t cells_tested = 0;
    std::uint64_t internal_nodes_visited = 0;
    std::uint64_t leaf_nodes_visited = 0;
    // Coherent location: samples their hint cell contained, steps to a neighbour, walks that gave
    // up (the structure answered). Zero when the render did not walk.
    std::uint64_t hint_hits = 0;
    std::uint64_t walk_steps = 0;
    std::uint64_t fallbacks = 0;
    bool coherent = false;              // the render walked (settings.coherent and a cell_neighbours section)
    double step = 0;                    // the step used (after defaults)
    double reference_step = 0;
    double seconds = 0;                 // wall clock of the render
};

// The frame totals and what the GPU kernel counts beside them. The CPU path leaves the
// kernel's counts at 0: its sample function takes the float coordinates where the double
// predicate gives up, and it reads trusted data.
struct RenderTotals {
    RenderStats frame;                    // zero work on the GPU with counters off
    std::uint64_t not_converged = 0;      // predicate gave up on a sample's cell
    std::uint64_t invalid_references = 0; // hostile data: index out of range, stack or loop bound
    // Rays the driver stopped before any exit condition (gpu::kRayCutShort: lavapipe's limit of
    // 65535 loop iterations per invocation); their pixels and counters are incomplete. Passes
    // keep each invocation far below the limit, so this stays 0 short of hostile data.
    std::uint64_t rays_cut_short = 0;
};

struct RenderResult {
    Image image;  // RGBA, plus kChannelSamplesTaken ... kChannelLeafNodes with counters on
    RenderTotals stats;
    std::optional<double> gpu_seconds;  // timestamps, all tiles of all passes; unset on the CPU
    std::uint32_t passes = 0;           // GPU dispatches of the whole image until every ray was done
    double wall_seconds = 0;            // the render alone: on the GPU parameters, dispatch and read-back
    std::string device;                 // DeviceInfo::summary(), or the CPU reference and its threads
    std::string load;                   // GpuScene::load_summary(); empty on the CPU
    double load_seconds = 0;
};

}  // namespace cylacc
