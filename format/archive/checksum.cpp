#include "format/archive/checksum.h"

#define XXH_INLINE_ALL
#include <xxhash.h>

namespace cylacc {

std::uint64_t checksum64(std::span<const std::byte> bytes) {
    return XXH3_64bits(bytes.data(), bytes.size());
}

}  // namespace cylacc
