#pragma once
// Point location and field probes on the CPU, through an archive's acceleration structures:
// what cylacc-probe and the Python module's locate and probe run, one implementation, so that
// both give the same cells, coordinates and values bit for bit.
//
// Points are given in world coordinates (double) and taken into the archive's axis frame the
// way the bake took the mesh there (AxisFrame::to_local in double, then float32: AxisFramePoints),
// so a probe asks exactly the question the structures answer (docs/DESIGN.md §1.3). Location is
// locate_batch (format/geometry/locate.h): coherent across the cell_neighbours section where the
// archive stores one, on many threads, with answers that do not depend on the thread count.
//
// A probed value is the field interpolated in the found cell (docs/DESIGN.md §1.1): trilinearly
// at the predicate's float (u, v, w) clamped to the unit cube, or by the paper's inverse distance
// weights, both in double from the float32 corner values; with kCellConstant, a cell field's
// value in the found cell as stored. A cell field probed otherwise is first averaged to the
// vertices, and a vector's or tensor's part (ProbeField::name "U:radial", format/archive/
// field_spec.h) taken per stored value. A point in no cell gets NaN.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "format/archive/field_spec.h"
#include "format/archive/scene_archive.h"
#include "format/archive/structure_kind.h"
#include "format/geometry/interpolation.h"
#include "format/geometry/locate.h"
#include "format/geometry/vec3.h"

namespace cylacc {

struct LocateRequest {
    std::optional<StructureKind> structure;  // unset: the best stored one (choose_structure)
    bool coherent = true;                    // walk from the previous point's cell first
    unsigned threads = 0;                    // 0: all hardware threads
};

// `size` elements of T (a number or a record of numbers) in storage that nothing fills first:
// batch location writes every element, on its threads, so a million points cost no memset and no
// page faults before the work starts. The storage can be handed on (to a numpy array) whole.
template <class T>
class OutputArray {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

  public:
    explicit OutputArray(std::size_t size = 0)
        : storage_(std::make_unique_for_overwrite<std::byte[]>(size * sizeof(T))), size_(size) {}
    std::size_t size() const { return size_; }
    T* data() { return reinterpret_cast<T*>(storage_.get()); }
    const T* data() const { return reinterpret_cast<const T*>(storage_.get()); }
    T& operator[](std::size_t i) { return data()[i]; }
    const T& operator[](std::size_t i) const { return data()[i]; }
    operator std::span<T>() { return {data(), size_}; }
    operator std::span<const T>() const { return {data(), size_}; }

  private:
    std::unique_ptr<std::byte[]> storage_;
    std::size_t size_ = 0;
};

struct PointLocations {
    StructureKind structure = StructureKind::cyl_bvh;
    OutputArray<std::uint32_t> cells;  // kNoCell where no cell contains the point
    OutputArray<Vec3f> uvw;            // the point's parametric coordinates in its cell; NaN outside
    // A periodic archive's copy of each point's cell (format/geometry/periodic_fold.h): the stored
    // cell turned by copy·2π/N holds it. Empty for an archive that is not periodic.
    OutputArray<std::uint32_t> copies;
    LocateCounters counters;
};

// The cells as users see them: in a periodic archive copy k's cell c is the whole wheel's cell
// k·M + c (M the stored cells), the id it has in the wheel replicated copy after copy; otherwise
// the stored cells. Done in place, after any probe_values of the same locations.
void name_wheel_cells(const SceneArchive& archive, PointLocations& locations, unsigned threads = 0);

// World points as the structures see them: in the archive's axis frame, each converted when it
// is read (no second array of points, and no pass over them before location starts): the float32
// point (hi) the structures take and what is left of the double (lo), which cells with two-float
// positions are tested with (format/geometry/cell_mesh.h).
class AxisFramePoints {
  public:
    AxisFramePoints(const SceneArchive& archive, std::span<const Vec3d> world)
        : frame_(archive.mesh().frame), world_(world) {}
    std::size_t size() const { return world_.size(); }
    SplitPoint operator[](std::size_t i) const { return split_point(frame_.to_local(world_[i])); }
    std::span<const Vec3d> world() const { return world_; }

  private:
    AxisFrame frame_;
    std::span<const Vec3d> world_;
};

// Throws InputError(subject, ...) naming the first point with a coordinate that is not finite;
// on `threads` threads (0: all).
void check_finite_points(std::span<const Vec3d> world_points, const std::string& subject, unsigned threads = 0);

// Locates the points; cells and uvw are filled for every point.
PointLocations locate_points(const SceneArchive& archive, const AxisFramePoints& points, const LocateRequest& request);

// One field at one frame.
struct ProbeField {
    std::string name;  // a field spec: "p", "U:x", "U:tangential"
    std::uint32_t frame = 0;
};

// values[i * fields.size() + k]: field k at point i (NaN outside). Throws InputError naming the
// fields or frames the archive holds when one is absent.
std::vector<double> probe_values(const SceneArchive& archive, const AxisFramePoints& points,
                                 const PointLocations& locations, std::span<const ProbeField> fields,
                                 Interpolation interpolation, unsigned threads = 0);

// Every stored field at its first stored frame: what a probe without a field list reads.
std::vector<ProbeField> default_probe_fields(const SceneArchive& archive);

}  // namespace cylacc
