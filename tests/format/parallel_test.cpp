// Pins format/common/parallel.h: every index visited exactly once, slices fixed by n and workers,
// worker 0 on the calling thread, and an exception from any worker rethrown on the caller.
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "format/common/parallel.h"

namespace cylacc {
namespace {

TEST_CASE("parallel_slices visits every index once, in slices fixed by n and workers") {
    for (std::size_t n : {0u, 1u, 2u, 3u, 1000u, 1001u}) {
        for (unsigned workers : {1u, 2u, 3u, 8u}) {
            INFO("n " << n << " workers " << workers);
            std::vector<std::atomic<int>> seen(n);
            std::vector<std::pair<std::size_t, std::size_t>> slices(workers, {0, 0});
            std::atomic<int> calls{0};
            parallel_slices(n, workers, [&](std::size_t b, std::size_t e, unsigned w) {
                ++calls;
                slices[w] = {b, e};
                for (std::size_t i = b; i < e; ++i) ++seen[i];
            });
            for (std::size_t i = 0; i < n; ++i) CHECK(seen[i] == 1);
            const std::size_t expected_calls = std::max<std::size_t>(1, std::min<std::size_t>(workers, n));
            CHECK(calls == static_cast<int>(expected_calls));
            for (std::size_t w = 0; w < expected_calls; ++w) {  // contiguous, in worker order
                CHECK(slices[w].first == n * w / expected_calls);
                CHECK(slices[w].second == n * (w + 1) / expected_calls);
            }
        }
    }
}

TEST_CASE("parallel_chunks visits every index once and never hands out an empty chunk") {
    for (std::size_t n : {0u, 1u, 1023u, 1024u, 5000u}) {
        for (unsigned workers : {1u, 2u, 4u}) {
            INFO("n " << n << " workers " << workers);
            std::vector<std::atomic<int>> seen(n);
            std::atomic<bool> empty_chunk{false};
            parallel_chunks(n, workers, 256, [&](std::size_t b, std::size_t e, unsigned w) {
                if (b >= e || w >= workers) empty_chunk = true;
                for (std::size_t i = b; i < e; ++i) ++seen[i];
            });
            for (std::size_t i = 0; i < n; ++i) CHECK(seen[i] == 1);
            CHECK_FALSE(empty_chunk);
        }
    }
}

TEST_CASE("worker 0 is the calling thread") {
    const std::thread::id caller = std::this_thread::get_id();
    std::atomic<bool> zero_elsewhere{false}, others_here{false};
    parallel_slices(100, 4, [&](std::size_t, std::size_t, unsigned w) {
        const bool here = std::this_thread::get_id() == caller;
        if (w == 0 && !here) zero_elsewhere = true;
        if (w != 0 && here) others_here = true;
    });
    CHECK_FALSE(zero_elsewhere);
    CHECK_FALSE(others_here);
}

TEST_CASE("an exception from a worker reaches the caller after every worker has finished") {
    for (unsigned thrower : {0u, 1u}) {
        INFO("thrower " << thrower);
        std::atomic<int> finished{0};
        CHECK_THROWS_WITH(parallel_slices(1000, 2,
                                          [&](std::size_t, std::size_t, unsigned w) {
                                              if (w == thrower) throw std::runtime_error("worker failed");
                                              ++finished;
                                          }),
                          "worker failed");
        CHECK(finished == 1);  // the other worker ran to its end
        CHECK_THROWS_AS(parallel_chunks(5000, 2, 100,
                                        [&](std::size_t b, std::size_t, unsigned) {
                                            if (b == 4900) throw std::length_error("last chunk");
                                        }),
                        std::length_error);
    }
}

}  // namespace
}  // namespace cylacc
