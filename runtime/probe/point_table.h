#pragma once
// cylacc-probe's files: the points it reads and the table of cells and values it writes, each as
// CSV or NumPy .npy, chosen by the file's extension.
//
// Points: CSV rows of three numbers x,y,z (a first line that is not numbers is a header and
// skipped; blank lines are skipped), or a .npy array of shape (N, 3), little-endian float64 or
// float32, C or Fortran order. Anything else (another shape, a fourth column, a coordinate that
// is not a finite number, a truncated file) is one InputError naming the file and the row.
//
// The table: one row per point, columns x, y, z (as given), cell (the cell's index, −1 in none),
// found (1 or 0), then one column per probed field frame, named after the field ("pressure") or,
// when several frames are probed, after the field and the frame ("pressure@3"). CSV writes every
// number with 17 significant digits, so it reads back to the same doubles; .npy writes a
// structured array with those column names (float64, cell int64, found bool).
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/vec3.h"
#include "runtime/probe/point_probe.h"

namespace cylacc {

std::vector<Vec3d> read_points(const std::filesystem::path& path);

struct ProbeTable {
    std::span<const Vec3d> points;
    std::span<const std::uint32_t> cells;
    std::vector<std::string> value_columns;
    std::span<const double> values;  // values[i * value_columns.size() + k]
};

// The value columns' names for `fields`, as the table above names them.
std::vector<std::string> probe_column_names(std::span<const ProbeField> fields);

// Writes atomically (a temporary renamed into place); throws InputError naming the path.
void write_probe_table(const ProbeTable& table, const std::filesystem::path& path);

}  // namespace cylacc
