#include "runtime/probe/point_probe.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "format/common/error.h"
#include "format/common/parallel.h"
#include "format/geometry/hex_predicate.h"

namespace cylacc {

void check_finite_points(std::span<const Vec3d> world_points, const std::string& subject, unsigned threads) {
    std::atomic<std::size_t> first_bad{world_points.size()};
    constexpr std::size_t kChunk = 1 << 16;
    parallel_chunks(world_points.size(), resolve_thread_count(threads), kChunk,
                    [&](std::size_t begin, std::size_t end, unsigned) {
                        for (std::size_t i = begin; i < end; ++i) {
                            const Vec3d& w = world_points[i];
                            if (std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z)) continue;
                            std::size_t seen = first_bad.load();
                            while (i < seen && !first_bad.compare_exchange_weak(seen, i)) {}
                            return;
                        }
                    });
    if (first_bad.load() < world_points.size())
        throw InputError(subject, "point " + std::to_string(first_bad.load()) +
                                      " has a coordinate that is not a finite number");
}

PointLocations locate_points(const SceneArchive& archive, const AxisFramePoints& points, const LocateRequest& request) {
    PointLocations out;
    out.structure = choose_structure(archive, request.structure);
    out.cells = OutputArray<std::uint32_t>(points.size());
    out.uvw = OutputArray<Vec3f>(points.size());
    const std::span<const std::uint32_t> neighbours =
        request.coherent ? archive.cell_neighbours() : std::span<const std::uint32_t>{};
    const CellMeshView mesh = archive.mesh();
    const std::span<const PeriodicTurn> turns = archive.periodic_turns();
    if (!turns.empty()) out.copies = OutputArray<std::uint32_t>(points.size());
    if (const std::optional<GridView> grid = archive.grid(out.structure))
        locate_batch(*grid, mesh, points, std::span<std::uint32_t>(out.cells), out.counters, request.threads, neighbours,
                     std::span<Vec3f>(out.uvw), turns, std::span<std::uint32_t>(out.copies));
    else
        locate_batch(*archive.bvh(out.structure), mesh, points, std::span<std::uint32_t>(out.cells), out.counters,
                     request.threads, neighbours, std::span<Vec3f>(out.uvw), turns, std::span<std::uint32_t>(out.copies));
    return out;
}

void name_wheel_cells(const SceneArchive& archive, PointLocations& locations, unsigned threads) {
    if (locations.copies.size() == 0) return;
    const std::size_t cells = archive.cell_count();
    parallel_chunks(locations.cells.size(), resolve_thread_count(threads), 1 << 16,
                    [&](std::size_t begin, std::size_t end, unsigned) {
                        for (std::size_t i = begin; i < end; ++i)
                            if (locations.cells[i] != kNoCell)
                                locations.cells[i] = static_cast<std::uint32_t>(locations.copies[i] * cells + locations.cells[i]);
                    });
}

namespace {

// `values` at p in `cell` (p in the stored sector's frame).
double probe_one(const CellMeshView& mesh, std::span<const float> values, std::uint32_t cell, Vec3d p, Vec3f uvw,
                 Interpolation interpolation) {
    if (cell == kNoCell) return std::numeric_limits<double>::quiet_NaN();
    if (interpolation == Interpolation::kCellConstant) return values[cell];  // one value per cell
    const Hex& hex = mesh.hexes[cell];
    std::array<double, 8> corner_values;
    for (std::size_t k = 0; k < 8; ++k) corner_values[k] = values[hex[k]];
    if (interpolation == Interpolation::kInverseDistance)
        return interpolate_inverse_distance(stored_corners(mesh, cell), corner_values, p);
    const Vec3d at{std::clamp(double(uvw.x), 0.0, 1.0), std::clamp(double(uvw.y), 0.0, 1.0),
                   std::clamp(double(uvw.z), 0.0, 1.0)};
    return interpolate_trilinear(corner_values, at);
}

}  // namespace

std::vector<double> probe_values(const SceneArchive& archive, const AxisFramePoints& points,
                                 const PointLocations& locations, std::span<const ProbeField> fields,
                                 Interpolation interpolation, unsigned threads) {
    // Every field frame is looked up (and a cold one decoded) before any thread starts.
    // A field spec ("U:radial") is evaluated once per stored value; a cell field is averaged to the
    // vertices unless it is probed piecewise constant (format/archive/field_spec.h).
    std::vector<SampledField> sampled;
    for (const ProbeField& f : fields) {
        const FieldSpec spec = resolve_field_spec(archive, f.name, "field");
        sampled.push_back(sample_field(archive, archive.field(spec.name), spec, f.frame, interpolation));
    }
    std::vector<std::span<const float>> columns;
    for (const SampledField& s : sampled) columns.push_back(s.values());
    const CellMeshView mesh = archive.mesh();
    const std::span<const PeriodicTurn> turns = archive.periodic_turns();
    const std::vector<ExactTurn> exact = make_exact_turns(static_cast<std::uint32_t>(turns.size()));
    const bool periodic = !turns.empty() && locations.copies.size() == locations.cells.size();
    const std::size_t n = std::min(points.size(), locations.cells.size());
    std::vector<double> values(n * fields.size());
    constexpr std::size_t kChunk = 4096;
    parallel_chunks(n, resolve_thread_count(threads), kChunk, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint32_t cell = locations.cells[i];
            const std::uint32_t copy = periodic && cell != kNoCell ? locations.copies[i] : 0;
            // In copy k the point is turned back into the sector, and a world vector component
            // turned with the copy (SampledField's turn parts), as the renderers do.
            // Two-float positions (never periodic) take the point's lo part too.
            const SplitPoint split = points[i];
            const Vec3f hi = copy == 0 ? split.hi : periodic_unturn(split.hi, turns[copy]);
            const Vec3d p = mesh.two_float() ? joined(split.hi, split.lo) : Vec3d{hi.x, hi.y, hi.z};
            for (std::size_t k = 0; k < columns.size(); ++k) {
                double v = probe_one(mesh, columns[k], cell, p, locations.uvw[i], interpolation);
                if (copy != 0 && sampled[k].turns_with_copy())
                    v += (exact[copy].cos_turn - 1) *
                             probe_one(mesh, sampled[k].turn_cos_part, cell, p, locations.uvw[i], interpolation) +
                         exact[copy].sin_turn *
                             probe_one(mesh, sampled[k].turn_sin_part, cell, p, locations.uvw[i], interpolation);
                values[i * columns.size() + k] = v;
            }
        }
    });
    return values;
}

std::vector<ProbeField> default_probe_fields(const SceneArchive& archive) {
    std::vector<ProbeField> fields;
    for (const FieldNameEntry& f : archive.fields())
        if (!f.frames.empty()) fields.push_back({f.name, f.frames.front().id});
    return fields;
}

}  // namespace cylacc
