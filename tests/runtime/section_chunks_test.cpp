// Pins runtime/vulkan/section_chunks.*: how a section too large for one allocation is split.
#include <catch2/catch.hpp>

#include "format/common/error.h"
#include "format/geometry/gpu_shared.h"
#include "runtime/vulkan/section_chunks.h"

using namespace cylacc;

TEST_CASE("section chunks: a section that fits one allocation is not split") {
    const SectionChunks c = plan_section_chunks("s", 1000 * 12, 12, 1 << 20, 4096);
    CHECK(!c.split());
    CHECK(c.shift == gpu::kSectionUnsplit);
    CHECK(c.chunk_count == 1);
    CHECK(c.element_count == 1000);
    CHECK(c.chunk_size(0, 12000) == 12000);
}

TEST_CASE("section chunks: chunks hold 2^k whole elements and are multiples of the alignment") {
    // 32-byte nodes, 1 MiB limit: 2^15 nodes = 1 MiB exactly.
    const std::size_t bytes = (std::size_t{1} << 20) * 3 + 32 * 5;
    const SectionChunks nodes = plan_section_chunks("nodes", bytes, 32, 1 << 20, 4096);
    CHECK(nodes.shift == 15);
    CHECK(nodes.chunk_bytes == std::size_t{1} << 20);
    CHECK(nodes.chunk_count == 4);
    CHECK(nodes.chunk_size(3, bytes) == 32 * 5);

    // 12-byte positions, 1 MiB limit: 12 * 2^17 > 1 MiB, 12 * 2^16 = 786432 = 192 * 4096.
    const SectionChunks positions = plan_section_chunks("positions", 12 * 100000, 12, 1 << 20, 4096);
    CHECK(positions.shift == 16);
    CHECK(positions.chunk_bytes == 786432);
    CHECK(positions.chunk_count == 2);  // 100000 elements / 65536 per chunk, rounded up
    // Element i lives in chunk i >> shift at (i & mask) * stride: check the last one.
    const std::size_t last = 99999;
    CHECK((last >> positions.shift) == 1);
    CHECK(positions.chunk_offset(1) + (last & ((1u << positions.shift) - 1)) * 12 == last * 12);
    // 24-byte elements never give a 4096 multiple below 2^9 elements: the limit must allow 12 KiB.
    const SectionChunks boxes = plan_section_chunks("boxes", 24 * 5000, 24, 16384, 4096);
    CHECK(boxes.chunk_bytes == 24 * 512);
}

TEST_CASE("section chunks: impossible requests fail naming the section") {
    CHECK_THROWS_WITH(plan_section_chunks("hexes", 100, 32, 1 << 20, 4096), Catch::StartsWith("hexes: 100 bytes"));
    // A limit below the alignment leaves no chunk size.
    CHECK_THROWS_WITH(plan_section_chunks("refs", 8192, 4, 2048, 4096), Catch::Contains("no chunk"));
    // More elements than the shader's u32 index reaches.
    CHECK_THROWS_WITH(plan_section_chunks("field", (std::size_t{1} << 32) * 1, 1, std::size_t{1} << 40, 4096),
                      Catch::Contains("u32 index"));
}
