#pragma once
// The parallel loops cylacc needs, on plain std::thread: the machines it bakes on have few cores
// and every long loop must use them all, but a task scheduler would be more than this needs.
// Worker 0 is always the calling thread, so it alone may report progress to a callback that is
// not thread-safe. An exception thrown by any worker is rethrown on the caller once all have
// finished (the lowest-numbered worker's first): an allocation failure in a builder is an error
// message, never std::terminate.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace cylacc {

// `requested`, or every hardware thread for 0 (at least 1).
inline unsigned resolve_thread_count(unsigned requested) {
    if (requested != 0) return requested;
    return std::max(1u, std::thread::hardware_concurrency());
}

namespace parallel_detail {

// Runs run(w) for w in [0, workers), w = 0 on the calling thread, and rethrows what they threw.
template <class Run>
void on_workers(unsigned workers, const Run& run) {
    std::vector<std::exception_ptr> errors(workers);
    const auto guarded = [&](unsigned w) {
        try {
            run(w);
        } catch (...) {
            errors[w] = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (unsigned w = 1; w < workers; ++w) pool.emplace_back(guarded, w);
    guarded(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace parallel_detail

// Calls body(begin, end, worker) once for each of min(workers, n) contiguous slices of [0, n),
// slice w on worker w (once with an empty range for n = 0). The slices depend on n and workers
// alone, so per-worker results can be combined in index order and nothing depends on scheduling.
template <class Body>
void parallel_slices(std::size_t n, unsigned workers, const Body& body) {
    const auto slices = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(std::max(1u, workers), n)));
    if (slices == 1) {
        body(std::size_t{0}, n, 0u);
        return;
    }
    parallel_detail::on_workers(slices, [&](unsigned w) { body(n * w / slices, n * (w + 1) / slices, w); });
}

// Calls body(begin, end, worker) on chunks of `grain` indices of [0, n), handed to the workers on
// demand: for loops whose items differ wildly in cost. Which worker takes which chunk depends on
// scheduling, so per-worker results must not depend on it (sums, or writes to out[i]).
template <class Body>
void parallel_chunks(std::size_t n, unsigned workers, std::size_t grain, const Body& body) {
    grain = std::max<std::size_t>(1, grain);
    workers = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(workers, (n + grain - 1) / grain)));
    std::atomic<std::size_t> next{0};
    const auto run = [&](unsigned w) {
        for (std::size_t begin = next.fetch_add(grain); begin < n; begin = next.fetch_add(grain))
            body(begin, std::min(n, begin + grain), w);
    };
    if (workers == 1) {
        run(0);
        return;
    }
    parallel_detail::on_workers(workers, run);
}

}  // namespace cylacc
