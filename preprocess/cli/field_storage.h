#pragma once
// Which of a mesh's fields a bake stores, and how the bake and the dry run speak of what solver
// files carry beyond that: the archive holds vertex and cell fields of 1, 3, 6 or 9 components
// (scalars, vectors, symmetric and full tensors: schemas/ARCHIVE.md, field_tuples), so a field of
// another component count (which the VTKHDF and CGNS readers could hand over) is named as not
// stored instead of being dropped unsaid; and the periodicity CGNS zones declare.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

struct UnstoredField {
    std::string name;
    std::string reason;  // "2 components"
};

struct FieldStoragePlan {
    // The --fields list the bake runs with: `asked` as given, or, when `asked` is unset (all)
    // and some fields cannot be stored, the names of those that can.
    std::optional<std::vector<std::string>> fields;
    std::vector<UnstoredField> unstored;
};

// Throws InputError("--fields", ...) if `asked` names a field that cannot be stored.
FieldStoragePlan plan_field_storage(const HexMesh& mesh, const std::optional<std::vector<std::string>>& asked);

// Why `field` cannot be stored, or "" when it can.
std::string unstorable_reason(const Field& field);

nlohmann::json unstored_fields_json(const std::vector<UnstoredField>& unstored);
// "  fields not stored (...): a (cell-centred), b (3 components)\n", or "" when none.
std::string unstored_fields_text(const std::vector<UnstoredField>& unstored);

nlohmann::json periodicity_json(const std::vector<DeclaredPeriodicity>& periodicity);
// One line per declared periodic connection, each starting "  periodic ", or "" when none.
std::string periodicity_text(const std::vector<DeclaredPeriodicity>& periodicity);

}  // namespace cylacc
