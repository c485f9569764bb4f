#pragma once
// The zstd codec of cold sections: one frame per section, its content size recorded, so a
// reader knows the exact size before it allocates and can refuse a frame that claims otherwise.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cylacc {

std::vector<std::byte> zstd_compress(std::span<const std::byte> bytes, int level);

// Decompresses `frame` into `out` (resized to `declared` bytes) if it is exactly one zstd frame
// whose recorded content size is `declared` and which decodes to exactly that many bytes.
// Returns "" on success, else what is wrong. The caller checks `declared` against its cap
// before calling: nothing larger is ever allocated.
std::string zstd_decompress_exact(std::span<const std::byte> frame, std::uint64_t declared,
                                  std::vector<std::byte>& out);

}  // namespace cylacc
