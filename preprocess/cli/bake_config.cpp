#include "preprocess/cli/bake_config.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "format/common/error.h"
#include "format/geometry/periodic_fold.h"

namespace cylacc {
namespace {

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) items.push_back(item);
    if (!text.empty() && text.back() == ',') items.emplace_back();
    return items;
}

bool parse_index(const std::string& text, std::size_t& value) {
    if (text.empty() || text.size() > 9 || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    value = std::stoul(text);
    return true;
}

}  // namespace

std::vector<StructureKind> parse_structure_list(const std::string& text, const std::string& option) {
    if (text == "all") return {std::begin(kAllStructures), std::end(kAllStructures)};
    std::vector<StructureKind> kinds;
    for (const std::string& item : split_list(text)) {
        const auto kind = parse_structure_name(item);
        if (!kind)
            throw InputError(option, "unknown structure '" + item + "'; expected " + structure_names(", ") + ", all or auto");
        if (std::find(kinds.begin(), kinds.end(), *kind) == kinds.end()) kinds.push_back(*kind);
    }
    if (kinds.empty()) throw InputError(option, "names no structure");
    return kinds;
}

void apply_structure_list(const std::string& text, const std::string& option, BakeConfig& config) {
    config.choose_space = text == "auto";
    if (!config.choose_space) config.structures = parse_structure_list(text, option);
}

std::optional<std::vector<std::string>> parse_field_list(const std::string& text, const std::string& option) {
    if (text == "all") return std::nullopt;
    std::vector<std::string> names;
    for (const std::string& item : split_list(text)) {
        if (item.empty()) throw InputError(option, "has an empty field name in '" + text + "'");
        if (std::find(names.begin(), names.end(), item) == names.end()) names.push_back(item);
    }
    return names;
}

std::optional<std::vector<std::size_t>> parse_frame_list(const std::string& text, const std::string& option) {
    if (text == "all") return std::nullopt;
    std::set<std::size_t> frames;
    for (const std::string& item : split_list(text)) {
        const std::size_t dash = item.find('-');
        std::size_t first = 0, last = 0;
        const bool ok = dash == std::string::npos
                            ? parse_index(item, first) && ((last = first), true)
                            : parse_index(item.substr(0, dash), first) && parse_index(item.substr(dash + 1), last);
        if (!ok || last < first)
            throw InputError(option, "expected frame numbers like 0,5,10-19 or all, got '" + item + "'");
        if (last - first > 1'000'000) throw InputError(option, "the range '" + item + "' is absurdly long");
        for (std::size_t f = first; f <= last; ++f) frames.insert(f);
    }
    if (frames.empty()) throw InputError(option, "names no frame");
    return std::vector<std::size_t>(frames.begin(), frames.end());
}

std::uint32_t parse_periodic(const std::string& text, const std::string& option) {
    if (text == "auto") return kPeriodicAuto;
    if (text == "none") return kPeriodicNone;
    std::size_t n = 0;
    if (!parse_index(text, n) || n < kPeriodicMinCopies || n > kPeriodicMaxCopies)
        throw InputError(option, "expected a copy count from " + std::to_string(kPeriodicMinCopies) + " to " +
                                     std::to_string(kPeriodicMaxCopies) + ", auto or none, got '" + text + "'");
    return static_cast<std::uint32_t>(n);
}

std::string periodic_text(std::uint32_t periodic) {
    return periodic == kPeriodicAuto ? "auto" : periodic == kPeriodicNone ? "none" : std::to_string(periodic);
}

PositionStorage parse_position_storage(const std::string& text, const std::string& option) {
    if (text == "auto") return PositionStorage::kAuto;
    if (text == "float32") return PositionStorage::kFloat32;
    if (text == "two-float") return PositionStorage::kTwoFloat;
    throw InputError(option, "expected auto, float32 or two-float, got '" + text + "'");
}

std::string position_storage_text(PositionStorage positions) {
    switch (positions) {
        case PositionStorage::kFloat32: return "float32";
        case PositionStorage::kTwoFloat: return "two-float";
        case PositionStorage::kAuto: break;
    }
    return "auto";
}

void check_bake_config(const BakeConfig& c, const std::string& subject) {
    check_structure_params(c.structure_params, subject);
    if (!(c.periodic_tolerance >= 0) || !std::isfinite(c.periodic_tolerance))
        throw InputError(subject, "the periodic tolerance must be a finite number of metres ≥ 0");
    if (c.structures.empty()) throw InputError(subject, "no structure selected");
}

void apply_scene_json(const nlohmann::json& scene, const std::string& subject, BakeConfig& c) {
    if (!scene.is_object()) throw InputError(subject, "a scene file must hold a JSON object");
    static const std::set<std::string> kKeys = {"input",   "structures", "fields",   "frames", "lambda1",
                                                "lambda2", "leaf_size",  "axis",     "boundary", "neighbours",
                                                "views",   "periodic", "periodic_tolerance", "positions", "$schema"};
    for (const auto& [key, value] : scene.items())
        if (!kKeys.count(key)) throw InputError(subject, "unknown key '" + key + "'");
    const auto list_text = [&](const char* key) {
        const nlohmann::json& v = scene.at(key);
        if (v.is_string()) return v.get<std::string>();
        if (!v.is_array()) throw InputError(subject, std::string("'") + key + "' must be a list or \"all\"");
        std::string text;
        for (const auto& item : v) {
            if (!text.empty()) text += ',';
            if (item.is_string()) text += item.get<std::string>();
            else if (item.is_number_unsigned()) text += std::to_string(item.get<std::size_t>());
            else throw InputError(subject, std::string("'") + key + "' holds " + item.dump() + ", not a name or frame number");
        }
        return text;
    };
    const auto number = [&](const char* key) {
        if (!scene.at(key).is_number()) throw InputError(subject, std::string("'") + key + "' must be a number");
        return scene.at(key).get<double>();
    };
    const std::string where = subject + ": key";
    if (scene.contains("input")) {
        if (!scene["input"].is_string()) throw InputError(subject, "'input' must be a string");
        c.input = scene["input"].get<std::string>();
    }
    if (scene.contains("structures")) apply_structure_list(list_text("structures"), where + " 'structures'", c);
    if (scene.contains("fields")) c.fields = parse_field_list(list_text("fields"), where + " 'fields'");
    if (scene.contains("frames")) c.frames = parse_frame_list(list_text("frames"), where + " 'frames'");
    if (scene.contains("lambda1")) c.structure_params.lambda1 = number("lambda1");
    if (scene.contains("lambda2")) c.structure_params.lambda2 = number("lambda2");
    if (scene.contains("leaf_size")) {
        if (!scene["leaf_size"].is_number_unsigned()) throw InputError(subject, "'leaf_size' must be a positive integer");
        c.structure_params.bvh_leaf_size =
            static_cast<std::uint32_t>(std::min<std::uint64_t>(scene["leaf_size"].get<std::uint64_t>(), 1u << 20));
    }
    if (scene.contains("axis")) {
        const nlohmann::json& a = scene["axis"];
        const auto vec = [&](const char* key) {
            if (!a.is_object() || !a.contains(key) || !a[key].is_array() || a[key].size() != 3 ||
                !std::all_of(a[key].begin(), a[key].end(), [](const nlohmann::json& x) { return x.is_number(); }))
                throw InputError(subject, std::string("'axis' needs '") + key + "': [x, y, z]");
            return Vec3d{a[key][0].get<double>(), a[key][1].get<double>(), a[key][2].get<double>()};
        };
        for (const auto& [key, value] : a.items())
            if (key != "origin" && key != "direction") throw InputError(subject, "unknown key 'axis." + key + "'");
        if (!make_axis_frame(vec("origin"), vec("direction"), c.axis))
            throw InputError(subject, "'axis' needs a finite origin and a non-zero finite direction");
    }
    if (scene.contains("boundary")) {
        if (!scene["boundary"].is_boolean()) throw InputError(subject, "'boundary' must be true or false");
        c.boundary = scene["boundary"].get<bool>();
    }
    if (scene.contains("neighbours")) {
        if (!scene["neighbours"].is_boolean()) throw InputError(subject, "'neighbours' must be true or false");
        c.neighbours = scene["neighbours"].get<bool>();
    }
    if (scene.contains("periodic")) {
        const nlohmann::json& v = scene["periodic"];
        if (v.is_string()) c.periodic = parse_periodic(v.get<std::string>(), where + " 'periodic'");
        else if (v.is_number_unsigned()) c.periodic = parse_periodic(std::to_string(v.get<std::uint64_t>()), where + " 'periodic'");
        else throw InputError(subject, "'periodic' must be a copy count, \"auto\" or \"none\"");
    }
    if (scene.contains("periodic_tolerance")) c.periodic_tolerance = number("periodic_tolerance");
    if (scene.contains("positions")) {
        if (!scene["positions"].is_string()) throw InputError(subject, "'positions' must be \"auto\", \"float32\" or \"two-float\"");
        c.positions = parse_position_storage(scene["positions"].get<std::string>(), where + " 'positions'");
    }
    if (scene.contains("views")) {
        if (!scene["views"].is_array()) throw InputError(subject, "'views' must be a list of view objects");
        c.views = scene["views"];
    }
    check_bake_config(c, subject);
}

void apply_scene_file(const std::string& path, BakeConfig& config) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open the scene file");
    nlohmann::json scene;
    try {
        scene = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(path, std::string("not valid JSON: ") + e.what());
    }
    apply_scene_json(scene, path, config);
}

nlohmann::json to_json(const BakeConfig& c) {
    nlohmann::json structures = nlohmann::json::array();
    for (StructureKind k : c.structures) structures.push_back(structure_name(k));
    nlohmann::json j = {
        {"structures", c.choose_space ? nlohmann::json("auto") : structures},
        {"lambda1", c.structure_params.lambda1},
        {"lambda2", c.structure_params.lambda2},
        {"leaf_size", c.structure_params.bvh_leaf_size},
        {"axis", {{"origin", {c.axis.origin.x, c.axis.origin.y, c.axis.origin.z}},
                  {"direction", {c.axis.e3.x, c.axis.e3.y, c.axis.e3.z}}}},
        {"boundary", c.boundary},
        {"neighbours", c.neighbours},
        {"periodic", c.periodic >= kPeriodicMinCopies ? nlohmann::json(c.periodic) : nlohmann::json(periodic_text(c.periodic))},
        {"periodic_tolerance", c.periodic_tolerance},
        {"positions", position_storage_text(c.positions)},
        {"views", c.views},
    };
    j["fields"] = c.fields ? nlohmann::json(*c.fields) : nlohmann::json("all");
    j["frames"] = c.frames ? nlohmann::json(*c.frames) : nlohmann::json("all");
    if (c.input) j["input"] = *c.input;
    return j;
}

}  // namespace cylacc
