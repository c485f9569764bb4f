#pragma once
// One cached small pump part per (part, scale), so that a test process builds each once.
#include <map>
#include <utility>

#include "preprocess/synthetic/synthetic_pump.h"

namespace cylacc::test {

inline const HexMesh& pump_mesh(PumpPart part, double scale) {
    static std::map<std::pair<int, double>, HexMesh> cache;
    const auto key = std::make_pair(static_cast<int>(part), scale);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, make_pump_part(part, {.scale = scale})).first;
    return it->second;
}

// The three parts of the pump (full circles), the one-passage parts of its bladed two, and all five.
inline constexpr PumpPart kAllParts[] = {PumpPart::diffuser, PumpPart::inlet, PumpPart::rotor};
inline constexpr PumpPart kPassageParts[] = {PumpPart::rotor_passage, PumpPart::diffuser_passage};
inline constexpr PumpPart kEveryPart[] = {PumpPart::diffuser, PumpPart::inlet, PumpPart::rotor,
                                          PumpPart::rotor_passage, PumpPart::diffuser_passage};

}  // namespace cylacc::test
