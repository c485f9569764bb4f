#pragma once
// Builds an acceleration structure by kind: the one entry point of the baker, the benchmarks
// and the tests, so that a structure of one kind built anywhere from the same bounds and
// parameters is the same structure, bit for bit. A new kind of an existing family is a row in
// format/archive/structure_kind.h; a new family is also a case in build_structure() and a member of
// BuiltStructure's variant.
#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>

#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/locate.h"
#include "format/archive/structure_kind.h"
#include "preprocess/structures/bvh.h"
#include "preprocess/structures/structure_params.h"
#include "preprocess/structures/structure_stats.h"
#include "preprocess/structures/two_level_grid.h"

namespace cylacc {

// One built structure of either family, with its kind.
class BuiltStructure {
public:
    BuiltStructure(StructureKind kind, TwoLevelGrid grid);  // kind must be a grid
    BuiltStructure(StructureKind kind, Bvh bvh);            // kind must be a BVH

    StructureKind kind() const { return kind_; }
    bool is_grid() const { return cylacc::is_grid(kind_); }
    const char* name() const { return structure_name(kind_); }
    // The grid or the BVH; asking a structure for the other family throws std::bad_variant_access.
    const TwoLevelGrid& grid() const { return std::get<TwoLevelGrid>(data_); }
    const Bvh& bvh() const { return std::get<Bvh>(data_); }

    // Calls f with the structure's GridView or BvhView and returns what it returns.
    template <class F>
    decltype(auto) visit_view(F&& f) const {
        return std::visit([&](const auto& s) -> decltype(auto) { return f(s.view()); }, data_);
    }

    std::size_t bytes() const;
    double build_seconds() const;
    std::uint32_t locate(const CellMeshView& mesh, Vec3f p, LocateCounters& counters) const;
    // Locates points[i] into out[i] on `threads` threads (format/geometry/locate.h), adding the work;
    // with `neighbours` (a cell_neighbours section), consecutive points coherently.
    void locate_batch(const CellMeshView& mesh, std::span<const Vec3f> points, std::span<std::uint32_t> out,
                      LocateCounters& counters, unsigned threads = 0,
                      std::span<const std::uint32_t> neighbours = {}) const;
    // The paper's rows for this structure, built over `bounds` of `mesh`.
    StructureStats stats(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds) const;

private:
    StructureKind kind_;
    std::variant<TwoLevelGrid, Bvh> data_;
};

// The structure of `kind` over the cells' stored bounds: the two-level grid or the binned-SAH
// BVH in the kind's space (preprocess/structures/two_level_grid_builder.h,
// binned_sah_builder.h). Throws InputError as those builders do.
BuiltStructure build_structure(StructureKind kind, std::span<const CellBounds<float>> bounds,
                               const StructureParams& params = {});

}  // namespace cylacc
