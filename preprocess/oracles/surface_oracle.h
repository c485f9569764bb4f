#pragma once
// The surface oracle: inside or outside the mesh by ray parity against its boundary surface,
// knowing nothing of cells — an answer to "does some cell contain p" that shares no code with
// the cell oracle or the structures.
//
// Rays. From p along each of a few fixed directions (five by default, none in a coordinate
// plane, irrational components so that no ray runs along the mesh's grid lines or the axis),
// Embree collects every triangle hit (an intersection filter records and rejects each hit, so
// traversal goes on). An odd count is a vote for inside. A direction whose ray hits within
// `edge_barycentric` of a triangle's edge or vertex (where two triangles may both count or
// neither) abstains; the verdict is the majority of the others, undetermined on a tie.
//
// The band. The boundary quads are bilinear, the triangles flat: for corners a, b, c, d in order
// the patch is X(s,t) = a + s(b−a) + t(d−a) + st·k with k = a − b + c − d, and either two-triangle
// split differs from it by t(1−s)·k or s(1−t)·k on its half, so the patch stays within |k|/4 of
// its triangles (and the region between them is swept by segments of that length). The
// predicates accept a little more than the cells: parameters up to τ outside [0,1]³ and a
// residual up to ε·S, i.e. points up to τ(1+2τ)²(L_u+L_v+L_w) + √3(ε+32u)·S beyond a cell (the
// float predicate's τ = 2^-14 is used, the larger, so the band also covers the structures). A
// point closer than band(f) = |k_f|/4 + reach + floor to the triangles of some boundary quad f is
// not judged: there the parity of the triangles and the predicate may disagree legitimately.
// `reach` is the largest over all cells (an accepted point outside the mesh is within its own
// cell's reach of the true boundary, which need not be that cell's face); `floor` covers float32
// rounding in Embree's ray arithmetic and is a fixed fraction of the bounding-box diagonal.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/common/counters.h"
#include "format/geometry/hex_predicate.h"
#include "format/geometry/vec3.h"
#include "preprocess/oracles/boundary_surface.h"

namespace cylacc {

std::vector<Vec3d> default_ray_directions();

struct SurfaceOracleConfig {
    std::vector<Vec3d> directions = default_ray_directions();  // normalised on construction; odd counts avoid ties
    double edge_barycentric = 1e-4;  // a hit this close (barycentric) to an edge or vertex makes its ray abstain
    double tau = HexPredicateTraits<float>::kTau;            // parametric tolerance the band covers (2^-14)
    double converge = HexPredicateTraits<float>::kConverge;  // residual tolerance the band covers (2^-19)
    double band_floor = 1e-5;        // band floor as a fraction of the bounding-box diagonal (float32 ray arithmetic)
    unsigned threads = 0;            // threads of classify_batch when the call does not say; 0 = all
};

enum class SurfaceVerdict : std::uint8_t { outside, inside, in_band, undetermined };

struct SurfaceQuery {
    SurfaceVerdict verdict = SurfaceVerdict::undetermined;
    std::uint8_t inside_votes = 0;
    std::uint8_t outside_votes = 0;
    std::uint8_t abstained = 0;  // directions that hit an edge or a vertex
};

struct SurfaceOracleCounters {
    std::uint64_t queries = 0;
    std::uint64_t inside = 0;
    std::uint64_t outside = 0;
    std::uint64_t in_band = 0;          // within the band: not judged
    std::uint64_t undetermined = 0;     // votes tied (every direction abstained, or an even split)
    std::uint64_t rays = 0;
    std::uint64_t degenerate_rays = 0;  // rays that abstained
    std::uint64_t degenerate_hits = 0;  // hits near an edge or vertex, or at t ≈ 0
    std::uint64_t split_votes = 0;      // points whose non-abstaining directions disagreed

    static constexpr auto fields() {
        using C = SurfaceOracleCounters;
        return std::tuple{&C::queries,         &C::inside,          &C::outside,
                          &C::in_band,         &C::undetermined,    &C::rays,
                          &C::degenerate_rays, &C::degenerate_hits, &C::split_votes};
    }
    SurfaceOracleCounters& operator+=(const SurfaceOracleCounters& o) { return add_counters(*this, o); }
};

// What the band is made of, for the report.
struct SurfaceBand {
    double max_deviation = 0;   // largest |k_f|/4 over the boundary quads
    double mean_deviation = 0;
    double reach = 0;           // largest predicate reach beyond a cell
    double floor = 0;           // absolute floor
    double max_band = 0;        // max over f of band(f)
};

class SurfaceOracle {
public:
    // `mesh` gives the cells' sizes for the reach; `surface` must be its boundary. Neither need
    // outlive the oracle. Throws std::runtime_error if Embree fails, std::invalid_argument for
    // a zero direction.
    SurfaceOracle(const CellMeshView& mesh, const BoundarySurface& surface, const SurfaceOracleConfig& config = {});
    ~SurfaceOracle();
    SurfaceOracle(SurfaceOracle&&) noexcept;
    SurfaceOracle& operator=(SurfaceOracle&&) noexcept;

    // Thread-safe.
    SurfaceQuery classify(Vec3f p, SurfaceOracleCounters* counters = nullptr) const;
    SurfaceOracleCounters classify_batch(std::span<const Vec3f> points, std::span<SurfaceQuery> out,
                                         unsigned threads = 0) const;
    // Distance from p to the nearest boundary triangle (no band), exact in double. For tests.
    double distance_to_surface(Vec3f p) const;

    const SurfaceBand& band() const;
    // band(f) of boundary quad f.
    double face_band(std::size_t quad) const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace cylacc
