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

// One array a file provides as a field.
struct MeshFileField {
    std::string name;
    FieldCentre centre = FieldCentre::vertex;
    std::uint32_t components = 1;
    friend bool operator==(const MeshFileField&, const MeshFileField&) = default;
};

class MeshFile {
public:
    virtual ~MeshFile() = default;

    // The path, for error messages.
    virtual const std::string& subject() const = 0;
    // Vertices, hexahedra and cell-type counts; no fields, no check_mesh.
    virtual HexMesh geometry() = 0;
    // The names of fields(), in its order.
    virtual std::vector<std::string> field_names() const = 0;
    // The fields this file provides under ReadOptions' rules, in file order: point arrays, then
    // cell arrays. A file type that reads point scalars only need not override it.
    virtual std::vector<MeshFileField> fields() const {
        std::vector<MeshFileField> out;
        for (const std::string& name : field_names()) out.push_back({name, FieldCentre::vertex, 1});
        return out;
    }
    // The arrays it saw and does not provide, with the reason, in file order.
    virtual std::vector<SkippedArray> skipped_arrays() const { return {}; }
    // The values of the field `name` (one of fields()): components adjacent, one tuple per point
    // or, for a cell field, per cell kept (those --skip-non-hex drops are dropped here too).
    virtual std::vector<float> read_field(const std::string& name) = 0;
};

// Opens a .vtk or .vtu file by its extension; throws InputError(path, ...) otherwise.
std::unique_ptr<MeshFile> open_mesh_file(const std::filesystem::path& path, const ReadOptions& options);

// The extension in lower case, with its dot (".vtu").
std::string lower_extension(const std::filesystem::path& path);

}  // namespace cylacc
