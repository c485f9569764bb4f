#pragma once
// Agreement runs: the same points through every locator and both oracles, with every
// disagreement listed and counted, and each locator timed on those points.
//
// Points (draw_agreement_points) come in kinds that aim where point location goes wrong:
// uniform in the (slightly grown) bounding box; along the rays of a default view (camera
// outside the part looking at its centre, azimuth 30°, elevation 20°), the samples a renderer
// takes; near the axis (r → 0, some exactly on it); near the seam θ ≈ 0 (y → 0⁺ and 0⁻ with
// x > 0, some exactly y = 0); near the boundary (off a boundary quad along its normal, both
// sides, at distances spread over six decades of the quad's size); and near interior cell faces
// (on a face, off it by ~1e-9 to 1e-3 of its size, or on a corner).
//
// A locator agrees with the cell oracle on a point when
//   - both say none, or its cell is the oracle's first (same_cell), or among the oracle's
//     containing cells (other_containing: a point on a shared face), or
//   - its cell does not hold p by the double predicate but p lies within the error model's
//     stated distance of it (face_tie): accepted_distance of format/geometry/error_model.h, in
//     metres, τ(1+2τ)²(L_u+L_v+L_w) + √3(ε+32u)S with the float predicate's τ and ε, is as far
//     outside a cell as the float predicate the structures run may accept a point. The distance
//     is measured in double, without the float predicate (distance_outside), and the largest
//     excused one is reported, in metres and as a share of its allowance.
// A miss is never excused: the float predicate's tolerance exceeds the double one's and its own
// error, so a point the double predicate puts in a cell is one the float predicate accepts there,
// and a structure whose stored bounds hold every such point finds it. (On a periodic archive's
// wheel, whose cells are rounded copies, by that rounding alone: see wheel_miss_distance.) Anything else is a
// mismatch: missed (none, the oracle has a cell), wrong_cell (a cell that does not contain p),
// spurious (a cell where the oracle has none). And against the surface
// oracle, on points it judges (outside the band, votes decided): found ⟺ inside.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/geometry/hex_predicate.h"
#include "format/geometry/locate.h"
#include "format/geometry/vec3.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/cell_oracle.h"
#include "preprocess/oracles/surface_oracle.h"

namespace cylacc {

enum class SampleKind : std::uint8_t { uniform, view_ray, near_axis, near_seam, near_boundary, near_face };
inline constexpr std::size_t kSampleKindCount = 6;
const char* sample_kind_name(SampleKind kind);

enum class Outcome : std::uint8_t { both_none, same_cell, other_containing, face_tie, missed, wrong_cell, spurious };
inline constexpr std::size_t kOutcomeCount = 7;
const char* outcome_name(Outcome outcome);
inline bool is_mismatch(Outcome o) { return o == Outcome::missed || o == Outcome::wrong_cell || o == Outcome::spurious; }

struct AgreementConfig {
    std::size_t points = 20000;
    std::uint64_t seed = 0x5eed;
    // Shares of the points per SampleKind, in enum order (normalised).
    std::array<double, kSampleKindCount> shares = {0.25, 0.2, 0.1, 0.1, 0.2, 0.15};
    double view_azimuth_deg = 30;      // camera direction, from the +x axis of the axis frame
    double view_elevation_deg = 20;    // above the plane normal to the axis
    double axis_width = 0.02;          // near-axis points: r ≤ axis_width · r_max (r_max over the vertices)
    double seam_width = 0.01;          // near-seam points: |y| ≤ seam_width · r_max, x > 0
    double boundary_min_offset = 1e-7; // near-boundary offsets: log-uniform in [min, max] × the quad's size
    double boundary_max_offset = 1e-1;
    std::size_t max_listed = 50;       // mismatches listed per locator (all are counted)
    unsigned oracle_threads = 0;       // threads of the oracles' batch queries; 0 = all
    // A periodic archive's wheel (preprocess/periodic/periodic_wheel.h): its cells are the sector's
    // turned in double and rounded to float once, so the cell oracle may hold a point the exactly
    // turned cell does not, by up to that rounding. A miss is excused as a face tie when, for one
    // of the oracle's cells, wheel_miss_distance (p turned back exactly into the sector, its
    // distance outside that cell there, metres) is at most wheel_rounding.
    std::function<double(Vec3f p, std::uint32_t oracle_cell)> wheel_miss_distance;
    double wheel_rounding = 0;
};

struct SamplePoint {
    Vec3f p;
    SampleKind kind = SampleKind::uniform;
};

// Deterministic for a given mesh, surface and config. Throws InputError("cell mesh", ...) for a
// mesh without cells.
std::vector<SamplePoint> draw_agreement_points(const CellMeshView& mesh, const BoundarySurface& surface,
                                               const AgreementConfig& config = {});

// A structure's CPU locate, in the axis frame: the cell it answers, or none. Called from one
// thread, in point order.
using Locate = std::function<std::optional<std::uint32_t>(Vec3f p_local)>;
struct NamedLocator {
    std::string name;
    Locate locate;
};

// A stored structure (GridView or BvhView) as a locator: format/geometry/locate.h's first containing
// cell, or none.
template <class View>
Locate structure_locator(View view, CellMeshView mesh) {
    return [view, mesh](Vec3f p) -> std::optional<std::uint32_t> {
        LocateCounters counters;
        const std::uint32_t c = locate(view, mesh, p, counters);
        if (c == kNoCell) return std::nullopt;
        return c;
    };
}

// The same structure behind coherent location (format/geometry/locate.h's locate_hinted): each
// point walks from the cell the previous point was answered with, across `neighbours` (a
// cell_neighbours section that must outlive the locator), before the structure is asked.
template <class View>
Locate coherent_locator(View view, CellMeshView mesh, std::span<const std::uint32_t> neighbours) {
    auto hint = std::make_shared<std::uint32_t>(kNoCell);
    return [view, mesh, neighbours, hint](Vec3f p) -> std::optional<std::uint32_t> {
        LocateCounters counters;
        const std::uint32_t c = locate_hinted(view, mesh, neighbours, p, *hint, counters);
        *hint = c;
        if (c == kNoCell) return std::nullopt;
        return c;
    };
}

// A periodic archive's structure as a locator of its whole wheel (preprocess/periodic/periodic_wheel.h):
// locate_periodic in the stored sector (`turns` its periodic_turns section), the answer (cell c,
// copy k) named as wheel cell k·M + c for M sector cells; with `neighbours`, coherently, the hint
// carrying its copy. The spans must outlive the locator.
template <class View>
Locate periodic_locator(View view, CellMeshView sector, std::span<const PeriodicTurn> turns,
                        std::span<const std::uint32_t> neighbours = {}) {
    auto hint = std::make_shared<PeriodicCell>();
    return [view, sector, turns, neighbours, hint](Vec3f p) -> std::optional<std::uint32_t> {
        LocateCounters counters;
        const PeriodicCell found = locate_periodic(view, sector, turns, neighbours, p, *hint, counters);
        *hint = found;
        if (found.cell == kNoCell) return std::nullopt;
        return static_cast<std::uint32_t>(found.copy * sector.hexes.size() + found.cell);
    };
}

struct Mismatch {
    std::size_t index = 0;  // into the points
    SampleKind kind = SampleKind::uniform;
    Vec3f p;
    std::optional<std::uint32_t> located;    // the locator's answer
    std::vector<std::uint32_t> oracle_cells; // the cell oracle's containing cells
    Outcome outcome = Outcome::both_none;    // a mismatch outcome, or the cell outcome of a surface mismatch
    bool surface = false;                    // the surface oracle disagrees (else the cell oracle does)
    SurfaceVerdict surface_verdict = SurfaceVerdict::undetermined;
};

struct LocatorReport {
    std::string name;
    std::array<std::array<std::uint64_t, kOutcomeCount>, kSampleKindCount> outcomes{};  // [kind][outcome]
    std::array<std::uint64_t, kSampleKindCount> surface_judged{};
    std::array<std::uint64_t, kSampleKindCount> surface_mismatches{};
    std::vector<Mismatch> listed;  // the first max_listed mismatches of either sort
    double max_excused_distance = 0;  // metres: the farthest a face_tie lay outside its cell
    double max_excused_share = 0;     // the largest face_tie distance over its allowance (≤ 1)
    std::uint64_t wheel_ties = 0;     // of the face ties: misses excused by wheel_miss_distance
    double max_wheel_tie_distance = 0;  // metres
    double seconds = 0;            // wall time of the locate calls alone, one thread
    double queries_per_second = 0;

    std::uint64_t count(Outcome o) const;
    std::uint64_t cell_mismatches() const;
    std::uint64_t surface_mismatch_total() const;
    std::uint64_t mismatches() const { return cell_mismatches() + surface_mismatch_total(); }
};

struct AgreementReport {
    std::size_t points = 0;
    std::array<std::size_t, kSampleKindCount> points_per_kind{};
    unsigned oracle_threads = 1;
    CellOracleCounters cell_oracle;
    double cell_oracle_seconds = 0;          // query_batch on oracle_threads threads
    double cell_oracle_qps = 0;
    double cell_oracle_seconds_single = 0;   // query_batch on one thread, comparable with the locators
    double cell_oracle_qps_single = 0;
    SurfaceOracleCounters surface_oracle;
    double surface_oracle_seconds = 0;
    SurfaceBand band;
    // Oracle against oracle on judged points: surface inside ⟺ some cell contains p.
    std::uint64_t oracle_disagreements = 0;
    std::vector<Mismatch> oracle_listed;
    std::vector<LocatorReport> locators;
};

// How far (metres) q lies outside `cell` at most, in double (the face-tie measure above).
double distance_outside(const CellMeshView& mesh, std::uint32_t cell, Vec3d q);

AgreementReport run_agreement(const CellOracle& cells, const SurfaceOracle& surface, std::span<const SamplePoint> points,
                              std::span<const NamedLocator> locators, const AgreementConfig& config = {});

// Human-readable summary: counts per kind and outcome, timings, the listed mismatches.
std::string format_agreement_report(const AgreementReport& report);

}  // namespace cylacc
