#pragma once
// The field_names section (kind 0x0031): a JSON array, one object per field,
//   [{"name": "pressure", "association": "point", "frames": [{"id": 0, "time": 0.0}, ...]}, ...]
// with frames in ascending id. The encoder writes what the decoder reads; FieldNameEntry
// (format/archive/content_layout.h) is the parsed form.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/archive/content_layout.h"

namespace cylacc {

// The section's JSON for `fields` (the bake also embeds it in the metadata's "fields").
nlohmann::json field_names_json(const std::vector<FieldNameEntry>& fields);

// Parses the section's text; throws InputError(subject, ...) on a malformed table: not an array,
// an entry without a string "name" or an array "frames", an association other than "point", a
// frame id that is not an unsigned 32-bit number, a non-numeric time, frames out of ascending
// order, a repeated name. A frame without "time" gets its id as time.
std::vector<FieldNameEntry> parse_field_names(std::string_view json_text, const std::string& subject);

}  // namespace cylacc
