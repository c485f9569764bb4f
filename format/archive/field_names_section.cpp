#include "format/archive/field_names_section.h"

#include <algorithm>
#include <cstdint>
#include <iterator>

#include "format/common/error.h"

namespace cylacc {

nlohmann::json field_names_json(const std::vector<FieldNameEntry>& fields) {
    nlohmann::json j = nlohmann::json::array();
    for (const FieldNameEntry& f : fields) {
        nlohmann::json frames = nlohmann::json::array();
        for (const FieldFrame& fr : f.frames) frames.push_back({{"id", fr.id}, {"time", fr.time}});
        nlohmann::json entry = {{"name", f.name}, {"association", f.association}};
        if (f.components != 1) entry["components"] = f.components;
        entry["frames"] = std::move(frames);
        j.push_back(std::move(entry));
    }
    return j;
}

std::vector<FieldNameEntry> parse_field_names(std::string_view json_text, const std::string& subject,
                                              FieldTable table) {
    const bool tuples = table == FieldTable::kTuples;
    const std::string section = tuples ? "field_tuple_names" : "field_names";
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(subject, section + " is not valid JSON: " + e.what());
    }
    if (!j.is_array()) throw InputError(subject, section + " must be a JSON array");
    std::vector<FieldNameEntry> fields;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& e = j[i];
        const std::string where = section + "[" + std::to_string(i) + "]";
        if (!e.is_object() || !e.contains("name") || !e["name"].is_string() || !e.contains("frames") ||
            !e["frames"].is_array())
            throw InputError(subject, where + " needs \"name\" (a string) and \"frames\" (an array)");
        FieldNameEntry f;
        f.name = e["name"].get<std::string>();
        if (e.contains("association")) {
            const bool known = e["association"].is_string() &&
                               (e["association"] == "point" || (tuples && e["association"] == "cell"));
            if (!known)
                throw InputError(subject, where + (tuples ? ".association must be \"point\" or \"cell\""
                                                          : ".association must be \"point\""));
            f.association = e["association"].get<std::string>();
        }
        if (e.contains("components")) {
            const nlohmann::json& c = e["components"];
            const bool known = c.is_number_unsigned() &&
                               (tuples ? std::find(std::begin(kFieldComponentCounts), std::end(kFieldComponentCounts),
                                                   c.get<std::uint64_t>()) != std::end(kFieldComponentCounts)
                                       : c.get<std::uint64_t>() == 1);
            if (!known)
                throw InputError(subject, where + (tuples ? ".components must be 1, 3, 6 or 9" : ".components must be 1"));
            f.components = c.get<std::uint32_t>();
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
