#include "format/geometry/axis_frame.h"

#include <array>
#include <cstdlib>

#include "format/common/error.h"

namespace cylacc {

bool make_axis_frame(Vec3d origin, Vec3d direction, AxisFrame& frame) {
    const double len = length(direction);
    if (!(len > 0) || !std::isfinite(len) || !std::isfinite(origin.x) || !std::isfinite(origin.y) ||
        !std::isfinite(origin.z))
        return false;
    const Vec3d e3 = (1.0 / len) * direction;
    // Start from the world axis least aligned with e3: e3 = z gives e1 = x, e2 = y exactly.
    const double ax = std::abs(e3.x), ay = std::abs(e3.y), az = std::abs(e3.z);
    const Vec3d seed = (ax <= ay && ax <= az) ? Vec3d{1, 0, 0} : (ay <= az ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1});
    Vec3d e1 = seed - dot(seed, e3) * e3;
    e1 = (1.0 / length(e1)) * e1;
    const Vec3d e2 = cross(e3, e1);
    frame = AxisFrame{origin, e1, e2, e3};
    return true;
}

AxisFrame parse_axis_option(const std::string& text, const std::string& option) {
    std::array<double, 6> v{};
    std::size_t pos = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const std::size_t end = text.find(',', pos);
        const std::string item = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        char* stop = nullptr;
        v[i] = std::strtod(item.c_str(), &stop);
        if (item.empty() || stop != item.c_str() + item.size())
            throw InputError(option, "expected six comma-separated numbers ox,oy,oz,dx,dy,dz, got '" + text + "'");
        if ((end == std::string::npos) != (i + 1 == v.size()))
            throw InputError(option, "expected six comma-separated numbers ox,oy,oz,dx,dy,dz, got '" + text + "'");
        pos = end + 1;
    }
    AxisFrame frame;
    if (!make_axis_frame({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, frame))
        throw InputError(option, "the axis needs a finite origin and a non-zero finite direction, got '" + text + "'");
    return frame;
}

}  // namespace cylacc
