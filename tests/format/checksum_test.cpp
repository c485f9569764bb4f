// Pins format/archive/checksum.*: the archive checksum is XXH3-64 with seed 0.
#include <catch2/catch.hpp>

#include <vector>

#include <xxhash.h>

#include "format/archive/checksum.h"

TEST_CASE("checksum of no bytes is the published XXH3-64 value") {
    // xxHash's own sanity check (cli/xsum_sanity_check.c): XXH3_64bits of length 0 is 0x2D06800538D394C2.
    CHECK(cylacc::checksum64({}) == 0x2D06800538D394C2ull);
}

TEST_CASE("checksum equals the streaming XXH3-64 over the same bytes in pieces") {
    std::vector<std::byte> bytes(10000);
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::byte(static_cast<unsigned char>(i * 7 + 3));
    XXH3_state_t* state = XXH3_createState();
    XXH3_64bits_reset(state);
    XXH3_64bits_update(state, bytes.data(), 1234);
    XXH3_64bits_update(state, bytes.data() + 1234, bytes.size() - 1234);
    CHECK(cylacc::checksum64(bytes) == XXH3_64bits_digest(state));
    XXH3_freeState(state);
}
