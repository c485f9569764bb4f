#include "preprocess/mesh/face_neighbours.h"

#include <algorithm>
#include <array>

#include "format/geometry/cell_neighbours.h"
#include "format/geometry/hex.h"

namespace cylacc {
namespace {

struct FaceKey {
    std::array<std::uint32_t, 4> vertices;  // ascending
    std::uint32_t cell;
    std::uint32_t face;
};

bool same_face(const FaceKey& a, const FaceKey& b) { return a.vertices == b.vertices; }

}  // namespace

std::vector<CellNeighbourRow> compute_face_neighbours(const CellMeshView& mesh) {
    const std::size_t cells = mesh.hexes.size();
    CellNeighbourRow none;
    none.fill(kNoCell);
    std::vector<CellNeighbourRow> neighbours(cells, none);
    std::vector<FaceKey> faces;
    faces.reserve(cells * kHexFaceCount);
    for (std::size_t c = 0; c < cells; ++c) {
        for (std::uint32_t f = 0; f < kHexFaceCount; ++f) {
            FaceKey key{{}, static_cast<std::uint32_t>(c), f};
            for (int k = 0; k < 4; ++k) key.vertices[k] = mesh.hexes[c][static_cast<std::size_t>(kHexFaces[f][k])];
            std::sort(key.vertices.begin(), key.vertices.end());
            // A repeated vertex: the face is collapsed (an axis cell's), and matching it by its
            // vertex set could pair it with an unrelated collapsed face.
            if (std::adjacent_find(key.vertices.begin(), key.vertices.end()) != key.vertices.end()) continue;
            faces.push_back(key);
        }
    }
    std::sort(faces.begin(), faces.end(), [](const FaceKey& a, const FaceKey& b) {
        return a.vertices != b.vertices ? a.vertices < b.vertices : a.cell < b.cell;
    });
    for (std::size_t i = 0; i < faces.size();) {
        std::size_t j = i + 1;
        while (j < faces.size() && same_face(faces[i], faces[j])) ++j;
        // Exactly two cells, and not one cell twice (a cell folded onto itself).
        if (j - i == 2 && faces[i].cell != faces[i + 1].cell) {
            neighbours[faces[i].cell][faces[i].face] = faces[i + 1].cell;
            neighbours[faces[i + 1].cell][faces[i + 1].face] = faces[i].cell;
        }
        i = j;
    }
    return neighbours;
}

std::uint64_t count_linked_faces(std::span<const CellNeighbourRow> neighbours) {
    std::uint64_t linked = 0;
    for (const CellNeighbourRow& row : neighbours)
        for (std::uint32_t n : row) linked += n != kNoCell ? 1 : 0;
    return linked;
}

}  // namespace cylacc
