#pragma once
// The oracles' batch loops on plain std::thread: fixed contiguous slices, one per worker, so a
// batch's answers never depend on scheduling. The structures and batch location run on
// format/common/parallel.h; the oracles keep their own loop so that they share no code with what they
// check: a loop that skipped or repeated indices could not then go unseen in both at once.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace cylacc {

// Workers for n items: `requested` (0 = all hardware threads), at most one per 64 items.
inline unsigned oracle_thread_count(unsigned requested, std::size_t n) {
    unsigned t = requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
    const std::size_t useful = std::max<std::size_t>(1, n / 64);
    return static_cast<unsigned>(std::min<std::size_t>(t, useful));
}

// fn(begin, end, worker) on `workers` slices of [0, n); an exception in any worker is rethrown.
template <class F>
void oracle_parallel(std::size_t n, unsigned workers, F&& fn) {
    workers = std::max(1u, workers);
    std::vector<std::exception_ptr> errors(workers);
    auto run = [&](unsigned w) {
        try {
            fn(n * w / workers, n * (w + 1) / workers, w);
        } catch (...) {
            errors[w] = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < workers; ++w) pool.emplace_back(run, w);
    run(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace cylacc
