#include "preprocess/mesh/vtkhdf_reader.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "format/common/error.h"
#include "preprocess/mesh/cell_assembly.h"
#include "preprocess/mesh/hdf5_file.h"
#include "preprocess/mesh/solver_fields.h"

namespace cylacc {
namespace {

const std::string kRoot = "/VTKHDF";
const std::string kSteps = "/VTKHDF/Steps";

// Counts and offsets above this cannot describe a real mesh and are refused before they are
// summed, so that no sum of file values can overflow.
constexpr std::int64_t kMaxCount = std::int64_t{1} << 40;

// Where one time step's parts sit in the file's arrays (all zero for a file without Steps).
struct StepLayout {
    std::int64_t part_first = 0, part_count = 0;
    std::int64_t point_base = 0, cell_base = 0, connectivity_base = 0;
    bool operator==(const StepLayout&) const = default;
};

// One step's geometry as the file holds it, before any cell is dropped.
struct StepGeometry {
    HexMesh mesh;                          // vertices, hexes, input_cell_types, skipped_cells
    std::vector<std::size_t> kept_cells;   // input cell index of each of mesh.hexes
    std::size_t input_cells = 0;
};

class VtkHdfFile {
public:
    VtkHdfFile(const std::filesystem::path& path, const ReadOptions& options) : options_(options) {
        std::lock_guard lock(hdf5_lock());
        // Fields read lazily keep the file open; whoever drops the last of them closes it.
        file_ = std::shared_ptr<Hdf5File>(new Hdf5File(path.string()), [](Hdf5File* f) {
            std::lock_guard closing(hdf5_lock());
            delete f;
        });
        if (!file_->exists(kRoot)) fail("has no /VTKHDF group (not a VTKHDF file)");
        const auto type = file_->string_attribute(kRoot, "Type");
        if (!type) fail("the /VTKHDF group has no Type attribute");
        if (*type != "UnstructuredGrid") fail("is a VTKHDF " + *type + "; only UnstructuredGrid is read");
        const auto version = file_->integer_attribute(kRoot, "Version");
        if (!version) fail("the /VTKHDF group has no Version attribute");
        if ((*version)[0] < 1 || (*version)[0] > 2)
            fail("has VTKHDF version " + std::to_string((*version)[0]) + "; versions 1 and 2 are read");
        part_rows_ = count_rows("NumberOfPoints");
        if (count_rows("NumberOfCells") != part_rows_ || count_rows("NumberOfConnectivityIds") != part_rows_)
            fail("NumberOfPoints, NumberOfCells and NumberOfConnectivityIds have different lengths");
        read_steps();
    }

    HexMesh read() {
        std::lock_guard lock(hdf5_lock());
        StepGeometry first = geometry(steps_[0]);
        for (std::size_t s = 1; s < steps_.size(); ++s) {
            if (steps_[s] == steps_[0]) continue;  // the mesh written once
            const StepGeometry other = geometry(steps_[s]);
            if (other.mesh.vertices != first.mesh.vertices || other.mesh.hexes != first.mesh.hexes)
                fail("step " + std::to_string(s) + " has another mesh than step 0; a moving or changing mesh is not read");
        }
        HexMesh mesh = std::move(first.mesh);
        mesh.frame_times = times_;
        kept_cells_ = std::make_shared<const std::vector<std::size_t>>(std::move(first.kept_cells));
        input_points_ = mesh.vertices.size();
        input_cells_ = first.input_cells;
        add_fields("PointData", FieldCentre::vertex, mesh);
        add_fields("CellData", FieldCentre::cell, mesh);
        return mesh;
    }

private:
    [[noreturn]] void fail(const std::string& problem) const { throw InputError(file_->subject(), problem); }

    std::uint64_t count_rows(const std::string& name) const {
        const auto shape = file_->shape(kRoot + "/" + name);
        if (shape.dims.size() != 1) fail("dataset '" + kRoot + "/" + name + "' is not one-dimensional");
        return shape.rows();
    }

    // One value of a one-dimensional integer dataset, checked to lie in [0, kMaxCount].
    std::int64_t count_at(const std::string& path, std::uint64_t row) const {
        const std::int64_t v = file_->read_integers(path, row, 1)[0];
        if (v < 0 || v > kMaxCount)
            fail("'" + path + "' row " + std::to_string(row) + " holds " + std::to_string(v) +
                 ", not a count or offset");
        return v;
    }

    void read_steps() {
        if (!file_->exists(kSteps)) {
            steps_.push_back({0, static_cast<std::int64_t>(part_rows_), 0, 0, 0});
            return;
        }
        auto n = file_->integer_attribute(kSteps, "NSteps");
        if (!n) n = file_->integer_attribute(kSteps, "NumberOfSteps");
        if (!n) fail("the /VTKHDF/Steps group has no NSteps attribute");
        const std::int64_t count = (*n)[0];
        if (count < 1 || count > 1000000) fail("/VTKHDF/Steps declares " + std::to_string(count) + " steps");
        const auto values = file_->read_doubles(kSteps + "/Values", 0, static_cast<std::uint64_t>(count));
        for (double t : values)
            if (!std::isfinite(t)) fail("/VTKHDF/Steps/Values holds a non-finite time");
        times_ = values;
        for (std::int64_t s = 0; s < count; ++s) {
            const auto row = static_cast<std::uint64_t>(s);
            StepLayout l;
            l.part_first = count_at(kSteps + "/PartOffsets", row);
            l.part_count = count_at(kSteps + "/NumberOfParts", row);
            l.point_base = count_at(kSteps + "/PointOffsets", row);
            l.cell_base = count_at(kSteps + "/CellOffsets", row);
            l.connectivity_base = count_at(kSteps + "/ConnectivityIdOffsets", row);
            if (l.part_count < 1 || static_cast<std::uint64_t>(l.part_first + l.part_count) > part_rows_)
                fail("step " + std::to_string(s) + " uses parts [" + std::to_string(l.part_first) + ", " +
                     std::to_string(l.part_first + l.part_count) + ") but the file describes " +
                     std::to_string(part_rows_));
            steps_.push_back(l);
        }
    }

    StepGeometry geometry(const StepLayout& step) const {
        StepGeometry g;
        CellArrays cells;
        std::int64_t points = step.point_base, cell_rows = step.cell_base, connectivity = step.connectivity_base;
        for (std::int64_t p = step.part_first; p < step.part_first + step.part_count; ++p) {
            const auto row = static_cast<std::uint64_t>(p);
            const std::int64_t np = count_at(kRoot + "/NumberOfPoints", row);
            const std::int64_t nc = count_at(kRoot + "/NumberOfCells", row);
            const std::int64_t nconn = count_at(kRoot + "/NumberOfConnectivityIds", row);
            const std::string part = "part " + std::to_string(p);

            const std::size_t vertex_shift = g.mesh.vertices.size();
            if (file_->shape(kRoot + "/Points").columns() != 3) fail("/VTKHDF/Points does not have 3 columns");
            const auto xyz = file_->read_doubles(kRoot + "/Points", static_cast<std::uint64_t>(points),
                                                 static_cast<std::uint64_t>(np));
            for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) g.mesh.vertices.push_back({xyz[i], xyz[i + 1], xyz[i + 2]});

            // Offsets holds NumberOfCells + 1 entries per part, hence the part index in its row.
            const auto offsets = file_->read_integers(kRoot + "/Offsets", static_cast<std::uint64_t>(cell_rows + p),
                                                      static_cast<std::uint64_t>(nc + 1));
            const auto types = file_->read_integers(kRoot + "/Types", static_cast<std::uint64_t>(cell_rows),
                                                    static_cast<std::uint64_t>(nc));
            const auto conn = file_->read_integers(kRoot + "/Connectivity", static_cast<std::uint64_t>(connectivity),
                                                   static_cast<std::uint64_t>(nconn));
            if (offsets.front() != 0 || offsets.back() != nconn)
                fail(part + "'s Offsets run from " + std::to_string(offsets.front()) + " to " +
                     std::to_string(offsets.back()) + ", not from 0 to its " + std::to_string(nconn) +
                     " connectivity ids");
            const auto conn_shift = static_cast<std::int64_t>(cells.connectivity.size());
            for (std::int64_t c = 0; c < nc; ++c) {
                cells.types.push_back(types[static_cast<std::size_t>(c)]);
                cells.ends.push_back(conn_shift + offsets[static_cast<std::size_t>(c + 1)]);
            }
            for (std::size_t k = 0; k < conn.size(); ++k) {
                if (conn[k] < 0 || conn[k] >= np)
                    fail(part + "'s connectivity id " + std::to_string(k) + " is point " + std::to_string(conn[k]) +
                         ", but the part has " + std::to_string(np) + " points");
                cells.connectivity.push_back(conn[k] + static_cast<std::int64_t>(vertex_shift));
            }
            points += np;
            cell_rows += nc;
            connectivity += nconn;
        }
        assemble_cells(cells, g.mesh.vertices.size(), options_, file_->subject(), g.mesh);
        g.input_cells = cells.types.size();
        for (std::size_t c = 0; c < cells.types.size(); ++c)
            if (cells.types[c] == kVtkHexahedron || cells.types[c] == kVtkVoxel) g.kept_cells.push_back(c);
        return g;
    }

    // The row of `group`'s array `name` at which step s begins.
    std::uint64_t data_offset(const std::string& group, const std::string& name, std::size_t s) const {
        if (!file_->exists(kSteps)) return 0;
        const std::string offsets = kSteps + "/" + group + "Offsets/" + name;
        if (!file_->exists(offsets)) fail("the transient file has no " + offsets + " for its array '" + name + "'");
        return static_cast<std::uint64_t>(count_at(offsets, s));
    }

    void add_fields(const std::string& group, FieldCentre centre, HexMesh& mesh) {
        const std::string dir = kRoot + "/" + group;
        if (!file_->exists(dir)) return;
        for (const std::string& array : file_->children(dir)) {
            const std::string path = dir + "/" + array;
            const auto shape = file_->shape(path);
            const std::uint64_t components = shape.columns();
            if (shape.number_class != H5NumberClass::floating || !is_field_component_count(components)) {
                const std::string reason = unreadable_array_reason(shape.number_class != H5NumberClass::floating, components);
                mesh.skipped_arrays.push_back({array, reason.empty() ? "not a float array" : reason});
                continue;
            }
            const std::string name = centre == FieldCentre::cell && mesh.find_field(array) ? array + "_cell" : array;
            const std::size_t rows = centre == FieldCentre::vertex ? input_points_ : input_cells_;
            std::vector<std::uint64_t> starts;
            for (std::size_t s = 0; s < steps_.size(); ++s) starts.push_back(data_offset(group, array, s));

            auto file = file_;
            auto kept = kept_cells_;
            const auto read_frame = [file, kept, path, centre, rows, components, starts](std::size_t frame,
                                                                                         std::span<float> out) {
                if (frame >= starts.size())
                    throw InputError(file->subject(), "'" + path + "' has no frame " + std::to_string(frame));
                std::vector<double> values;
                {
                    std::lock_guard lock(hdf5_lock());
                    values = file->read_doubles(path, starts[frame], rows);
                }
                if (centre == FieldCentre::vertex)
                    narrow_values(values, out, file->subject(), "'" + path + "'");
                else
                    select_cells(values, *kept, static_cast<std::size_t>(components), out, file->subject(), "'" + path + "'");
            };
            Field field;
            field.name = name;
            field.frame_count = steps_.size();
            field.centre = centre;
            field.components = static_cast<std::uint32_t>(components);
            const std::size_t value_count = field.value_count(mesh.vertices.size(), mesh.hexes.size());
            field.read = options_.lazy_frames ? checked_lazy_frames(read_frame, value_count)
                                              : eager_frames(read_frame, field.frame_count, value_count);
            mesh.fields.push_back(std::move(field));
        }
    }

    ReadOptions options_;
    std::shared_ptr<Hdf5File> file_;
    std::uint64_t part_rows_ = 0;
    std::vector<StepLayout> steps_;
    std::vector<double> times_;
    std::shared_ptr<const std::vector<std::size_t>> kept_cells_;
    std::size_t input_points_ = 0, input_cells_ = 0;
};

}  // namespace

HexMesh read_vtkhdf(const std::filesystem::path& path, const ReadOptions& options) {
    VtkHdfFile file(path, options);
    HexMesh mesh = file.read();
    mesh.name = path.stem().string();
    return mesh;
}

}  // namespace cylacc
