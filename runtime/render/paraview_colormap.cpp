#include "runtime/render/paraview_colormap.h"

#include <cmath>
#include <vector>

#include "format/common/error.h"

namespace cylacc {
namespace {

using Json = nlohmann::json;

// A flat array of `stride`-number tuples: at least two, finite, positions non-decreasing and
// not all equal, and the components `checked_from` on in [0, 1].
std::vector<double> flat_tuples(const Json& preset, const char* key, std::size_t stride, std::size_t checked_to,
                                const std::string& subject) {
    const Json& list = preset.at(key);
    const std::string where = std::string("\"") + key + "\"";
    if (!list.is_array() || list.size() < 2 * stride || list.size() % stride != 0)
        throw InputError(subject, where + " must be a flat array of at least two " + std::to_string(stride) +
                                      "-number points");
    std::vector<double> v;
    for (std::size_t i = 0; i < list.size(); ++i) {
        if (!list[i].is_number() || !std::isfinite(list[i].get<double>()))
            throw InputError(subject, where + "[" + std::to_string(i) + "] must be a finite number");
        v.push_back(list[i].get<double>());
        const std::size_t component = i % stride;
        if (component >= 1 && component <= checked_to && (v.back() < 0.0 || v.back() > 1.0))
            throw InputError(subject, where + "[" + std::to_string(i) + "]: colour and opacity components must be in [0, 1]");
        if (component == 0 && i >= stride && v.back() < v[i - stride])
            throw InputError(subject, where + ": positions must be non-decreasing, but point " + std::to_string(i / stride) +
                                          " comes before point " + std::to_string(i / stride - 1));
    }
    if (!(v.front() < v[v.size() - stride]))
        throw InputError(subject, where + ": the first and last positions must differ");
    return v;
}

}  // namespace

bool is_paraview_colormap(const Json& root) { return root.is_array() || (root.is_object() && root.contains("RGBPoints")); }

TransferFunction parse_paraview_colormap(const Json& root, const std::string& subject) {
    if (root.is_array() && root.empty()) throw InputError(subject, "the ParaView preset list is empty");
    const Json& preset = root.is_array() ? root.front() : root;
    if (!preset.is_object()) throw InputError(subject, "a ParaView preset must be a JSON object");
    if (!preset.contains("RGBPoints"))
        throw InputError(subject, "the ParaView preset has no \"RGBPoints\" (indexed colour maps are not supported)");
    const std::vector<double> rgb = flat_tuples(preset, "RGBPoints", 4, 3, subject);
    const double lo = rgb.front(), hi = rgb[rgb.size() - 4];
    TransferFunction tf;
    for (std::size_t i = 0; i < rgb.size(); i += 4)
        tf.color.push_back({(rgb[i] - lo) / (hi - lo), rgb[i + 1], rgb[i + 2], rgb[i + 3]});
    if (preset.contains("Points")) {
        const std::vector<double> alpha = flat_tuples(preset, "Points", 4, 1, subject);
        const double a_lo = alpha.front(), a_hi = alpha[alpha.size() - 4];
        for (std::size_t i = 0; i < alpha.size(); i += 4) tf.opacity.push_back({(alpha[i] - a_lo) / (a_hi - a_lo), alpha[i + 1]});
    } else {
        tf.opacity = opacity_preset(kDefaultOpacityPreset);
    }
    return tf;
}

}  // namespace cylacc
