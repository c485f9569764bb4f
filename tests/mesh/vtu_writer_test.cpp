// write_vtu -> read_mesh must give the mesh back exactly; the file appears atomically.
#include <cmath>

#include "format/common/atomic_file.h"
#include "mesh_test_support.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/mesh/vtu_writer.h"

using namespace cylacc;
using cylacc::test::ScratchDir;

namespace {

// An n^3 block of hexahedra with irregular double coordinates (not representable in float)
// and a two-field, three-frame series whose values depend on point and frame.
HexMesh make_mesh(int n) {
    HexMesh mesh;
    mesh.name = "block";
    const int m = n + 1;
    for (int k = 0; k < m; ++k)
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i)
                mesh.vertices.push_back({1.0e5 + i + 0.1 * std::sin(i * 1.7 + j), j + 1.0 / 3.0 + 0.01 * k,
                                         k * std::sqrt(2.0)});
    auto idx = [m](int i, int j, int k) { return static_cast<std::uint32_t>((k * m + j) * m + i); };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                mesh.hexes.push_back({idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
                                      idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)});
    mesh.frame_times = {0.0, 0.25, 0.75};
    for (int f = 0; f < 2; ++f) {
        Field field;
        field.name = f == 0 ? "pressure" : "q & <r>";
        field.frame_count = 3;
        field.read = [f](std::size_t frame, std::span<float> out) {
            for (std::size_t i = 0; i < out.size(); ++i)
                out[i] = static_cast<float>(std::cos(0.37 * static_cast<double>(i)) * (1 + f) + static_cast<double>(frame) * 100.0);
        };
        mesh.fields.push_back(std::move(field));
    }
    mesh.input_cell_types[kVtkHexahedron] = mesh.hexes.size();
    return mesh;
}

void check_round_trip(const HexMesh& mesh, const HexMesh& back, std::size_t frame) {
    CHECK(back.vertices == mesh.vertices);
    CHECK(back.hexes == mesh.hexes);
    REQUIRE(back.fields.size() == mesh.fields.size());
    for (const Field& f : mesh.fields) {
        const Field* g = back.find_field(f.name);
        REQUIRE(g != nullptr);
        CHECK(g->frame_count == 1);
        CHECK(g->frame(0, back.vertices.size()) == f.frame(frame, mesh.vertices.size()));
    }
    CHECK(back.input_cell_types == mesh.input_cell_types);
    CHECK(back.skipped_cells == 0);
}

}  // namespace

TEST_CASE("write_vtu raw round trip is exact", "[writer]") {
    ScratchDir dir("vturaw");
    const HexMesh mesh = make_mesh(6);
    write_vtu(mesh, dir / "m.vtu");
    check_round_trip(mesh, read_mesh(dir / "m.vtu"), 0);
}

TEST_CASE("write_vtu zlib round trip is exact, across many blocks", "[writer]") {
    ScratchDir dir("vtuzlib");
    const HexMesh mesh = make_mesh(6);
    VtuWriteOptions options;
    options.compress = true;
    options.block_size = 1000;  // not a multiple of any element size: values straddle blocks
    write_vtu(mesh, dir / "m.vtu", options);
    check_round_trip(mesh, read_mesh(dir / "m.vtu"), 0);
    write_vtu(mesh, dir / "raw.vtu");
    CHECK(std::filesystem::file_size(dir / "m.vtu") < std::filesystem::file_size(dir / "raw.vtu"));
}

TEST_CASE("write_vtu writes the chosen frame and its time", "[writer]") {
    ScratchDir dir("vtuframe");
    const HexMesh mesh = make_mesh(3);
    VtuWriteOptions options;
    options.frame = 2;
    write_vtu(mesh, dir / "m.vtu", options);
    check_round_trip(mesh, read_mesh(dir / "m.vtu"), 2);
    CHECK(test::slurp(dir / "m.vtu").find("Name=\"TimeValue\"") != std::string::npos);
    options.frame = 3;
    test::require_input_error([&] { write_vtu(mesh, dir / "n.vtu", options); }, dir / "n.vtu", "frame 3 requested");
    CHECK(!std::filesystem::exists(dir / "n.vtu"));
}

TEST_CASE("write_vtu replaces an existing file and leaves no temporary", "[writer]") {
    ScratchDir dir("vtureplace");
    test::spit(dir / "m.vtu", "old");
    write_vtu(make_mesh(2), dir / "m.vtu");
    CHECK(read_mesh(dir / "m.vtu").hexes.size() == 8);
    std::size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) (void)e, ++entries;
    CHECK(entries == 1);
}

TEST_CASE("write_vtu into a missing directory fails naming the file", "[writer]") {
    ScratchDir dir("vtumissing");
    test::require_input_error([&] { write_vtu(make_mesh(2), dir / "no" / "m.vtu"); }, dir / "no" / "m.vtu",
                              "cannot create the temporary file");
}

TEST_CASE("AtomicFile without commit leaves the target untouched", "[writer]") {
    ScratchDir dir("atomic");
    test::spit(dir / "t.bin", "old");
    std::filesystem::path temp;
    {
        AtomicFile f(dir / "t.bin");
        temp = f.temp_path();
        f.write("new data", 8);
        CHECK(std::filesystem::exists(temp));
        CHECK(temp.parent_path() == dir.path());
    }
    CHECK(!std::filesystem::exists(temp));
    CHECK(test::slurp(dir / "t.bin") == "old");
    {
        AtomicFile f(dir / "t.bin");
        f.write("new", 3);
        f.commit();
        CHECK(f.committed());
    }
    CHECK(test::slurp(dir / "t.bin") == "new");
}
