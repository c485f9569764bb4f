#pragma once
// The few parallel loops the builders need, on plain std::thread: the bake machine has two
// cores and the builders must use both, but a task scheduler would be more than this needs.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace cylacc {

inline unsigned worker_count(unsigned threads) {
    if (threads != 0) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : hw;
}

// Calls fn(begin, end, worker) on `workers` contiguous slices of [0, n), slice k on worker k.
// Slices are fixed so that per-worker results can be combined in index order.
template <class F>
void parallel_slices(std::size_t n, unsigned workers, F&& fn) {
    workers = std::max(1u, workers);
    if (workers == 1 || n < 2 * static_cast<std::size_t>(workers)) {
        fn(std::size_t{0}, n, 0u);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (unsigned w = 1; w < workers; ++w)
        pool.emplace_back([&, w] { fn(n * w / workers, n * (w + 1) / workers, w); });
    fn(std::size_t{0}, n / workers, 0u);
    for (std::thread& t : pool) t.join();
}

// Calls fn(i, worker) for every i in [0, n), handing out chunks of `grain` on demand: for loops
// whose items differ wildly in cost (top grid cells with one cell or ten thousand).
template <class F>
void parallel_dynamic(std::size_t n, unsigned workers, std::size_t grain, F&& fn) {
    workers = std::max(1u, workers);
    grain = std::max<std::size_t>(1, grain);
    std::atomic<std::size_t> next{0};
    auto run = [&](unsigned w) {
        for (;;) {
            const std::size_t begin = next.fetch_add(grain);
            if (begin >= n) return;
            const std::size_t end = std::min(n, begin + grain);
            for (std::size_t i = begin; i < end; ++i) fn(i, w);
        }
    };
    if (workers == 1 || n <= grain) {
        run(0);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (unsigned w = 1; w < workers; ++w) pool.emplace_back(run, w);
    run(0);
    for (std::thread& t : pool) t.join();
}

}  // namespace cylacc
