#pragma once
// What the PNG preview's legend (runtime/image/legend.h) says about a render: the field, with
// the component a baked vector field stands for spelt out, the frame and its time, and the
// transfer function's colours and opacity over the mapped range.
#include <string>
#include <string_view>

#include "runtime/image/legend.h"
#include "runtime/render/render_job.h"

namespace cylacc {

// Colours the legend's bar samples from the transfer function, low to high.
inline constexpr std::size_t kLegendColourCount = 256;

// "velocity_magnitude" (how the bake names a vector's magnitude) reads "velocity (magnitude)";
// any other name stays as it is.
std::string legend_field_label(std::string_view field);

// "pressure · frame 3 · t = 0.015": the time when the archive knows it (RenderOutcome::frame_time).
std::string legend_title(const RenderOutcome& outcome);

Legend render_legend(const RenderOutcome& outcome);

}  // namespace cylacc
