#include "preprocess/cli/mesh_input.h"

#include <cmath>
#include <cstdlib>

#include "format/common/error.h"
#include "preprocess/mesh/mesh_reader.h"

namespace cylacc {

InputSpec parse_input_spec(const std::string& text) {
    InputSpec spec;
    spec.text = text;
    constexpr std::string_view kPrefix = "synthetic:";
    if (text.rfind(kPrefix, 0) != 0) {
        spec.path = text;
        return spec;
    }
    spec.synthetic = true;
    const std::string rest = text.substr(kPrefix.size());
    const std::size_t colon = rest.find(':');
    const std::string part_name = rest.substr(0, colon);
    const auto part = parse_pump_part(part_name);
    if (!part)
        throw InputError(text, "unknown synthetic part '" + part_name + "'; expected diffuser, inlet, rotor, rotor-passage or diffuser-passage");
    spec.part = *part;
    if (colon != std::string::npos) {
        const std::string scale_text = rest.substr(colon + 1);
        char* end = nullptr;
        spec.scale = std::strtod(scale_text.c_str(), &end);
        if (scale_text.empty() || end != scale_text.c_str() + scale_text.size() || !std::isfinite(spec.scale))
            throw InputError(text, "the scale '" + scale_text + "' is not a number");
        if (!(spec.scale > 0) || spec.scale > kMaxSyntheticScale)
            throw InputError(text, "the scale must be in (0, " + std::to_string(kMaxSyntheticScale).substr(0, 3) +
                                       "], got " + scale_text);
    }
    return spec;
}

HexMesh load_input(const InputSpec& spec, const InputOptions& options) {
    if (spec.synthetic) {
        PumpConfig config;
        config.scale = spec.scale;
        config.frame_count = options.synthetic_frames;
        return make_pump_part(spec.part, config, options.progress);
    }
    ReadOptions read;
    read.skip_non_hex = options.skip_non_hex;
    read.point_vectors = options.point_vectors;
    return read_mesh(spec.path, read);
}

}  // namespace cylacc
