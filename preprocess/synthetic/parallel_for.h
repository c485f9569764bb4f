#pragma once
// Splits [0, count) into one contiguous chunk per thread. The chunks are fixed by count and
// thread count alone and every index is written by exactly one thread, so the result does
// not depend on scheduling: the generator stays bit-for-bit deterministic.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace cylacc {

inline unsigned resolve_thread_count(unsigned requested) {
    if (requested != 0) return requested;
    return std::max(1u, std::thread::hardware_concurrency());
}

// body(begin, end, on_caller) runs once per chunk; chunk 0 runs on the calling thread with
// on_caller = true, so that it alone may report progress to a callback that is not thread-safe.
inline void parallel_for(std::size_t count, unsigned threads,
                         const std::function<void(std::size_t, std::size_t, bool)>& body) {
    const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(threads, count));
    if (chunks == 1) {
        body(0, count, true);
        return;
    }
    std::vector<std::thread> workers;
    std::vector<std::exception_ptr> errors(chunks);
    const auto run = [&](std::size_t c) {
        try {
            body(count * c / chunks, count * (c + 1) / chunks, c == 0);
        } catch (...) {
            errors[c] = std::current_exception();
        }
    };
    for (std::size_t c = 1; c < chunks; ++c) workers.emplace_back(run, c);
    run(0);
    for (std::thread& w : workers) w.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace cylacc
