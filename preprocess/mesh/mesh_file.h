#pragma once
// One opened single-file mesh (.vtk or .vtu), the unit the .pvd reader strings into a time
// series: geometry and point fields can be read separately, so that a series checks each
// frame's geometry once and later reads only the field values a bake asks for.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/mesh/mesh_reader.h"

namespace cylacc {

class MeshFile {
public:
    virtual ~MeshFile() = default;

    // The path, for error messages.
    virtual const std::string& subject() const = 0;
    // Vertices, hexahedra and cell-type counts; no fields, no check_mesh.
    virtual HexMesh geometry() = 0;
    // The fields this file provides under ReadOptions' rules, in file order.
    virtual std::vector<std::string> field_names() const = 0;
    // One value per point of the field `name` (one of field_names()).
    virtual std::vector<float> read_field(const std::string& name) = 0;
};

// Opens a .vtk or .vtu file by its extension; throws InputError(path, ...) otherwise.
std::unique_ptr<MeshFile> open_mesh_file(const std::filesystem::path& path, const ReadOptions& options);

// The extension in lower case, with its dot (".vtu").
std::string lower_extension(const std::filesystem::path& path);

}  // namespace cylacc
