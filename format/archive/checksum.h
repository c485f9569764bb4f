#pragma once
// The archive's checksum: xxHash3-64 with seed 0 (libxxhash's XXH3_64bits), for the header, the
// section table and each section's stored bytes. It catches damage, not tampering.
#include <cstddef>
#include <cstdint>
#include <span>

namespace cylacc {

std::uint64_t checksum64(std::span<const std::byte> bytes);

}  // namespace cylacc
