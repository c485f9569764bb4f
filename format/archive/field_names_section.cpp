#include "format/archive/field_names_section.h"

#include <cstdint>

#include "format/common/error.h"

namespace cylacc {

nlohmann::json field_names_json(const std::vector<FieldNameEntry>& fields) {
    nlohmann::json j = nlohmann::json::array();
    for (const FieldNameEntry& f : fields) {
        nlohmann::json frames = nlohmann::json::array();
        for (const FieldFrame& fr : f.frames) frames.push_back({{"id", fr.id}, {"time", fr.time}});
        j.push_back({{"name", f.name}, {"association", f.association}, {"frames", frames}});
    }
    return j;
}

std::vector<FieldNameEntry> parse_field_names(std::string_view json_text, const std::string& subject) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(subject, std::string("field_names is not valid JSON: ") + e.what());
    }
    if (!j.is_array()) throw InputError(subject, "field_names must be a JSON array");
    std::vector<FieldNameEntry> fields;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& e = j[i];
        const std::string where = "field_names[" + std::to_string(i) + "]";
        if (!e.is_object() || !e.contains("name") || !e["name"].is_string() || !e.contains("frames") ||
            !e["frames"].is_array())
            throw InputError(subject, where + " needs \"name\" (a string) and \"frames\" (an array)");
        FieldNameEntry f;
        f.name = e["name"].get<std::string>();
        if (e.contains("association")) {
            if (!e["association"].is_string() || e["association"] != "point")
                throw InputError(subject, where + ".association must be \"point\"");
        }
        for (const nlohmann::json& fr : e["frames"]) {
            if (!fr.is_object() || !fr.contains("id") || !fr["id"].is_number_unsigned() ||
                fr["id"].get<std::uint64_t>() > UINT32_MAX || (fr.contains("time") && !fr["time"].is_number()))
                throw InputError(subject, where + " has a frame without an unsigned 32-bit \"id\" or with a non-numeric \"time\"");
            FieldFrame frame;
            frame.id = fr["id"].get<std::uint32_t>();
            frame.time = fr.contains("time") ? fr["time"].get<double>() : double(frame.id);
            if (!f.frames.empty() && frame.id <= f.frames.back().id)
                throw InputError(subject, where + " lists its frames out of ascending order");
            f.frames.push_back(frame);
        }
        for (const FieldNameEntry& other : fields)
            if (other.name == f.name) throw InputError(subject, where + " repeats the field name '" + f.name + "'");
        fields.push_back(std::move(f));
    }
    return fields;
}

}  // namespace cylacc
