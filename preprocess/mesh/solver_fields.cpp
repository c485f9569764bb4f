#include "preprocess/mesh/solver_fields.h"

#include <algorithm>
#include <memory>

#include "format/common/error.h"

namespace cylacc {

bool is_field_component_count(std::uint64_t components) {
    return components == 1 || components == 3 || components == 6 || components == 9;
}

void narrow_values(const std::vector<double>& values, std::span<float> out, const std::string& subject,
                   const std::string& what) {
    if (values.size() != out.size())
        throw InputError(subject, what + " has " + std::to_string(values.size()) + " values where " +
                                      std::to_string(out.size()) + " are expected");
    for (std::size_t i = 0; i < values.size(); ++i) out[i] = static_cast<float>(values[i]);
}

void select_cells(const std::vector<double>& values, const std::vector<std::size_t>& kept, std::size_t components,
                  std::span<float> out, const std::string& subject, const std::string& what) {
    if (kept.size() * components != out.size())
        throw InputError(subject, what + ": " + std::to_string(out.size()) + " values asked of " +
                                      std::to_string(kept.size()) + " cells");
    for (std::size_t c = 0; c < kept.size(); ++c) {
        const std::size_t row = kept[c];
        if ((row + 1) * components > values.size())
            throw InputError(subject, what + " has " + std::to_string(values.size() / components) +
                                          " values, too few for cell " + std::to_string(row));
        for (std::size_t k = 0; k < components; ++k) out[c * components + k] = static_cast<float>(values[row * components + k]);
    }
}

FrameReader checked_lazy_frames(FrameReader read, std::size_t value_count) {
    std::vector<float> probe(value_count);
    read(0, probe);
    return read;
}

FrameReader eager_frames(const FrameReader& read, std::size_t frame_count, std::size_t value_count) {
    auto frames = std::make_shared<std::vector<std::vector<float>>>();
    for (std::size_t k = 0; k < frame_count; ++k) {
        frames->emplace_back(value_count);
        read(k, frames->back());
    }
    return [frames](std::size_t frame, std::span<float> out) {
        const std::vector<float>& values = frames->at(frame);
        if (out.size() != values.size())
            throw InputError("", "a field frame of " + std::to_string(values.size()) + " values read into " +
                                     std::to_string(out.size()) + " slots");
        std::copy(values.begin(), values.end(), out.begin());
    };
}

}  // namespace cylacc
