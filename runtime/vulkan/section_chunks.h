#pragma once
// How a section too large for one allocation is split (format/geometry/gpu_shared.h, SectionBinding).
// Chunks hold 2^shift whole elements, so the shader finds element i in chunk i >> shift at
// (i & (2^shift - 1)) * stride with a shift and a mask, no division, and no element straddles two
// allocations. Each chunk's byte size is a multiple of `alignment`, so a chunk of a page-aligned
// host range starts page-aligned too and can be imported on its own.
#include <cstddef>
#include <cstdint>
#include <string>

namespace cylacc {

struct SectionChunks {
    std::uint32_t shift = 0;          // log2 elements per chunk; gpu::kSectionUnsplit if one chunk
    std::size_t chunk_bytes = 0;      // bytes of every chunk but the last
    std::size_t chunk_count = 0;      // 1 when unsplit
    std::uint64_t element_count = 0;  // bytes / stride

    bool split() const { return chunk_count > 1; }
    std::size_t chunk_offset(std::size_t chunk) const { return chunk * chunk_bytes; }
    std::size_t chunk_size(std::size_t chunk, std::size_t total_bytes) const;
};

// Throws InputError(name, ...) when bytes is not a whole number of elements, when an element index
// would not fit the shader's u32, or when no power-of-two chunk of whole elements, a multiple of
// `alignment`, fits in `max_chunk_bytes`.
SectionChunks plan_section_chunks(const std::string& name, std::size_t bytes, std::uint32_t stride,
                                  std::size_t max_chunk_bytes, std::size_t alignment);

}  // namespace cylacc
