#pragma once
// Shared by the runtime tests: the self-test kernel (shaders/section_gather.comp) with its CPU
// reference, beside the validated context (tests/runtime/validated_context.h).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "runtime/vulkan/compute_kernel.h"
#include "runtime/vulkan/device_buffer.h"
#include "runtime/vulkan/vulkan_context.h"
#include "shaders/section_gather.h"
#include "shaders/section_gather.spv.h"
#include "tests/runtime/validated_context.h"

namespace cylacc::test {

// Odd, distinct-looking values, so an unwritten pixel (0) or a wrong index shows.
inline std::vector<std::uint32_t> pattern(std::size_t count, std::uint32_t seed = 0x9e3779b9u) {
    std::vector<std::uint32_t> v(count);
    std::uint32_t x = seed;
    for (std::size_t i = 0; i < count; ++i) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        v[i] = x | 1u;
    }
    return v;
}

// What shaders/section_gather.h says pixel p computes, written from that description.
inline std::vector<std::uint32_t> cpu_gather(std::span<const std::uint32_t> source, std::uint32_t width,
                                             std::uint32_t height, std::uint32_t multiplier, std::uint32_t salt) {
    std::vector<std::uint32_t> out(std::size_t{width} * height);
    for (std::uint32_t p = 0; p < width * height; ++p) {
        const std::uint32_t i = (p * multiplier + salt) % static_cast<std::uint32_t>(source.size());
        out[p] = source[i] + p;
    }
    return out;
}

struct GatherRun {
    std::vector<std::uint32_t> pixels;
    DispatchStats stats;
};

inline GatherRun gpu_gather(VulkanContext& context, const DeviceBuffer& source, std::uint32_t width,
                            std::uint32_t height, std::uint32_t multiplier, std::uint32_t salt,
                            const ComputeKernel::DispatchConfig& dispatch = {}) {
    ComputeKernel::Config config;
    config.name = "section_gather";
    config.spec_constants = {{gpu::kSectionGatherSaltId, salt}};
    config.push_constant_bytes = sizeof(gpu::SectionGatherParams);
    ComputeKernel kernel(context, shaders::section_gather(), config);

    DeviceBuffer results = DeviceBuffer::output(context, "results", std::size_t{width} * height * 4);
    gpu::SectionGatherParams params{};
    params.image = {width, height, multiplier, 0};
    params.source = source.binding();
    params.results = {results.address(), 0};
    GatherRun run;
    run.stats = kernel.dispatch_image(width, height, params, dispatch);
    run.pixels.resize(std::size_t{width} * height);
    std::memcpy(run.pixels.data(), results.host_bytes().data(), run.pixels.size() * 4);
    return run;
}

inline std::span<const std::byte> bytes_of(std::span<const std::uint32_t> v) { return std::as_bytes(v); }

}  // namespace cylacc::test
