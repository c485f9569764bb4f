#pragma once
// Text made safe for XML content and double- or single-quoted attributes: the VTU writer's array
// names and the SVG plot's labels.
#include <string>
#include <string_view>

namespace cylacc {

inline std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default: out += c;
        }
    }
    return out;
}

}  // namespace cylacc
