#include "preprocess/structures/structure_builder.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "preprocess/structures/binned_sah_builder.h"
#include "preprocess/structures/two_level_grid_builder.h"

namespace cylacc {

BuiltStructure::BuiltStructure(StructureKind kind, TwoLevelGrid grid) : kind_(kind), data_(std::move(grid)) {
    if (!cylacc::is_grid(kind)) throw std::logic_error(std::string(structure_name(kind)) + " is not a grid");
}

BuiltStructure::BuiltStructure(StructureKind kind, Bvh bvh) : kind_(kind), data_(std::move(bvh)) {
    if (cylacc::is_grid(kind)) throw std::logic_error(std::string(structure_name(kind)) + " is not a BVH");
}

std::size_t BuiltStructure::bytes() const {
    return std::visit([](const auto& s) { return s.bytes(); }, data_);
}

double BuiltStructure::build_seconds() const {
    return std::visit([](const auto& s) { return s.build_seconds; }, data_);
}

std::uint32_t BuiltStructure::locate(const CellMeshView& mesh, Vec3f p, LocateCounters& counters) const {
    return visit_view([&](const auto& view) { return cylacc::locate(view, mesh, p, counters); });
}

void BuiltStructure::locate_batch(const CellMeshView& mesh, std::span<const Vec3f> points,
                                  std::span<std::uint32_t> out, LocateCounters& counters, unsigned threads,
                                  std::span<const std::uint32_t> neighbours) const {
    visit_view([&](const auto& view) { cylacc::locate_batch(view, mesh, points, out, counters, threads, neighbours); });
}

StructureStats BuiltStructure::stats(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds) const {
    return is_grid() ? grid_stats(grid(), mesh, bounds) : bvh_stats(bvh(), mesh, bounds);
}

BuiltStructure build_structure(StructureKind kind, std::span<const CellBounds<float>> bounds,
                               const StructureParams& params) {
    const StructureSpace space = structure_space(kind);
    switch (structure_info(kind).family) {
    case StructureFamily::kGrid: return {kind, build_two_level_grid(bounds, space, params)};
    case StructureFamily::kBvh: return {kind, build_binned_sah_bvh(bounds, space, params)};
    }
    throw std::logic_error("unknown structure family");
}

}  // namespace cylacc
