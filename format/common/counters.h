#pragma once
// Work counters (cells tested, nodes visited, oracle votes, ...) are structs of 64-bit tallies,
// summed over threads and batches. Each names its tallies once, in `static constexpr auto
// fields()` (a tuple of member pointers), and add_counters sums two of them field by field; the
// size check makes a tally that fields() forgets a compile error.
#include <cstdint>
#include <tuple>

namespace cylacc {

template <class Counters>
constexpr Counters& add_counters(Counters& into, const Counters& from) {
    static_assert(sizeof(Counters) == std::tuple_size_v<decltype(Counters::fields())> * sizeof(std::uint64_t),
                  "fields() must name every tally of the counters");
    std::apply([&](auto... field) { ((into.*field += from.*field), ...); }, Counters::fields());
    return into;
}

}  // namespace cylacc
