#include "runtime/vulkan/compute_kernel.h"

#include <algorithm>
#include <cassert>
#include <chrono>

#include "runtime/vulkan/vulkan_context.h"
#include "runtime/vulkan/vulkan_error.h"

namespace cylacc {
namespace {

std::uint32_t round_up(std::uint32_t v, std::uint32_t multiple) { return (v + multiple - 1) / multiple * multiple; }

// Ticks between two raw timestamps; counters with fewer than 64 valid bits wrap.
std::uint64_t tick_difference(std::uint64_t first, std::uint64_t last, std::uint32_t valid_bits) {
    const std::uint64_t mask = valid_bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << valid_bits) - 1;
    return (last - first) & mask;
}

}  // namespace

std::vector<Tile> plan_tiles(std::uint32_t width, std::uint32_t height, std::uint32_t tile_width,
                             std::uint32_t tile_height, std::array<std::uint32_t, 2> local_size) {
    assert(local_size[0] > 0 && local_size[1] > 0);
    const std::uint32_t tw = round_up(std::max(tile_width, 1u), local_size[0]);
    const std::uint32_t th = round_up(std::max(tile_height, 1u), local_size[1]);
    std::vector<Tile> tiles;
    for (std::uint32_t y = 0; y < height; y += th) {
        for (std::uint32_t x = 0; x < width; x += tw) {
            tiles.push_back({x, y, std::min(tw, width - x), std::min(th, height - y)});
        }
    }
    return tiles;
}

ComputeKernel::ComputeKernel(VulkanContext& context, std::span<const std::uint32_t> spirv, Config config)
    : context_(context), config_(std::move(config)) {
    const VkPhysicalDeviceLimits& limits = context_.limits();
    const std::string& name = config_.name;
    auto fail = [&](const std::string& problem) {
        return VulkanError("vkCreateComputePipelines", name + ", " + problem, VK_ERROR_FEATURE_NOT_PRESENT);
    };
    if (config_.push_constant_bytes % 4 != 0 || config_.push_constant_bytes > limits.maxPushConstantsSize) {
        throw fail(std::to_string(config_.push_constant_bytes) + " push-constant bytes (limit " +
                   std::to_string(limits.maxPushConstantsSize) + ", multiple of 4)");
    }
    const auto [lx, ly] = config_.local_size;
    if (lx == 0 || ly == 0 || lx > limits.maxComputeWorkGroupSize[0] || ly > limits.maxComputeWorkGroupSize[1] ||
        std::uint64_t{lx} * ly > limits.maxComputeWorkGroupInvocations) {
        throw fail("workgroup " + std::to_string(lx) + "x" + std::to_string(ly) + " beyond the device's limits");
    }
    VkDevice device = context_.device();

    VkShaderModuleCreateInfo module_info{};
    module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    module_info.codeSize = spirv.size_bytes();
    module_info.pCode = spirv.data();
    try {
        vk_check(vkCreateShaderModule(device, &module_info, nullptr, &module_), "vkCreateShaderModule",
                 [&] { return name; });

        VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, config_.push_constant_bytes};
        VkPipelineLayoutCreateInfo layout_info{};
        layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        layout_info.pushConstantRangeCount = config_.push_constant_bytes > 0 ? 1 : 0;
        layout_info.pPushConstantRanges = &range;
        vk_check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_), "vkCreatePipelineLayout",
                 [&] { return name; });

        std::vector<std::uint32_t> values{lx, ly};
        std::vector<VkSpecializationMapEntry> entries{{0, 0, 4}, {1, 4, 4}};
        for (const SpecConstant& c : config_.spec_constants) {
            assert(c.id >= 2);
            entries.push_back({c.id, static_cast<std::uint32_t>(values.size() * 4), 4});
            values.push_back(c.value);
        }
        VkSpecializationInfo spec{};
        spec.mapEntryCount = static_cast<std::uint32_t>(entries.size());
        spec.pMapEntries = entries.data();
        spec.dataSize = values.size() * 4;
        spec.pData = values.data();

        VkComputePipelineCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
        // vkCmdDispatchBase with a non-zero base needs this flag.
        info.flags = VK_PIPELINE_CREATE_DISPATCH_BASE_BIT;
        info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        info.stage.module = module_;
        info.stage.pName = "main";
        info.stage.pSpecializationInfo = &spec;
        info.layout = layout_;
        vk_check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_),
                 "vkCreateComputePipelines", [&] { return name; });
    } catch (...) {
        vkDestroyPipelineLayout(device, layout_, nullptr);
        vkDestroyShaderModule(device, module_, nullptr);
        throw;
    }
}

ComputeKernel::~ComputeKernel() {
    VkDevice device = context_.device();
    vkDestroyPipeline(device, pipeline_, nullptr);
    vkDestroyPipelineLayout(device, layout_, nullptr);
    vkDestroyShaderModule(device, module_, nullptr);
}

DispatchStats ComputeKernel::dispatch_image(std::uint32_t width, std::uint32_t height,
                                            std::span<const std::byte> push_constants, const DispatchConfig& config) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    assert(push_constants.size() == config_.push_constant_bytes);
    const auto [lx, ly] = config_.local_size;
    const std::vector<Tile> tiles = plan_tiles(width, height, config.tile_width, config.tile_height, config_.local_size);
    const std::uint32_t per_submit = std::max(config.tiles_per_submit, 1u);
    const bool timestamps = config.timestamps && context_.timestamp_valid_bits() > 0;
    VkDevice device = context_.device();

    DispatchStats stats;
    stats.tiles = tiles.size();
    VkQueryPool pool = VK_NULL_HANDLE;
    const std::uint32_t query_count = per_submit + 1;
    if (timestamps) {
        VkQueryPoolCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
        info.queryType = VK_QUERY_TYPE_TIMESTAMP;
        info.queryCount = query_count;
        vk_check(vkCreateQueryPool(device, &info, nullptr, &pool), "vkCreateQueryPool", [&] { return config_.name; });
        stats.gpu_seconds = 0.0;
    }
    try {
        std::vector<std::uint64_t> ticks(query_count);
        for (std::size_t first = 0; first < tiles.size(); first += per_submit) {
            const std::size_t last = std::min(tiles.size(), first + per_submit);
            context_.submit_and_wait(config_.name + " tiles " + std::to_string(first) + "-" + std::to_string(last - 1),
                                     [&](VkCommandBuffer cmd) {
                if (timestamps) {
                    vkCmdResetQueryPool(cmd, pool, 0, query_count);
                    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool, 0);
                }
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
                if (!push_constants.empty()) {
                    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0,
                                       static_cast<std::uint32_t>(push_constants.size()), push_constants.data());
                }
                // No barrier between tiles: each writes only its own pixels and reads only data
                // written before this submission.
                for (std::size_t t = first; t < last; ++t) {
                    const Tile& tile = tiles[t];
                    vkCmdDispatchBase(cmd, tile.x0 / lx, tile.y0 / ly, 0, (tile.width + lx - 1) / lx,
                                      (tile.height + ly - 1) / ly, 1);
                    if (timestamps) {
                        // Written once every earlier command, this tile included, has finished.
                        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool,
                                            static_cast<std::uint32_t>(t - first + 1));
                    }
                }
                // Orders the kernel's shader writes before the host's reads of the results (after
                // the fence wait) and before the reads and writes of later dispatches.
                VkMemoryBarrier barrier{};
                barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
                barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
                barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
                vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                                     VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &barrier,
                                     0, nullptr, 0, nullptr);
            });
            ++stats.submits;
            if (timestamps) {
                const auto n = static_cast<std::uint32_t>(last - first + 1);
                vk_check(vkGetQueryPoolResults(device, pool, 0, n, n * sizeof(std::uint64_t), ticks.data(),
                                               sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                         "vkGetQueryPoolResults", [&] { return config_.name; });
                const double ns_per_tick = context_.timestamp_period_ns();
                const std::uint32_t bits = context_.timestamp_valid_bits();
                for (std::uint32_t k = 1; k < n; ++k) {
                    stats.tile_gpu_seconds.push_back(static_cast<double>(tick_difference(ticks[k - 1], ticks[k], bits)) *
                                                     ns_per_tick * 1e-9);
                }
                *stats.gpu_seconds +=
                    static_cast<double>(tick_difference(ticks[0], ticks[n - 1], bits)) * ns_per_tick * 1e-9;
            }
        }
    } catch (...) {
        vkDestroyQueryPool(device, pool, nullptr);
        throw;
    }
    vkDestroyQueryPool(device, pool, nullptr);
    stats.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return stats;
}

}  // namespace cylacc
