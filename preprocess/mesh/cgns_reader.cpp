#include "preprocess/mesh/cgns_reader.h"

#include <cgns_io.h>
#include <cgnslib.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "format/common/error.h"
#include "preprocess/mesh/cell_assembly.h"
#include "preprocess/mesh/hdf5_file.h"
#include "preprocess/mesh/solver_fields.h"

namespace cylacc {
namespace {

// A file cannot hold more values than this many times its size (HDF5's deflate expands at most
// ~1032:1), so sizes past it are refused before anything is allocated for them.
constexpr std::uint64_t kMaxExpansion = 1100;
constexpr std::int64_t kMaxSteps = 1000000;

// What a CGNS element type is to the mesh: a volume cell of a VTK type, or a face, edge or
// node of a boundary section, which is not a cell.
struct ElementKind {
    bool is_cell = false;
    int vtk_type = 0;
};

std::optional<ElementKind> element_kind(CGNS_ENUMT(ElementType_t) type) {
    switch (type) {
        case CGNS_ENUMV(NODE): case CGNS_ENUMV(BAR_2): case CGNS_ENUMV(BAR_3): case CGNS_ENUMV(BAR_4):
        case CGNS_ENUMV(BAR_5): case CGNS_ENUMV(TRI_3): case CGNS_ENUMV(TRI_6): case CGNS_ENUMV(TRI_9):
        case CGNS_ENUMV(TRI_10): case CGNS_ENUMV(TRI_12): case CGNS_ENUMV(TRI_15): case CGNS_ENUMV(QUAD_4):
        case CGNS_ENUMV(QUAD_8): case CGNS_ENUMV(QUAD_9): case CGNS_ENUMV(QUAD_12): case CGNS_ENUMV(QUAD_16):
        case CGNS_ENUMV(QUAD_P4_16): case CGNS_ENUMV(QUAD_25): case CGNS_ENUMV(NGON_n):
            return ElementKind{false, 0};
        case CGNS_ENUMV(TETRA_4): return ElementKind{true, kVtkTetra};
        case CGNS_ENUMV(PYRA_5): return ElementKind{true, kVtkPyramid};
        case CGNS_ENUMV(PENTA_6): return ElementKind{true, kVtkWedge};
        case CGNS_ENUMV(HEXA_8): return ElementKind{true, kVtkHexahedron};
        case CGNS_ENUMV(TETRA_10): return ElementKind{true, 24};   // VTK_QUADRATIC_TETRA
        case CGNS_ENUMV(PYRA_13): return ElementKind{true, 27};    // VTK_QUADRATIC_PYRAMID
        case CGNS_ENUMV(PENTA_15): return ElementKind{true, 26};   // VTK_QUADRATIC_WEDGE
        case CGNS_ENUMV(PENTA_18): return ElementKind{true, 32};   // VTK_BIQUADRATIC_QUADRATIC_WEDGE
        case CGNS_ENUMV(HEXA_20): return ElementKind{true, 25};    // VTK_QUADRATIC_HEXAHEDRON
        case CGNS_ENUMV(HEXA_27): return ElementKind{true, 29};    // VTK_TRIQUADRATIC_HEXAHEDRON
        case CGNS_ENUMV(TETRA_16): case CGNS_ENUMV(TETRA_20): case CGNS_ENUMV(TETRA_22): case CGNS_ENUMV(TETRA_34):
        case CGNS_ENUMV(TETRA_35):
            return ElementKind{true, 71};  // VTK_LAGRANGE_TETRAHEDRON
        case CGNS_ENUMV(PYRA_14): case CGNS_ENUMV(PYRA_21): case CGNS_ENUMV(PYRA_29): case CGNS_ENUMV(PYRA_30):
        case CGNS_ENUMV(PYRA_P4_29): case CGNS_ENUMV(PYRA_50): case CGNS_ENUMV(PYRA_55):
            return ElementKind{true, 74};  // VTK_LAGRANGE_PYRAMID
        case CGNS_ENUMV(PENTA_24): case CGNS_ENUMV(PENTA_38): case CGNS_ENUMV(PENTA_40): case CGNS_ENUMV(PENTA_33):
        case CGNS_ENUMV(PENTA_66): case CGNS_ENUMV(PENTA_75):
            return ElementKind{true, 73};  // VTK_LAGRANGE_WEDGE
        case CGNS_ENUMV(HEXA_32): case CGNS_ENUMV(HEXA_56): case CGNS_ENUMV(HEXA_64): case CGNS_ENUMV(HEXA_44):
        case CGNS_ENUMV(HEXA_98): case CGNS_ENUMV(HEXA_125):
            return ElementKind{true, 72};  // VTK_LAGRANGE_HEXAHEDRON
        case CGNS_ENUMV(NFACE_n): return ElementKind{true, 42};  // VTK_POLYHEDRON
        default: return std::nullopt;
    }
}

std::string element_type_name(CGNS_ENUMT(ElementType_t) type) {
    const int t = static_cast<int>(type);
    if (t >= 0 && t < NofValidElementTypes) return cg_ElementTypeName(type);
    return "element type " + std::to_string(t);
}

std::string trimmed(const char* text, std::size_t size) {
    std::string s(text, strnlen(text, size));
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

struct Zone {
    int index = 0;
    std::string name;
    bool structured = false;
    std::array<std::uint64_t, 3> vertex_dims{};  // structured: ni, nj, nk
    std::uint64_t vertex_count = 0, cell_count = 0;
    std::size_t first_vertex = 0, first_cell = 0;  // in the merged mesh, before cells are dropped
};

// One field of the merged mesh and, per zone and frame, where each of its components is.
struct FieldSource {
    std::string name;
    FieldCentre centre = FieldCentre::vertex;
    std::vector<std::string> arrays;  // the DataArray of each component
};

struct SolutionArray {
    std::string name;
    bool floating = false;
};

struct Solution {
    int index = 0;
    std::string name;
    std::optional<FieldCentre> centre;  // nullopt: a location that is not read (FaceCenter, ...)
    std::string refusal;                // non-empty: why this solution cannot be read
    std::vector<SolutionArray> arrays;
};

class CgnsFile {
public:
    CgnsFile(const std::filesystem::path& path, const ReadOptions& options) : subject_(path.string()), options_(options) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) fail("cannot open: no such file");
        file_bytes_ = std::filesystem::file_size(path, ec);
        int file_type = 0;
        if (cg_is_cgns(subject_.c_str(), &file_type) != CG_OK) fail("is not a CGNS file (or is truncated or damaged)");
        check_library_version();
        if (cg_open(subject_.c_str(), CG_MODE_READ, &fn_) != CG_OK) {
            fn_ = -1;
            fail(std::string("the CGNS library cannot open the file (") + cg_get_error() + ")");
        }
    }
    CgnsFile(const CgnsFile&) = delete;
    CgnsFile& operator=(const CgnsFile&) = delete;
    ~CgnsFile() {
        if (fn_ >= 0) cg_close(fn_);
    }

    HexMesh read() {
        int bases = 0;
        check(cg_nbases(fn_, &bases), "cannot count the bases");
        if (bases != 1) fail("holds " + std::to_string(bases) + " CGNS bases; files of one base are read");
        char base_name[33] = {};
        int cell_dim = 0, phys_dim = 0;
        check(cg_base_read(fn_, kBase, base_name, &cell_dim, &phys_dim), "cannot read the base");
        if (cell_dim != 3 || phys_dim != 3)
            fail("base '" + trimmed(base_name, 33) + "' has cell dimension " + std::to_string(cell_dim) +
                 " and physical dimension " + std::to_string(phys_dim) + "; volume meshes in 3-D are read");

        HexMesh mesh;
        CellArrays cells;
        read_zones(mesh, cells);
        assemble_cells(cells, mesh.vertices.size(), options_, subject_, mesh);
        input_cells_ = cells.types.size();
        for (std::size_t c = 0; c < cells.types.size(); ++c)
            if (cells.types[c] == kVtkHexahedron) kept_cells_.push_back(c);
        read_periodicity(mesh);
        read_fields(mesh);
        return mesh;
    }

private:
    static constexpr int kBase = 1;

    [[noreturn]] void fail(const std::string& problem) const { throw InputError(subject_, problem); }

    // The CGNS library refuses files that a library of a newer major version wrote (4.x files
    // may hold nodes 3.x does not know, ElementStartOffset of MIXED sections among them), with
    // a message that names neither version; the file's CGNSLibraryVersion node is read through
    // the library's node layer, which opens such files, to name both.
    void check_library_version() const {
        int cgio = 0;
        if (cgio_open_file(subject_.c_str(), CGIO_MODE_READ, CGIO_FILE_NONE, &cgio) != CG_OK) return;  // cg_open says why
        double root = 0, node = 0;
        float version = 0;
        char type[CGIO_MAX_DATATYPE_LENGTH + 1] = {};
        int dims = 0;
        cgsize_t size[CGIO_MAX_DIMENSIONS] = {};
        const bool found = cgio_get_root_id(cgio, &root) == CG_OK &&
                           cgio_get_node_id(cgio, root, "CGNSLibraryVersion", &node) == CG_OK &&
                           cgio_get_data_type(cgio, node, type) == CG_OK && std::strcmp(type, "R4") == 0 &&
                           cgio_get_dimensions(cgio, node, &dims, size) == CG_OK && dims == 1 && size[0] == 1 &&
                           cgio_read_all_data_type(cgio, node, "R4", &version) == CG_OK;
        cgio_close_file(cgio);
        if (!found || !std::isfinite(version)) return;  // cg_open judges a file without a readable version
        const int file_major = static_cast<int>(std::floor(version + 1e-3f));
        const int library_major = CGNS_VERSION / 1000;
        if (file_major > library_major) {
            char text[32];
            std::snprintf(text, sizeof text, "%g", static_cast<double>(version));
            fail(std::string("was written by version ") + text + " of the CGNS library; cylacc is built with version " +
                 std::to_string(library_major) + "." + std::to_string(CGNS_VERSION / 100 % 10) +
                 ", which reads files of version " + std::to_string(library_major) + ".x and older");
        }
    }
    void check(int status, const std::string& what) const {
        if (status != CG_OK) fail(what + " (" + cg_get_error() + ")");
    }
    std::string zone_text(const Zone& z) const { return "zone '" + z.name + "'"; }

    void check_budget(std::uint64_t values, const std::string& what) const {
        if (values > kMaxExpansion * file_bytes_ + 4096)
            fail(what + " declares " + std::to_string(values) + " values, more than the file's " +
                 std::to_string(file_bytes_) + " bytes can hold");
    }
    // a * b, checked against the budget without overflowing.
    std::uint64_t budgeted_product(std::uint64_t a, std::uint64_t b, const std::string& what) const {
        if (b != 0 && a > (kMaxExpansion * file_bytes_ + 4096) / b)
            fail(what + " declares more values than the file's " + std::to_string(file_bytes_) + " bytes can hold");
        return a * b;
    }

    // ---- zones, coordinates and cells

    void read_zones(HexMesh& mesh, CellArrays& cells) {
        int count = 0;
        check(cg_nzones(fn_, kBase, &count), "cannot count the zones");
        if (count < 1) fail("the base has no zones");
        for (int z = 1; z <= count; ++z) {
            Zone zone;
            zone.index = z;
            char name[33] = {};
            cgsize_t size[9] = {};
            CGNS_ENUMT(ZoneType_t) type{};
            check(cg_zone_type(fn_, kBase, z, &type), "cannot read the type of zone " + std::to_string(z));
            check(cg_zone_read(fn_, kBase, z, name, size), "cannot read zone " + std::to_string(z));
            zone.name = trimmed(name, 33);
            zone.structured = type == CGNS_ENUMV(Structured);
            if (!zone.structured && type != CGNS_ENUMV(Unstructured)) fail(zone_text(zone) + " has no known zone type");
            if (zone.structured) {
                zone.vertex_count = 1;
                zone.cell_count = 1;
                for (int k = 0; k < 3; ++k) {
                    if (size[k] < 2)
                        fail(zone_text(zone) + " has " + std::to_string(size[k]) + " vertices along index " +
                             std::to_string(k + 1) + "; a block needs at least 2");
                    zone.vertex_dims[static_cast<std::size_t>(k)] = static_cast<std::uint64_t>(size[k]);
                    zone.vertex_count = budgeted_product(zone.vertex_count, static_cast<std::uint64_t>(size[k]), zone_text(zone));
                    zone.cell_count *= static_cast<std::uint64_t>(size[k] - 1);  // below vertex_count
                }
            } else {
                if (size[0] < 1 || size[1] < 0) fail(zone_text(zone) + " declares " + std::to_string(size[0]) +
                                                      " vertices and " + std::to_string(size[1]) + " cells");
                zone.vertex_count = static_cast<std::uint64_t>(size[0]);
                zone.cell_count = static_cast<std::uint64_t>(size[1]);
                check_budget(zone.vertex_count, zone_text(zone));
                check_budget(zone.cell_count, zone_text(zone));
            }
            zone.first_vertex = mesh.vertices.size();
            zone.first_cell = cells.types.size();
            read_coordinates(zone, mesh);
            if (zone.structured) structured_cells(zone, cells);
            else unstructured_cells(zone, cells);
            zones_.push_back(zone);
        }
    }

    // The index range of every vertex (cell: every cell) of a zone, for the *_read calls.
    void full_range(const Zone& z, bool cells, cgsize_t rmin[3], cgsize_t rmax[3]) const {
        for (int k = 0; k < 3; ++k) {
            rmin[k] = 1;
            rmax[k] = 1;
        }
        if (z.structured) {
            for (std::size_t k = 0; k < 3; ++k) rmax[k] = static_cast<cgsize_t>(z.vertex_dims[k] - (cells ? 1 : 0));
        } else {
            rmax[0] = static_cast<cgsize_t>(cells ? z.cell_count : z.vertex_count);
        }
    }

    // The values a DataArray_t under the node cg_goto went to holds, checked against `expected`.
    void check_array_size(int array, std::uint64_t expected, const std::string& what) const {
        char name[33] = {};
        CGNS_ENUMT(DataType_t) type{};
        int rank = 0;
        cgsize_t dims[12] = {};
        check(cg_array_info(array, name, &type, &rank, dims), "cannot read the size of " + what);
        if (rank < 1 || rank > 3) fail(what + " has rank " + std::to_string(rank));
        std::uint64_t values = 1;
        for (int k = 0; k < rank; ++k) {
            if (dims[k] < 0) fail(what + " has a negative dimension");
            values = budgeted_product(values, static_cast<std::uint64_t>(dims[k]), what);
        }
        if (values != expected)
            fail(what + " holds " + std::to_string(values) + " values where " + std::to_string(expected) + " are expected");
    }

    void read_coordinates(const Zone& z, HexMesh& mesh) {
        const char* axes[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
        check(cg_goto(fn_, kBase, "Zone_t", z.index, "GridCoordinates_t", 1, "end"),
              zone_text(z) + " has no GridCoordinates");
        int arrays = 0;
        check(cg_narrays(&arrays), "cannot list the coordinates of " + zone_text(z));
        int found = 0;
        for (int a = 1; a <= arrays; ++a) {
            char name[33] = {};
            CGNS_ENUMT(DataType_t) type{};
            int rank = 0;
            cgsize_t dims[12] = {};
            check(cg_array_info(a, name, &type, &rank, dims), "cannot read the coordinates of " + zone_text(z));
            const std::string n = trimmed(name, 33);
            for (const char* axis : axes)
                if (n == axis) {
                    ++found;
                    if (type != CGNS_ENUMV(RealSingle) && type != CGNS_ENUMV(RealDouble))
                        fail(n + " of " + zone_text(z) + " is not a floating-point array");
                    check_array_size(a, z.vertex_count, n + " of " + zone_text(z));
                }
        }
        if (found != 3) fail(zone_text(z) + " lacks CoordinateX, CoordinateY or CoordinateZ (Cartesian coordinates are read)");
        std::vector<double> xyz[3];
        cgsize_t rmin[3], rmax[3];
        full_range(z, false, rmin, rmax);
        for (int k = 0; k < 3; ++k) {
            xyz[k].resize(z.vertex_count);
            check(cg_coord_read(fn_, kBase, z.index, axes[k], CGNS_ENUMV(RealDouble), rmin, rmax, xyz[k].data()),
                  "cannot read " + std::string(axes[k]) + " of " + zone_text(z));
        }
        for (std::size_t v = 0; v < z.vertex_count; ++v) mesh.vertices.push_back({xyz[0][v], xyz[1][v], xyz[2][v]});
    }

    void structured_cells(const Zone& z, CellArrays& cells) const {
        const std::uint64_t ni = z.vertex_dims[0], nj = z.vertex_dims[1], nk = z.vertex_dims[2];
        const auto id = [&](std::uint64_t i, std::uint64_t j, std::uint64_t k) {
            return static_cast<std::int64_t>(z.first_vertex + i + ni * (j + nj * k));
        };
        for (std::uint64_t k = 0; k + 1 < nk; ++k)
            for (std::uint64_t j = 0; j + 1 < nj; ++j)
                for (std::uint64_t i = 0; i + 1 < ni; ++i) {
                    for (const std::int64_t v : {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                                                 id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                                                 id(i, j + 1, k + 1)})
                        cells.connectivity.push_back(v);
                    cells.types.push_back(kVtkHexahedron);
                    cells.ends.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
                }
    }

    struct Section {
        int index = 0;
        std::string name;
        CGNS_ENUMT(ElementType_t) type{};
        cgsize_t start = 0, end = 0;
    };

    void unstructured_cells(const Zone& z, CellArrays& cells) const {
        int count = 0;
        check(cg_nsections(fn_, kBase, z.index, &count), "cannot count the sections of " + zone_text(z));
        std::vector<Section> sections;
        for (int s = 1; s <= count; ++s) {
            Section sec;
            sec.index = s;
            char name[33] = {};
            int boundary = 0, parent = 0;
            check(cg_section_read(fn_, kBase, z.index, s, name, &sec.type, &sec.start, &sec.end, &boundary, &parent),
                  "cannot read section " + std::to_string(s) + " of " + zone_text(z));
            sec.name = trimmed(name, 33);
            if (sec.start < 1 || sec.end < sec.start)
                fail("section '" + sec.name + "' of " + zone_text(z) + " numbers its elements " +
                     std::to_string(sec.start) + " to " + std::to_string(sec.end));
            sections.push_back(sec);
        }
        // Cell-centred solutions follow the volume elements in element-number order.
        std::stable_sort(sections.begin(), sections.end(), [](const Section& a, const Section& b) { return a.start < b.start; });
        std::uint64_t volume_cells = 0;
        for (const Section& sec : sections) volume_cells += section_cells(z, sec, cells);
        if (volume_cells != z.cell_count)
            fail(zone_text(z) + " declares " + std::to_string(z.cell_count) + " cells but its sections hold " +
                 std::to_string(volume_cells) + " volume elements");
    }

    // Appends the volume elements of one section; returns how many there were.
    std::uint64_t section_cells(const Zone& z, const Section& sec, CellArrays& cells) const {
        const std::string what = "section '" + sec.name + "' of " + zone_text(z);
        const auto count = static_cast<std::uint64_t>(sec.end - sec.start + 1);
        check_budget(count, what);
        cgsize_t data_size = 0;
        check(cg_ElementDataSize(fn_, kBase, z.index, sec.index, &data_size), "cannot size " + what);
        if (data_size < 0) fail(what + " has a negative size");
        check_budget(static_cast<std::uint64_t>(data_size), what);
        std::vector<cgsize_t> elements(static_cast<std::size_t>(data_size));
        std::vector<cgsize_t> offsets;
        const bool polymorphic = sec.type == CGNS_ENUMV(MIXED) || sec.type == CGNS_ENUMV(NGON_n) ||
                                 sec.type == CGNS_ENUMV(NFACE_n);
        if (polymorphic) {
            offsets.resize(count + 1);
            check(cg_poly_elements_read(fn_, kBase, z.index, sec.index, elements.data(), offsets.data(), nullptr),
                  "cannot read the elements of " + what);
            if (offsets.front() != 0 || offsets.back() != data_size)
                fail(what + " has element offsets from " + std::to_string(offsets.front()) + " to " +
                     std::to_string(offsets.back()) + " for " + std::to_string(data_size) + " entries");
            for (std::size_t e = 0; e < count; ++e)
                if (offsets[e + 1] <= offsets[e]) fail(what + " has decreasing element offsets at element " + std::to_string(e));
        } else {
            const std::optional<ElementKind> kind = element_kind(sec.type);
            if (!kind) fail(what + " holds " + element_type_name(sec.type) + " elements, which are not read");
            if (!kind->is_cell) return 0;  // a boundary section
            int npe = 0;
            if (cg_npe(sec.type, &npe) != CG_OK || npe <= 0 || static_cast<std::uint64_t>(data_size) != count * std::uint64_t(npe))
                fail(what + " holds " + std::to_string(data_size) + " vertex ids for " + std::to_string(count) + " " +
                     element_type_name(sec.type) + " elements");
            check(cg_elements_read(fn_, kBase, z.index, sec.index, elements.data(), nullptr),
                  "cannot read the elements of " + what);
            offsets.resize(count + 1);
            for (std::size_t e = 0; e <= count; ++e) offsets[e] = static_cast<cgsize_t>(e * std::uint64_t(npe));
        }
        if (sec.type == CGNS_ENUMV(NGON_n)) return 0;  // faces of the NFACE_n cells
        std::uint64_t added = 0;
        for (std::size_t e = 0; e < count; ++e) {
            auto type = sec.type;
            std::size_t first = static_cast<std::size_t>(offsets[e]);
            const auto last = static_cast<std::size_t>(offsets[e + 1]);
            if (sec.type == CGNS_ENUMV(MIXED)) {
                const cgsize_t code = elements[first++];
                if (code < 0 || code >= NofValidElementTypes)  // checked before it becomes an enum value
                    fail(what + " element " + std::to_string(e) + " has the unknown element type " + std::to_string(code));
                type = static_cast<CGNS_ENUMT(ElementType_t)>(code);
                const std::optional<ElementKind> kind = element_kind(type);
                int npe = 0;
                if (!kind || type == CGNS_ENUMV(MIXED) || cg_npe(type, &npe) != CG_OK || npe <= 0)
                    fail(what + " element " + std::to_string(e) + " has " + element_type_name(type) + ", not read in a MIXED section");
                if (last - first != static_cast<std::size_t>(npe))
                    fail(what + " element " + std::to_string(e) + " is a " + element_type_name(type) + " of " +
                         std::to_string(last - first) + " vertices, not " + std::to_string(npe));
                if (!kind->is_cell) continue;
            }
            const ElementKind kind = *element_kind(type);
            cells.types.push_back(kind.vtk_type);
            if (type != CGNS_ENUMV(NFACE_n))  // NFACE_n lists faces, not vertices
                for (std::size_t k = first; k < last; ++k) {
                    const cgsize_t v = elements[k];
                    if (v < 1 || static_cast<std::uint64_t>(v) > z.vertex_count)
                        fail(what + " element " + std::to_string(e) + " refers to vertex " + std::to_string(v) +
                             ", but the zone has " + std::to_string(z.vertex_count) + " (numbered from 1)");
                    cells.connectivity.push_back(static_cast<std::int64_t>(z.first_vertex) + v - 1);
                }
            cells.ends.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
            ++added;
        }
        return added;
    }

    // ---- periodicity

    void read_periodicity(HexMesh& mesh) const {
        for (const Zone& z : zones_) {
            int n = 0;
            check(cg_n1to1(fn_, kBase, z.index, &n), "cannot count the 1-to-1 connections of " + zone_text(z));
            for (int i = 1; i <= n; ++i) {
                char name[33] = {}, donor[33] = {};
                cgsize_t range[6], donor_range[6];
                int transform[3];
                check(cg_1to1_read(fn_, kBase, z.index, i, name, donor, range, donor_range, transform),
                      "cannot read 1-to-1 connection " + std::to_string(i) + " of " + zone_text(z));
                float c[3], a[3], t[3];
                const int status = cg_1to1_periodic_read(fn_, kBase, z.index, i, c, a, t);
                if (status == CG_NODE_NOT_FOUND) continue;
                check(status, "cannot read the periodicity of connection '" + trimmed(name, 33) + "' of " + zone_text(z));
                add_periodicity(mesh, z, trimmed(name, 33), trimmed(donor, 33), c, a, t);
            }
            check(cg_nconns(fn_, kBase, z.index, &n), "cannot count the connections of " + zone_text(z));
            for (int i = 1; i <= n; ++i) {
                char name[33] = {}, donor[33] = {};
                CGNS_ENUMT(GridLocation_t) location{};
                CGNS_ENUMT(GridConnectivityType_t) type{};
                CGNS_ENUMT(PointSetType_t) set{}, donor_set{};
                CGNS_ENUMT(ZoneType_t) donor_zone{};
                CGNS_ENUMT(DataType_t) donor_data{};
                cgsize_t points = 0, donor_points = 0;
                check(cg_conn_info(fn_, kBase, z.index, i, name, &location, &type, &set, &points, donor, &donor_zone,
                                   &donor_set, &donor_data, &donor_points),
                      "cannot read connection " + std::to_string(i) + " of " + zone_text(z));
                float c[3], a[3], t[3];
                const int status = cg_conn_periodic_read(fn_, kBase, z.index, i, c, a, t);
                if (status == CG_NODE_NOT_FOUND) continue;
                check(status, "cannot read the periodicity of connection '" + trimmed(name, 33) + "' of " + zone_text(z));
                add_periodicity(mesh, z, trimmed(name, 33), trimmed(donor, 33), c, a, t);
            }
        }
    }

    void add_periodicity(HexMesh& mesh, const Zone& z, const std::string& connection, const std::string& donor,
                         const float c[3], const float a[3], const float t[3]) const {
        DeclaredPeriodicity p{z.name, connection, donor, {}, {}, {}};
        for (std::size_t k = 0; k < 3; ++k) {
            p.rotation_centre[k] = c[k];
            p.rotation_angle[k] = a[k];
            p.translation[k] = t[k];
            if (!std::isfinite(c[k]) || !std::isfinite(a[k]) || !std::isfinite(t[k]))
                fail("the periodicity of connection '" + connection + "' of " + zone_text(z) + " is not finite");
        }
        mesh.periodicity.push_back(std::move(p));
    }

    // ---- time steps and solutions

    // TimeValues of BaseIterativeData, or nullopt when the file has none.
    std::optional<std::vector<double>> read_times() const {
        char name[33] = {};
        int steps = 0;
        const int status = cg_biter_read(fn_, kBase, name, &steps);
        if (status == CG_NODE_NOT_FOUND) return std::nullopt;
        check(status, "cannot read BaseIterativeData");
        if (steps < 1 || steps > kMaxSteps) fail("BaseIterativeData declares " + std::to_string(steps) + " steps");
        std::vector<double> times(static_cast<std::size_t>(steps));
        check(cg_goto(fn_, kBase, "BaseIterativeData_t", 1, "end"), "cannot open BaseIterativeData");
        int arrays = 0;
        check(cg_narrays(&arrays), "cannot list BaseIterativeData");
        for (int a = 1; a <= arrays; ++a) {
            char array_name[33] = {};
            CGNS_ENUMT(DataType_t) type{};
            int rank = 0;
            cgsize_t dims[12] = {};
            check(cg_array_info(a, array_name, &type, &rank, dims), "cannot read BaseIterativeData");
            if (trimmed(array_name, 33) != "TimeValues") continue;
            check_array_size(a, times.size(), "BaseIterativeData/TimeValues");
            check(cg_array_read_as(a, CGNS_ENUMV(RealDouble), times.data()), "cannot read BaseIterativeData/TimeValues");
            for (double t : times)
                if (!std::isfinite(t)) fail("BaseIterativeData/TimeValues holds a non-finite time");
            return times;
        }
        for (std::size_t k = 0; k < times.size(); ++k) times[k] = static_cast<double>(k);  // no times: the step numbers
        return times;
    }

    // FlowSolutionPointers of a zone's ZoneIterativeData, or nullopt when it has none.
    std::optional<std::vector<std::string>> read_pointers(const Zone& z, std::size_t steps) const {
        char name[33] = {};
        if (cg_ziter_read(fn_, kBase, z.index, name) != CG_OK) return std::nullopt;
        check(cg_goto(fn_, kBase, "Zone_t", z.index, "ZoneIterativeData_t", 1, "end"),
              "cannot open the ZoneIterativeData of " + zone_text(z));
        int arrays = 0;
        check(cg_narrays(&arrays), "cannot list the ZoneIterativeData of " + zone_text(z));
        for (int a = 1; a <= arrays; ++a) {
            char array_name[33] = {};
            CGNS_ENUMT(DataType_t) type{};
            int rank = 0;
            cgsize_t dims[12] = {};
            check(cg_array_info(a, array_name, &type, &rank, dims), "cannot read the ZoneIterativeData of " + zone_text(z));
            if (trimmed(array_name, 33) != "FlowSolutionPointers") continue;
            const std::string what = "FlowSolutionPointers of " + zone_text(z);
            if (type != CGNS_ENUMV(Character) || rank != 2 || dims[0] < 1 || dims[0] > 64 ||
                static_cast<std::size_t>(dims[1]) != steps)
                fail(what + " is not " + std::to_string(steps) + " names, one per step of BaseIterativeData");
            std::vector<char> text(static_cast<std::size_t>(dims[0]) * steps);
            check(cg_array_read(a, text.data()), "cannot read " + what);
            std::vector<std::string> names;
            for (std::size_t s = 0; s < steps; ++s)
                names.push_back(trimmed(text.data() + s * static_cast<std::size_t>(dims[0]), static_cast<std::size_t>(dims[0])));
            return names;
        }
        return std::nullopt;
    }

    std::vector<Solution> read_solutions(const Zone& z) const {
        int count = 0;
        check(cg_nsols(fn_, kBase, z.index, &count), "cannot count the FlowSolutions of " + zone_text(z));
        std::vector<Solution> out;
        for (int s = 1; s <= count; ++s) {
            Solution sol;
            sol.index = s;
            char name[33] = {};
            CGNS_ENUMT(GridLocation_t) location{};
            check(cg_sol_info(fn_, kBase, z.index, s, name, &location),
                  "cannot read FlowSolution " + std::to_string(s) + " of " + zone_text(z));
            sol.name = trimmed(name, 33);
            if (location == CGNS_ENUMV(Vertex)) sol.centre = FieldCentre::vertex;
            else if (location == CGNS_ENUMV(CellCenter)) sol.centre = FieldCentre::cell;
            CGNS_ENUMT(PointSetType_t) set{};
            cgsize_t points = 0;
            check(cg_sol_ptset_info(fn_, kBase, z.index, s, &set, &points), "cannot read FlowSolution '" + sol.name + "'");
            if (set != CGNS_ENUMV(PointSetTypeNull)) sol.refusal = "holds values at a point list, which is not read";
            check(cg_goto(fn_, kBase, "Zone_t", z.index, "FlowSolution_t", s, "end"), "cannot open FlowSolution '" + sol.name + "'");
            int rind[6] = {};
            const int rind_status = cg_rind_read(rind);
            if (rind_status == CG_OK && std::any_of(rind, rind + 6, [](int r) { return r != 0; }))
                sol.refusal = "has rind planes, which are not read";
            int fields = 0;
            check(cg_nfields(fn_, kBase, z.index, s, &fields), "cannot count the arrays of FlowSolution '" + sol.name + "'");
            for (int f = 1; f <= fields; ++f) {
                char field_name[33] = {};
                CGNS_ENUMT(DataType_t) type{};
                check(cg_field_info(fn_, kBase, z.index, s, f, &type, field_name),
                      "cannot read array " + std::to_string(f) + " of FlowSolution '" + sol.name + "'");
                sol.arrays.push_back({trimmed(field_name, 33), type == CGNS_ENUMV(RealSingle) || type == CGNS_ENUMV(RealDouble)});
            }
            out.push_back(std::move(sol));
        }
        return out;
    }

    // The fields one step's solutions of a zone provide, X/Y/Z triples joined into vectors.
    std::vector<FieldSource> fields_of(const std::vector<const Solution*>& solutions, const Zone& z) const {
        std::vector<FieldSource> out;
        for (const Solution* sol : solutions) {
            if (!sol->refusal.empty()) fail("FlowSolution '" + sol->name + "' of " + zone_text(z) + " " + sol->refusal);
            const auto has = [&](const std::string& name) {
                return std::any_of(sol->arrays.begin(), sol->arrays.end(),
                                   [&](const SolutionArray& a) { return a.floating && a.name == name; });
            };
            std::vector<std::string> used;
            for (const SolutionArray& a : sol->arrays) {
                if (!a.floating || std::find(used.begin(), used.end(), a.name) != used.end()) continue;
                FieldSource f{a.name, *sol->centre, {a.name}};
                const std::string stem = a.name.substr(0, a.name.size() - 1);
                if (a.name.size() > 1 && a.name.back() == 'X' && has(stem + "Y") && has(stem + "Z"))
                    f = FieldSource{stem, *sol->centre, {a.name, stem + "Y", stem + "Z"}};
                used.insert(used.end(), f.arrays.begin(), f.arrays.end());
                for (const FieldSource& other : out)
                    if (other.name == f.name && other.centre == f.centre)
                        fail("two FlowSolutions of " + zone_text(z) + " hold '" + f.name + "' at the " +
                             (f.centre == FieldCentre::cell ? "cell centres" : "vertices"));
                out.push_back(std::move(f));
            }
        }
        return out;
    }

    // The values of one field over one zone at one step, components side by side.
    std::vector<double> zone_values(const Zone& z, const Solution& sol, const FieldSource& f) const {
        const bool cells = f.centre == FieldCentre::cell;
        const std::uint64_t count = cells ? z.cell_count : z.vertex_count;
        const std::size_t components = f.arrays.size();
        std::vector<double> out(count * components), one(count);
        cgsize_t rmin[3], rmax[3];
        full_range(z, cells, rmin, rmax);
        for (std::size_t c = 0; c < components; ++c) {
            const std::string what = "'" + f.arrays[c] + "' of FlowSolution '" + sol.name + "' of " + zone_text(z);
            const auto at = std::find_if(sol.arrays.begin(), sol.arrays.end(),
                                         [&](const SolutionArray& a) { return a.name == f.arrays[c]; });
            check(cg_goto(fn_, kBase, "Zone_t", z.index, "FlowSolution_t", sol.index, "end"), "cannot open " + what);
            check_array_size(static_cast<int>(at - sol.arrays.begin()) + 1, count, what);
            check(cg_field_read(fn_, kBase, z.index, sol.index, f.arrays[c].c_str(), CGNS_ENUMV(RealDouble), rmin, rmax,
                                one.data()),
                  "cannot read " + what);
            for (std::size_t i = 0; i < count; ++i) out[i * components + c] = one[i];
        }
        return out;
    }

    void read_fields(HexMesh& mesh) {
        const std::optional<std::vector<double>> times = read_times();
        std::size_t frames = 1;
        // solutions[z][k]: the solutions zone z contributes to frame k.
        std::vector<std::vector<Solution>> all(zones_.size());
        std::vector<std::vector<std::vector<const Solution*>>> solutions(zones_.size());
        std::vector<std::optional<std::vector<std::string>>> pointers(zones_.size());
        bool any_pointers = false;
        for (std::size_t z = 0; z < zones_.size(); ++z) {
            all[z] = read_solutions(zones_[z]);
            // Integer arrays (ids, labels) are no field; each is named once, whatever its zones.
            for (const Solution& s : all[z])
                for (const SolutionArray& a : s.arrays)
                    if (!a.floating && std::none_of(mesh.skipped_arrays.begin(), mesh.skipped_arrays.end(),
                                                    [&](const SkippedArray& k) { return k.name == a.name; }))
                        mesh.skipped_arrays.push_back({a.name, unreadable_array_reason(true, 1)});
            if (times) pointers[z] = read_pointers(zones_[z], times->size());
            any_pointers = any_pointers || pointers[z].has_value();
        }
        if (any_pointers) {
            frames = times->size();
            mesh.frame_times = *times;
        } else if (times && times->size() == 1) {
            mesh.frame_times = *times;  // one step, as a file of a one-file-per-step series has
        }
        for (std::size_t z = 0; z < zones_.size(); ++z) {
            solutions[z].resize(frames);
            if (!any_pointers) {
                for (const Solution& s : all[z])
                    if (s.centre) solutions[z][0].push_back(&s);
                continue;
            }
            if (!pointers[z])
                fail(zone_text(zones_[z]) + " has no FlowSolutionPointers, but other zones name their solution per step");
            for (std::size_t k = 0; k < frames; ++k) {
                const std::string& name = (*pointers[z])[k];
                const auto it = std::find_if(all[z].begin(), all[z].end(), [&](const Solution& s) { return s.name == name; });
                if (it == all[z].end())
                    fail("FlowSolutionPointers of " + zone_text(zones_[z]) + " names '" + name + "' for step " +
                         std::to_string(k) + ", which the zone does not have");
                if (!it->centre)
                    fail("FlowSolution '" + name + "' of " + zone_text(zones_[z]) + " is neither at Vertex nor at CellCenter");
                solutions[z][k].push_back(&*it);
            }
        }

        // The fields are those of the first zone's first step; every zone and step must match.
        const std::vector<FieldSource> fields = fields_of(solutions[0][0], zones_[0]);
        const auto key = [](const FieldSource& f) { return std::make_tuple(f.name, f.centre, f.arrays.size()); };
        for (std::size_t z = 0; z < zones_.size(); ++z)
            for (std::size_t k = 0; k < frames; ++k) {
                const std::vector<FieldSource> here = fields_of(solutions[z][k], zones_[z]);
                for (const FieldSource& f : fields)
                    if (std::none_of(here.begin(), here.end(), [&](const FieldSource& h) { return key(h) == key(f); }))
                        fail(zone_text(zones_[z]) + " has no " + (f.centre == FieldCentre::cell ? "cell" : "vertex") +
                             " field '" + f.name + "' at step " + std::to_string(k) + ", which " + zone_text(zones_[0]) +
                             " has; every zone must provide the same fields");
            }

        for (const FieldSource& source : fields) {
            Field field;
            const bool renamed = source.centre == FieldCentre::cell &&
                                 std::any_of(fields.begin(), fields.end(), [&](const FieldSource& f) {
                                     return f.centre == FieldCentre::vertex && f.name == source.name;
                                 });
            field.name = renamed ? source.name + "_cell" : source.name;
            field.centre = source.centre;
            field.components = static_cast<std::uint32_t>(source.arrays.size());
            field.frame_count = frames;
            const std::size_t rows = source.centre == FieldCentre::cell ? input_cells_ : mesh.vertices.size();
            auto values = std::make_shared<std::vector<std::vector<float>>>();
            for (std::size_t k = 0; k < frames; ++k) {
                std::vector<double> merged(rows * field.components);
                for (std::size_t z = 0; z < zones_.size(); ++z) {
                    const Zone& zone = zones_[z];
                    const std::vector<FieldSource> here = fields_of(solutions[z][k], zone);
                    const FieldSource& f = *std::find_if(here.begin(), here.end(), [&](const FieldSource& h) { return key(h) == key(source); });
                    const Solution* sol = nullptr;
                    for (const Solution* s : solutions[z][k])
                        for (const SolutionArray& a : s->arrays)
                            if (a.name == f.arrays[0] && *s->centre == f.centre) sol = s;
                    const std::vector<double> v = zone_values(zone, *sol, f);
                    const std::size_t first = source.centre == FieldCentre::cell ? zone.first_cell : zone.first_vertex;
                    std::copy(v.begin(), v.end(), merged.begin() + static_cast<std::ptrdiff_t>(first * field.components));
                }
                values->emplace_back(field.value_count(mesh.vertices.size(), mesh.hexes.size()));
                const std::string what = "field '" + field.name + "' at step " + std::to_string(k);
                if (source.centre == FieldCentre::cell) select_cells(merged, kept_cells_, field.components, values->back(), subject_, what);
                else narrow_values(merged, values->back(), subject_, what);
            }
            const std::string subject = subject_, name = field.name;
            field.read = [values, subject, name](std::size_t frame, std::span<float> out) {
                if (frame >= values->size() || out.size() != (*values)[frame].size())
                    throw InputError(subject, "field '" + name + "': frame " + std::to_string(frame) + " of " +
                                                  std::to_string(out.size()) + " values is not in the file");
                std::copy((*values)[frame].begin(), (*values)[frame].end(), out.begin());
            };
            mesh.fields.push_back(std::move(field));
        }
    }

    std::string subject_;
    ReadOptions options_;
    int fn_ = -1;
    std::uint64_t file_bytes_ = 0;
    std::vector<Zone> zones_;
    std::size_t input_cells_ = 0;
    std::vector<std::size_t> kept_cells_;
};

}  // namespace

namespace {

HexMesh read_one_cgns(const std::filesystem::path& path, const ReadOptions& options) {
    // The CGNS library keeps its open files and its error message in globals and stores through
    // HDF5, which is not thread-safe either: one reader at a time, under HDF5's lock.
    std::lock_guard lock(hdf5_lock());
    CgnsFile file(path, options);
    HexMesh mesh = file.read();
    mesh.name = path.stem().string();
    return mesh;
}

// The files a pattern with one '*' in its file name matches, ordered by what the '*' stands
// for: as numbers when every match is digits (step_9 before step_10), as text otherwise.
std::vector<std::filesystem::path> series_files(const std::filesystem::path& pattern) {
    const std::string name = pattern.filename().string();
    const std::size_t star = name.find('*');
    if (name.find('*', star + 1) != std::string::npos)
        throw InputError(pattern.string(), "a file series pattern has one '*', in the file name");
    const std::string prefix = name.substr(0, star), suffix = name.substr(star + 1);
    const std::filesystem::path dir = pattern.has_parent_path() ? pattern.parent_path() : ".";
    std::vector<std::pair<std::string, std::filesystem::path>> matches;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string n = entry.path().filename().string();
        if (n.size() < prefix.size() + suffix.size() || !n.starts_with(prefix) || !n.ends_with(suffix)) continue;
        matches.emplace_back(n.substr(prefix.size(), n.size() - prefix.size() - suffix.size()), entry.path());
    }
    if (ec) throw InputError(pattern.string(), "cannot list the folder " + dir.string() + " (" + ec.message() + ")");
    if (matches.empty()) throw InputError(pattern.string(), "no file matches the pattern");
    const bool numeric = std::all_of(matches.begin(), matches.end(), [](const auto& m) {
        return !m.first.empty() && m.first.size() < 19 &&
               std::all_of(m.first.begin(), m.first.end(), [](char c) { return c >= '0' && c <= '9'; });
    });
    std::sort(matches.begin(), matches.end(), [numeric](const auto& a, const auto& b) {
        return numeric ? std::stoll(a.first) < std::stoll(b.first) : a.first < b.first;
    });
    std::vector<std::filesystem::path> files;
    for (const auto& m : matches) files.push_back(m.second);
    return files;
}

// One file per time step: every file must hold the mesh of the first and the same fields; their
// frames follow one another, at the times the files' BaseIterativeData give, else at the
// files' step numbers.
HexMesh read_cgns_series(const std::filesystem::path& pattern, const ReadOptions& options) {
    const std::vector<std::filesystem::path> files = series_files(pattern);
    HexMesh mesh = read_one_cgns(files[0], options);
    std::string stem = pattern.stem().string();
    stem = stem.substr(0, stem.find('*'));
    while (!stem.empty() && (stem.back() == '_' || stem.back() == '-' || stem.back() == '.')) stem.pop_back();
    mesh.name = stem.empty() ? files[0].stem().string() : stem;
    if (files.size() == 1) return mesh;

    std::vector<HexMesh> steps;
    for (std::size_t k = 1; k < files.size(); ++k) {
        HexMesh step = read_one_cgns(files[k], options);
        const std::string subject = files[k].string();
        if (step.vertices != mesh.vertices || step.hexes != mesh.hexes)
            throw InputError(subject, "has another mesh than " + files[0].string() +
                                          "; a series of files must share one mesh");
        for (const Field& f : mesh.fields) {
            const Field* g = step.find_field(f.name);
            if (!g || g->centre != f.centre || g->components != f.components)
                throw InputError(subject, "lacks the field '" + f.name + "' that " + files[0].string() + " has");
        }
        if (step.fields.size() != mesh.fields.size())
            throw InputError(subject, "has other fields than " + files[0].string());
        steps.push_back(std::move(step));
    }
    std::vector<double> times;
    const auto add_times = [&times](const HexMesh& m, std::size_t frames) {
        for (std::size_t k = 0; k < frames; ++k)
            times.push_back(k < m.frame_times.size() ? m.frame_times[k] : static_cast<double>(times.size()));
    };
    const std::size_t frames_per_file = mesh.fields.empty() ? 1 : mesh.fields[0].frame_count;
    add_times(mesh, frames_per_file);
    for (const HexMesh& step : steps) add_times(step, frames_per_file);
    for (Field& f : mesh.fields) {
        std::vector<FrameReader> readers{f.read};
        for (const HexMesh& step : steps) readers.push_back(step.find_field(f.name)->read);
        const std::size_t per_file = f.frame_count;
        f.frame_count = per_file * readers.size();
        f.read = [readers, per_file](std::size_t frame, std::span<float> out) {
            readers.at(frame / per_file)(frame % per_file, out);
        };
    }
    mesh.frame_times = times;
    return mesh;
}

}  // namespace

HexMesh read_cgns(const std::filesystem::path& path, const ReadOptions& options) {
    if (path.filename().string().find('*') != std::string::npos) return read_cgns_series(path, options);
    return read_one_cgns(path, options);
}

}  // namespace cylacc
