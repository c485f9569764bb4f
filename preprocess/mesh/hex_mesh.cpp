#include "preprocess/mesh/hex_mesh.h"

#include <cmath>

#include "format/common/error.h"

namespace cylacc {

void check_mesh(const HexMesh& mesh, const std::string& subject) {
    if (mesh.hexes.empty())
        throw InputError(subject, "the mesh has no hexahedral cells");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Vec3d& p = mesh.vertices[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InputError(subject, "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                                          std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
                                          std::to_string(p.z) + ")");
    }
    const std::size_t n = mesh.vertices.size();
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        for (std::uint32_t v : mesh.hexes[c])
            if (v >= n)
                throw InputError(subject, "cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                                              ", but the mesh has " + std::to_string(n) + " vertices");
    if (!mesh.fields.empty()) {
        const std::size_t frames = mesh.fields.front().frame_count;
        for (const Field& f : mesh.fields)
            if (f.frame_count != frames)
                throw InputError(subject, "field '" + f.name + "' has " + std::to_string(f.frame_count) +
                                              " frames but field '" + mesh.fields.front().name + "' has " +
                                              std::to_string(frames));
    }
}

}  // namespace cylacc
