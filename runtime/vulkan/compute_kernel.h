#pragma once
// One compute shader, ready to run over a 2D image: pipeline from embedded SPIR-V
// (generated/shaders/<name>.spv.h), specialization constants, push constants, no descriptor
// sets (kernels reach every buffer through device addresses, device_buffer.h).
//
// The image is dispatched in tiles with vkCmdDispatchBase, so gl_GlobalInvocationID is the
// pixel itself and a shader needs no tile origin; a few tiles go into one submission and the
// host waits for each, so no single submission runs long enough to trip a display driver's
// watchdog (about 2 s on desktop systems). Each tile is bracketed by timestamp queries, scaled
// by timestampPeriod; the wall clock is measured too.
//
// Shader contract: `layout(local_size_x_id = 0, local_size_y_id = 1) in;` (the runtime sets the
// workgroup size), specialization constants of its own from id 2, and a push-constant block of
// at most push_constant_bytes. It must return for pixels outside the image, as edge tiles
// overhang it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace cylacc {

class VulkanContext;

struct SpecConstant {
    std::uint32_t id = 0;  // constant_id in the shader; 0 and 1 are the workgroup size
    std::uint32_t value = 0;
};

// A rectangle of pixels; x0, y0 are multiples of the workgroup size.
struct Tile {
    std::uint32_t x0 = 0, y0 = 0, width = 0, height = 0;
    friend bool operator==(const Tile&, const Tile&) = default;
};

// Row-major tiles covering width x height; interior tiles are tile_width x tile_height (rounded
// up to whole workgroups), those on the right and bottom edge are clipped to the image.
std::vector<Tile> plan_tiles(std::uint32_t width, std::uint32_t height, std::uint32_t tile_width,
                             std::uint32_t tile_height, std::array<std::uint32_t, 2> local_size);

struct DispatchStats {
    std::size_t tiles = 0;
    std::size_t submits = 0;
    double wall_seconds = 0;  // recording, submission and waiting, all tiles
    // Device time, summed over submissions (first timestamp to last of each); empty when the
    // queue has no timestamps or they were turned off.
    std::optional<double> gpu_seconds;
    std::vector<double> tile_gpu_seconds;  // per tile, in plan_tiles order
};

class ComputeKernel {
public:
    struct Config {
        std::string name;                                // in errors and reports
        std::array<std::uint32_t, 2> local_size{8, 8};  // specialization constants 0 and 1
        std::vector<SpecConstant> spec_constants;        // the shader's own, ids from 2 on
        std::uint32_t push_constant_bytes = 0;           // a multiple of 4, <= maxPushConstantsSize
    };
    struct DispatchConfig {
        // 256 x 256 pixels keeps one tile of the render kernel in the tens of milliseconds on
        // a mid-range GPU; lavapipe wants smaller tiles for the same time.
        std::uint32_t tile_width = 256;
        std::uint32_t tile_height = 256;
        std::uint32_t tiles_per_submit = 4;
        bool timestamps = true;
    };

    ComputeKernel(VulkanContext& context, std::span<const std::uint32_t> spirv, Config config);
    ComputeKernel(const ComputeKernel&) = delete;
    ComputeKernel& operator=(const ComputeKernel&) = delete;
    ~ComputeKernel();

    // Runs the kernel over every pixel of width x height and waits for it. `push_constants`
    // (exactly push_constant_bytes) is the same for every tile. The device's writes are visible
    // to the host and to later dispatches when this returns.
    DispatchStats dispatch_image(std::uint32_t width, std::uint32_t height, std::span<const std::byte> push_constants,
                                 const DispatchConfig& config);
    DispatchStats dispatch_image(std::uint32_t width, std::uint32_t height, std::span<const std::byte> push_constants) {
        return dispatch_image(width, height, push_constants, DispatchConfig{});
    }
    template <class Params>
    DispatchStats dispatch_image(std::uint32_t width, std::uint32_t height, const Params& params,
                                 const DispatchConfig& config) {
        return dispatch_image(width, height, std::as_bytes(std::span(&params, 1)), config);
    }

    const Config& config() const { return config_; }

private:
    VulkanContext& context_;
    Config config_;
    VkShaderModule module_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace cylacc
