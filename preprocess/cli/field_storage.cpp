#include "preprocess/cli/field_storage.h"

#include <sstream>

#include "format/common/error.h"

namespace cylacc {

std::string unstorable_reason(const Field& field) {
    const std::uint32_t c = field.components;
    if (c == 1 || c == 3 || c == 6 || c == 9) return "";
    return std::to_string(c) + " components";
}

FieldStoragePlan plan_field_storage(const HexMesh& mesh, const std::optional<std::vector<std::string>>& asked) {
    FieldStoragePlan plan;
    std::vector<std::string> storable;
    for (const Field& f : mesh.fields) {
        const std::string reason = unstorable_reason(f);
        if (reason.empty()) storable.push_back(f.name);
        else plan.unstored.push_back({f.name, reason});
    }
    if (asked) {
        for (const std::string& name : *asked) {
            const Field* f = mesh.find_field(name);
            if (f && !unstorable_reason(*f).empty())
                throw InputError("--fields", "field '" + name + "' is " + unstorable_reason(*f) +
                                                 "; archives store fields of 1, 3, 6 or 9 components");
        }
        plan.fields = asked;
    } else if (!plan.unstored.empty()) {
        plan.fields = storable;
    }
    return plan;
}

nlohmann::json unstored_fields_json(const std::vector<UnstoredField>& unstored) {
    nlohmann::json j = nlohmann::json::array();
    for (const UnstoredField& f : unstored) j.push_back({{"name", f.name}, {"reason", f.reason}});
    return j;
}

std::string unstored_fields_text(const std::vector<UnstoredField>& unstored) {
    if (unstored.empty()) return "";
    std::string text = "  fields not stored (archives hold fields of 1, 3, 6 or 9 components):";
    for (std::size_t i = 0; i < unstored.size(); ++i)
        text += (i ? ", " : " ") + unstored[i].name + " (" + unstored[i].reason + ")";
    return text + "\n";
}

nlohmann::json periodicity_json(const std::vector<DeclaredPeriodicity>& periodicity) {
    nlohmann::json j = nlohmann::json::array();
    for (const DeclaredPeriodicity& p : periodicity)
        j.push_back({{"zone", p.zone},
                     {"connection", p.connection},
                     {"donor", p.donor},
                     {"rotation_centre", p.rotation_centre},
                     {"rotation_angle", p.rotation_angle},
                     {"translation", p.translation}});
    return j;
}

std::string periodicity_text(const std::vector<DeclaredPeriodicity>& periodicity) {
    std::ostringstream s;
    const auto triple = [&s](const std::array<double, 3>& v) { s << '(' << v[0] << ", " << v[1] << ", " << v[2] << ')'; };
    for (const DeclaredPeriodicity& p : periodicity) {
        s << "  periodic       zone '" << p.zone << "' to '" << p.donor << "' (" << p.connection << "): rotation ";
        triple(p.rotation_angle);
        s << " about ";
        triple(p.rotation_centre);
        s << ", translation ";
        triple(p.translation);
        s << "\n";
    }
    return s.str();
}

}  // namespace cylacc
