#pragma once
// The field tables, JSON arrays with one object per field:
//   field_names (kind 0x0031), the point scalars, one field_values section per frame:
//     [{"name": "pressure", "association": "point", "frames": [{"id": 0, "time": 0.0}, ...]}, ...]
//   field_tuple_names (kind 0x0033, version 1.2), cell fields and vector or tensor fields, one
//   field_tuples section per frame; "components" is present when it is not 1:
//     [{"name": "U", "association": "cell", "components": 3, "frames": [...]}, ...]
// with frames in ascending id. Point scalars stay in field_names so that a 1.1 reader, which
// ignores the 1.2 kinds, still finds them. The encoder writes what the decoder reads;
// FieldNameEntry (format/archive/content_layout.h) is the parsed form.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/archive/content_layout.h"

namespace cylacc {

// Which table a text is: field_names admits point scalars only.
enum class FieldTable { kPointScalars, kTuples };

// True for a field that goes to field_names (a point scalar), false for field_tuple_names.
inline bool in_field_names(const FieldNameEntry& f) { return !f.per_cell() && f.components == 1; }

// The section's JSON for `fields` (the bake also embeds both tables in the metadata's "fields").
nlohmann::json field_names_json(const std::vector<FieldNameEntry>& fields);

// Parses a table's text; throws InputError(subject, ...) on a malformed table: not an array, an
// entry without a string "name" or an array "frames", an association other than "point" (or,
// in field_tuple_names, "cell"), components other than 1 (or, in field_tuple_names, 1, 3, 6, 9),
// a frame id that is not an unsigned 32-bit number, a non-numeric time, frames out of ascending
// order, a repeated name. A frame without "time" gets its id as time.
std::vector<FieldNameEntry> parse_field_names(std::string_view json_text, const std::string& subject,
                                              FieldTable table = FieldTable::kPointScalars);

}  // namespace cylacc
