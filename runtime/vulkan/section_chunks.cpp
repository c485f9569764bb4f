#include "runtime/vulkan/section_chunks.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <optional>
#include <string>

#include "format/common/error.h"
#include "format/geometry/gpu_shared.h"

namespace cylacc {

std::size_t SectionChunks::chunk_size(std::size_t chunk, std::size_t total_bytes) const {
    assert(chunk < chunk_count);
    return std::min(chunk_bytes, total_bytes - chunk_offset(chunk));
}

SectionChunks plan_section_chunks(const std::string& name, std::size_t bytes, std::uint32_t stride,
                                  std::size_t max_chunk_bytes, std::size_t alignment) {
    assert(stride > 0 && alignment > 0 && max_chunk_bytes > 0);
    if (bytes % stride != 0) {
        throw InputError(name, std::to_string(bytes) + " bytes is not a whole number of " + std::to_string(stride) +
                                   "-byte elements");
    }
    SectionChunks plan;
    plan.element_count = bytes / stride;
    // The shader indexes elements with a u32.
    if (plan.element_count > std::numeric_limits<std::uint32_t>::max()) {
        throw InputError(name, std::to_string(plan.element_count) + " elements, more than a u32 index reaches");
    }
    if (bytes <= max_chunk_bytes) {
        plan.shift = gpu::kSectionUnsplit;
        plan.chunk_bytes = bytes;
        plan.chunk_count = 1;
        return plan;
    }
    // The largest 2^shift * stride that fits and is a multiple of the alignment.
    std::optional<std::uint32_t> best;
    for (std::uint32_t shift = 0; shift < gpu::kSectionUnsplit; ++shift) {
        const std::uint64_t chunk = std::uint64_t{stride} << shift;
        if (chunk > max_chunk_bytes) {
            break;
        }
        if (chunk % alignment == 0) {
            best = shift;
        }
    }
    if (!best) {
        throw InputError(name, "no chunk of 2^k " + std::to_string(stride) + "-byte elements, a multiple of " +
                                   std::to_string(alignment) + " bytes, fits in " + std::to_string(max_chunk_bytes) +
                                   " bytes");
    }
    plan.shift = *best;
    plan.chunk_bytes = std::size_t{stride} << plan.shift;
    plan.chunk_count = (bytes + plan.chunk_bytes - 1) / plan.chunk_bytes;
    return plan;
}

}  // namespace cylacc
