// Pins the JSON a bake writes (metadata, bake_metadata, field_names) to the key tables of
// schemas/ARCHIVE.md: every key the baker writes is in the spec with its type, and every key the
// spec says is always there is.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bake_test_support.h"
#include "format/archive/scene_archive.h"
#include "tests/format/spec_tables.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

std::string json_type(const nlohmann::json& j) {
    if (j.is_object()) return "object";
    if (j.is_array()) return "array";
    if (j.is_string()) return "string";
    if (j.is_boolean()) return "boolean";
    if (j.is_null()) return "null";
    return j.is_number_integer() ? "integer" : "number";
}

// Every key path of `j` (`a.b` a key of an object, `a[]` an object or array element of an array;
// the spec describes scalar elements with their array) with the JSON types it has.
void collect_paths(const nlohmann::json& j, const std::string& path, std::map<std::string, std::set<std::string>>& out) {
    if (!path.empty()) out[path].insert(json_type(j));
    if (j.is_object())
        for (const auto& [key, value] : j.items()) collect_paths(value, path.empty() ? key : path + "." + key, out);
    if (j.is_array())
        for (const nlohmann::json& value : j)
            if (value.is_structured()) collect_paths(value, path + "[]", out);
}

std::vector<std::string> segments(const std::string& path) {
    std::vector<std::string> out;
    std::stringstream in(path);
    std::string s;
    while (std::getline(in, s, '.')) out.push_back(s);
    return out;
}

// A spec key matches a path segment by segment; `<name>` stands for any one key.
bool key_matches(const std::string& spec_key, const std::string& path) {
    const auto a = segments(spec_key), b = segments(path);
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[i] && !(a[i].size() > 1 && a[i].front() == '<' && a[i].back() == '>')) return false;
    return true;
}

// "string or array" → {string, array}; "number" takes integers too.
bool type_allowed(const std::string& spec_type, const std::string& type) {
    std::set<std::string> allowed;
    std::stringstream in(spec_type);
    std::string word;
    while (in >> word)
        if (word != "or") allowed.insert(word);
    return allowed.count(type) == 1 || (type == "integer" && allowed.count("number") == 1);
}

void check_keys(const std::string& table, const nlohmann::json& written) {
    const auto rows = spec_table(table);
    std::map<std::string, std::set<std::string>> paths;
    collect_paths(written, "", paths);
    REQUIRE(!paths.empty());
    for (const auto& [path, types] : paths) {
        INFO(table << ": the bake writes " << path);
        const SpecRow* row = nullptr;
        for (const SpecRow& r : rows)
            if (key_matches(r.at(0), path)) row = &r;
        REQUIRE(row != nullptr);
        for (const std::string& type : types) {
            INFO("of type " << type << ", the spec says " << row->at(1));
            CHECK(type_allowed(row->at(1), type));
        }
    }
    for (const SpecRow& r : rows) {
        if (r.at(2) != "always") continue;
        INFO(table << ": the spec says " << r.at(0) << " is always written");
        bool present = false;
        for (const auto& entry : paths) present = present || key_matches(r.at(0), entry.first);
        CHECK(present);
    }
}

// A bake that writes every optional key it can: a file input, the boundary, every structure.
std::filesystem::path bake_with_every_key() {
    const auto path = test_dir() / "metadata_keys.cylacc";
    const auto input_file = test_dir() / "metadata_keys_input.vtk";
    std::ofstream(input_file) << "# vtk DataFile Version 3.0\n";
    BakeConfig config;
    config.boundary = true;
    config.input = "synthetic:inlet:0.002";
    BakeOptions options = quiet_options();
    options.input_path = input_file;
    bake_archive(small_part(), config, options, path);
    return path;
}

}  // namespace

TEST_CASE("the metadata keys a bake writes are the spec's") {
    const SceneArchive scene = SceneArchive::open(bake_with_every_key());
    check_keys("MetadataKeys", scene.metadata());
    check_keys("BakeMetadataKeys", scene.bake_metadata());
    const auto names = scene.archive().find(SectionKind::kFieldNames);
    REQUIRE(names.has_value());
    const std::vector<std::byte> text = scene.archive().load(*names);
    check_keys("FieldNameKeys", nlohmann::json::parse(std::string(reinterpret_cast<const char*>(text.data()), text.size())));
}
