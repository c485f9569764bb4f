#pragma once
// The meshes the structure tests run on, each with its stored bounds and query set. The
// structures are built by kind (preprocess/structures/structure_builder.h).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/structures/structure_builder.h"
#include "preprocess/synthetic/synthetic_pump.h"
#include "structure_test_meshes.h"
#include "tests/bounds/corpus.h"

namespace cylacc::test {

struct MeshCase {
    std::string name;
    CellMesh mesh;
    std::vector<CellBounds<float>> bounds;
    std::vector<Vec3f> queries;
};

inline MeshCase make_case(const std::string& name) {
    MeshCase c;
    c.name = name;
    std::size_t queries = 1800;
    if (name == "pipe") c.mesh = pipe_mesh(6, 2, 3, 0.0);
    else if (name == "twisted pipe") c.mesh = pipe_mesh(8, 3, 4, 0.3);
    else if (name == "seam annulus") c.mesh = seam_annulus_mesh(3, 7, 3);
    else if (name == "twisted block") c.mesh = twisted_block_mesh(5, 3, 7u);
    else if (name == "corpus axis inside") c.mesh = corpus::axis_inside_cells();
    else if (name == "corpus axis vertex") c.mesh = corpus::axis_vertex_cells();
    else if (name == "corpus axis edge") c.mesh = corpus::axis_edge_cells();
    else if (name == "corpus axis face") c.mesh = corpus::axis_face_cells();
    else if (name == "corpus seam hair") c.mesh = corpus::seam_hair_cells();
    else if (name == "corpus c-shaped") c.mesh = corpus::c_shaped_cells();
    else if (name == "corpus twisted") c.mesh = corpus::twisted_cells(300, 11u);
    else if (name == "corpus needle pancake") c.mesh = corpus::needle_pancake_cells();
    else if (name == "corpus tiny far") c.mesh = corpus::tiny_far_cells();
    else if (name == "corpus degenerate inverted") c.mesh = corpus::degenerate_inverted_cells();
    else if (name == "corpus huge") c.mesh = corpus::huge_cells();
    else if (name == "corpus jittered pipe") c.mesh = corpus::pipe_mesh(4, 24, 3, 0.2, 3u).mesh;
    else if (name == "corpus axis block") c.mesh = corpus::axis_block_mesh(6, 3, 0.2, 5u).mesh;
    else {
        const auto part = parse_pump_part(name.substr(name.find(' ') + 1));  // "pump rotor"
        HexMesh hm = make_pump_part(*part, {.scale = 0.0008, .frame_count = 1, .fields = false});
        c.mesh = make_cell_mesh(hm, AxisFrame{});
        queries = 1200;
    }
    c.bounds = compute_stored_bounds(c.mesh.view());
    c.queries = query_points(c.mesh, queries, 12345u);
    return c;
}

}  // namespace cylacc::test
