#include "format/archive/archive_codec.h"

#include <zstd.h>

#include <stdexcept>

namespace cylacc {

std::vector<std::byte> zstd_compress(std::span<const std::byte> bytes, int level) {
    std::vector<std::byte> out(ZSTD_compressBound(bytes.size()));
    // ZSTD_compress records the content size in the frame header, which readers require.
    const std::size_t size = ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), level);
    if (ZSTD_isError(size)) throw std::runtime_error(std::string("ZSTD_compress: ") + ZSTD_getErrorName(size));
    out.resize(size);
    return out;
}

std::string zstd_decompress_exact(std::span<const std::byte> frame, std::uint64_t declared,
                                  std::vector<std::byte>& out) {
    out.clear();
    const unsigned long long content = ZSTD_getFrameContentSize(frame.data(), frame.size());
    if (content == ZSTD_CONTENTSIZE_ERROR) return "not a zstd frame";
    if (content == ZSTD_CONTENTSIZE_UNKNOWN) return "zstd frame does not record its content size";
    if (content != declared) {
        return "zstd frame records " + std::to_string(content) + " bytes, the table declares " +
               std::to_string(declared);
    }
    const std::size_t frame_size = ZSTD_findFrameCompressedSize(frame.data(), frame.size());
    if (ZSTD_isError(frame_size)) return std::string("zstd frame is damaged: ") + ZSTD_getErrorName(frame_size);
    if (frame_size != frame.size()) {
        return "zstd frame is " + std::to_string(frame_size) + " bytes, the section stores " +
               std::to_string(frame.size()) + " (one frame per section)";
    }
    out.resize(static_cast<std::size_t>(declared));
    // A frame whose blocks expand beyond `declared` fails with dstSize_tooSmall: the buffer is
    // never exceeded, whatever the blocks say.
    const std::size_t size = ZSTD_decompress(out.data(), out.size(), frame.data(), frame.size());
    if (ZSTD_isError(size)) {
        out.clear();
        return std::string("zstd decompression failed: ") + ZSTD_getErrorName(size);
    }
    if (size != declared) {
        out.clear();
        return "zstd frame decoded to " + std::to_string(size) + " bytes, the table declares " +
               std::to_string(declared);
    }
    return {};
}

}  // namespace cylacc
