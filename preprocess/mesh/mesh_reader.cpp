#include "preprocess/mesh/mesh_reader.h"

#include <algorithm>
#include <cctype>
#include <memory>

#include "format/common/error.h"
#include "preprocess/mesh/mesh_file.h"
#include "preprocess/mesh/cgns_reader.h"
#include "preprocess/mesh/pvd_reader.h"
#include "preprocess/mesh/vtk_legacy_reader.h"
#include "preprocess/mesh/vtkhdf_reader.h"
#include "preprocess/mesh/vtu_reader.h"

namespace cylacc {

std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::unique_ptr<MeshFile> open_mesh_file(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string ext = lower_extension(path);
    if (ext == ".vtk") return open_vtk_legacy(path, options);
    if (ext == ".vtu") return open_vtu(path, options);
    throw InputError(path.string(), "unsupported mesh file extension '" + ext + "' (expected .vtk or .vtu)");
}

HexMesh read_mesh(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string subject = path.string();
    const std::string ext = lower_extension(path);
    HexMesh mesh;
    if (ext == ".pvd") {
        mesh = read_pvd(path, options);
    } else if (ext == ".vtkhdf" || ext == ".hdf") {
        mesh = read_vtkhdf(path, options);
    } else if (ext == ".cgns") {
        mesh = read_cgns(path, options);
    } else if (ext == ".vtk" || ext == ".vtu") {
        std::unique_ptr<MeshFile> file = open_mesh_file(path, options);
        mesh = file->geometry();
        mesh.skipped_arrays = file->skipped_arrays();
        for (const MeshFileField& field : file->fields()) {
            auto values = std::make_shared<const std::vector<float>>(file->read_field(field.name));
            Field f{field.name, 1, {}, field.centre, field.components};
            const std::size_t expected = f.value_count(mesh.vertices.size(), mesh.hexes.size());
            if (values->size() != expected)
                throw InputError(subject, "field '" + field.name + "' has " + std::to_string(values->size()) +
                                              " values for " + std::to_string(expected / field.components) +
                                              (field.centre == FieldCentre::cell ? " cells" : " points"));
            const std::string name = field.name;
            f.read = [values, subject, name](std::size_t frame, std::span<float> out) {
                if (frame != 0 || out.size() != values->size())
                    throw InputError(subject, "field '" + name + "': frame " + std::to_string(frame) +
                                                  " requested of a single-frame field");
                std::copy(values->begin(), values->end(), out.begin());
            };
            mesh.fields.push_back(std::move(f));
        }
    } else {
        throw InputError(subject, "unsupported mesh file extension '" + ext + "' (expected .vtk, .vtu, .pvd, .vtkhdf, .hdf or .cgns)");
    }
    check_mesh(mesh, subject);
    return mesh;
}

}  // namespace cylacc
