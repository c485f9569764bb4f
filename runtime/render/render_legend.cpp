#include "runtime/render/render_legend.h"

namespace cylacc {

std::string legend_field_label(std::string_view field) {
    constexpr std::string_view kMagnitude = "_magnitude";
    if (field.size() > kMagnitude.size() && field.ends_with(kMagnitude))
        return std::string(field.substr(0, field.size() - kMagnitude.size())) + " (magnitude)";
    return std::string(field);
}

std::string legend_title(const RenderOutcome& outcome) {
    constexpr std::string_view kSeparator = " \u00b7 ";
    std::string title = legend_field_label(outcome.field);
    title += kSeparator;
    title += "frame " + std::to_string(outcome.frame);
    if (outcome.frame_time) {
        title += kSeparator;
        title += "t = " + legend_number(*outcome.frame_time);
    }
    return title;
}

Legend render_legend(const RenderOutcome& outcome) {
    Legend legend;
    legend.title = legend_title(outcome);
    const TransferFunction& tf = outcome.tf;
    for (std::size_t i = 0; i < kLegendColourCount; ++i) {
        const double t = double(i) / double(kLegendColourCount - 1);
        const Rgba<double> c = tf.evaluate(tf.lo + t * (tf.hi - tf.lo));
        legend.colours.push_back({float(c.r), float(c.g), float(c.b)});
        legend.opacity.push_back(float(c.a));
    }
    legend.low_label = legend_number(tf.lo);
    legend.high_label = legend_number(tf.hi);
    return legend;
}

}  // namespace cylacc
