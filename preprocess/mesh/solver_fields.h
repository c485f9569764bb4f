#pragma once
// What the VTKHDF and CGNS readers share when they hand solver arrays over as fields: which
// component counts a field may have, the double-to-float narrowing of one frame, the selection
// of the cells kept by --skip-non-hex, and Field::read functions that read every frame at once
// or check the first frame before reading the rest on demand.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace cylacc {

using FrameReader = std::function<void(std::size_t frame, std::span<float> out)>;

// 1 (scalar), 3 (vector), 6 (symmetric tensor) or 9 (tensor).
bool is_field_component_count(std::uint64_t components);

// out[i] = float(values[i]), rounded to nearest. Throws InputError(subject, ...) naming `what`
// if the sizes differ.
void narrow_values(const std::vector<double>& values, std::span<float> out, const std::string& subject,
                   const std::string& what);

// out holds, for each kept cell in order, the `components` values of row kept[c] of `values`.
void select_cells(const std::vector<double>& values, const std::vector<std::size_t>& kept, std::size_t components,
                  std::span<float> out, const std::string& subject, const std::string& what);

// Reads frame 0 now (so that a damaged array fails the read, not a later bake) and returns a
// reader that reads every frame when asked.
FrameReader checked_lazy_frames(FrameReader read, std::size_t value_count);

// Reads every frame now and returns a reader that copies them out.
FrameReader eager_frames(const FrameReader& read, std::size_t frame_count, std::size_t value_count);

}  // namespace cylacc
