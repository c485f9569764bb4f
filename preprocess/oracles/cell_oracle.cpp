#include "preprocess/oracles/cell_oracle.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "format/common/error.h"
#include "format/geometry/hex_predicate.h"
#include "preprocess/oracles/embree_device.h"
#include "preprocess/oracles/oracle_threads.h"

namespace cylacc {

namespace {

using Predicate = HexPredicateTraits<double>;

std::array<Vec3d, 8> corners_of(const CellMeshView& mesh, std::uint32_t cell) {
    return stored_corners(mesh, cell);
}

// A box holding every point the double predicate accepts for this cell. Two arguments, either
// of which suffices: the predicate rejects anything outside the corners' box grown by
// kRejectMargin·S; and an accepted point lies within τ(1+2τ)²(L_u+L_v+L_w) + √3·ε·S of the
// cell (the clamp to [0,1]³ moves each parameter by ≤ τ, |∂X/∂u| ≤ (1+2τ)²·L_u, and the
// residual is ≤ ε·S per coordinate), hence of the corners' box. The larger one is taken, grown
// by 2^-20 of itself and 2^-40 of the coordinates' magnitude for the rounding of lo − pad and
// hi + pad, and rounded outward to float with one more float step to spare.
RTCBounds accepted_box(const std::array<Vec3d, 8>& c) {
    Vec3d lo = c[0], hi = c[0];
    for (const Vec3d& p : c)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    const double size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    double edge_sum = 0;
    for (int dir = 0; dir < 3; ++dir) {
        double longest = 0;
        for (const auto& e : kHexEdges) {
            const auto& a = kHexCornerUvw[static_cast<std::size_t>(e[0])];
            const auto& b = kHexCornerUvw[static_cast<std::size_t>(e[1])];
            if (a[static_cast<std::size_t>(dir)] == b[static_cast<std::size_t>(dir)]) continue;
            longest = std::max(longest, length(c[static_cast<std::size_t>(e[1])] - c[static_cast<std::size_t>(e[0])]));
        }
        edge_sum += longest;
    }
    const double tau = Predicate::kTau;
    const double reach = tau * (1 + 2 * tau) * (1 + 2 * tau) * edge_sum + std::sqrt(3.0) * Predicate::kConverge * size;
    const double grow = std::max(Predicate::kRejectMargin * size, reach) * (1 + 0x1p-20);
    const double magnitude = std::max({std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x),
                                       std::fabs(hi.y), std::fabs(hi.z)});
    const double pad = grow + magnitude * 0x1p-40;
    const auto down = [](double x) {
        float f = static_cast<float>(x);
        if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
        return std::nextafter(f, -std::numeric_limits<float>::infinity());
    };
    const auto up = [](double x) {
        float f = static_cast<float>(x);
        if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
        return std::nextafter(f, std::numeric_limits<float>::infinity());
    };
    RTCBounds b;
    b.lower_x = down(lo.x - pad);
    b.lower_y = down(lo.y - pad);
    b.lower_z = down(lo.z - pad);
    b.upper_x = up(hi.x + pad);
    b.upper_y = up(hi.y + pad);
    b.upper_z = up(hi.z + pad);
    b.align0 = b.align1 = 0;
    return b;
}

// Per query: the point in double, and where the answers go.
struct QueryState {
    const CellMeshView* mesh;
    Vec3d p;
    bool first_only;
    std::uint32_t best;                  // first_only: lowest containing cell so far
    std::vector<std::uint32_t>* cells;   // !first_only: every containing cell
    CellOracleCounters* counters;
};

bool test_cell(RTCPointQueryFunctionArguments* args) {
    QueryState& q = *static_cast<QueryState*>(args->userPtr);
    const std::uint32_t cell = args->primID;
    // Only the lowest index matters: a higher one need not be tested.
    if (q.first_only && cell >= q.best) return false;
    ++q.counters->cells_tested;
    const HexLocation<double> loc = locate_in_hex(corners_of(*q.mesh, cell), q.p);
    if (!loc.converged) ++q.counters->not_converged;
    if (loc.inside) {
        if (q.first_only) q.best = cell;
        else q.cells->push_back(cell);
    }
    return false;  // the radius stays 0
}

void cell_bounds(const RTCBoundsFunctionArguments* args) {
    const auto& mesh = *static_cast<const CellMeshView*>(args->geometryUserPtr);
    *args->bounds_o = accepted_box(corners_of(mesh, args->primID));
}

}  // namespace

struct CellOracle::Impl {
    CellMeshView mesh;
    CellOracleConfig config;
    EmbreeDevice device;
    RTCScene scene = nullptr;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
    }

    void run(Vec3d p, QueryState& state) const {
        RTCPointQuery query;
        query.x = static_cast<float>(p.x);
        query.y = static_cast<float>(p.y);
        query.z = static_cast<float>(p.z);
        query.time = 0;
        // Radius 0: every box holding the point, and only those. The point rounded to float
        // stays in a float box that holds it in double (rounding is monotone).
        query.radius = 0;
        RTCPointQueryContext context;
        rtcInitPointQueryContext(&context);
        rtcPointQuery(scene, &query, &context, test_cell, &state);
    }
};

CellOracle::CellOracle(const CellMeshView& mesh, const CellOracleConfig& config) : impl_(std::make_unique<Impl>()) {
    const std::size_t nv = mesh.positions.size();
    if (mesh.hexes.size() >= kOracleNoCell) throw InputError("cell mesh", "too many cells for 32-bit indices");
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        for (std::uint32_t v : mesh.hexes[c])
            if (v >= nv)
                throw InputError("cell mesh", "cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                                                  " of " + std::to_string(nv));
    for (std::size_t v = 0; v < nv; ++v) {
        const Vec3f p = mesh.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InputError("cell mesh", "vertex " + std::to_string(v) + " is not finite");
    }
    impl_->mesh = mesh;
    impl_->config = config;
    RTCDevice device = impl_->device.get();
    impl_->scene = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(mesh.hexes.size()));
    rtcSetGeometryUserData(geometry, &impl_->mesh);
    rtcSetGeometryBoundsFunction(geometry, cell_bounds, &impl_->mesh);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(impl_->scene);
    impl_->device.check("building the cell oracle's scene");
}

CellOracle::~CellOracle() = default;
CellOracle::CellOracle(CellOracle&&) noexcept = default;
CellOracle& CellOracle::operator=(CellOracle&&) noexcept = default;

const CellMeshView& CellOracle::mesh() const { return impl_->mesh; }

std::vector<std::uint32_t> CellOracle::containing(Vec3d p, CellOracleCounters* counters) const {
    CellOracleCounters local;
    std::vector<std::uint32_t> cells;
    QueryState state{&impl_->mesh, p, false, kOracleNoCell, &cells, &local};
    impl_->run(p, state);
    std::sort(cells.begin(), cells.end());
    ++local.queries;
    if (!cells.empty()) ++local.found;
    if (cells.size() > 1) ++local.shared;
    if (counters) *counters += local;
    return cells;
}

std::optional<std::uint32_t> CellOracle::first(Vec3d p, CellOracleCounters* counters) const {
    CellOracleCounters local;
    QueryState state{&impl_->mesh, p, true, kOracleNoCell, nullptr, &local};
    impl_->run(p, state);
    ++local.queries;
    if (state.best != kOracleNoCell) ++local.found;
    if (counters) *counters += local;
    if (state.best == kOracleNoCell) return std::nullopt;
    return state.best;
}

CellOracleCounters CellOracle::query_batch(std::span<const Vec3f> points, std::span<std::uint32_t> first_out,
                                           unsigned threads) const {
    if (first_out.size() < points.size()) throw std::invalid_argument("query_batch: output shorter than input");
    const unsigned workers = oracle_thread_count(threads != 0 ? threads : impl_->config.threads, points.size());
    std::vector<CellOracleCounters> partial(workers);
    oracle_parallel(points.size(), workers, [&](std::size_t b, std::size_t e, unsigned w) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3f p = points[i];
            const std::optional<std::uint32_t> cell = first({p.x, p.y, p.z}, &partial[w]);
            first_out[i] = cell ? *cell : kOracleNoCell;
        }
    });
    CellOracleCounters total;
    for (const CellOracleCounters& c : partial) total += c;
    return total;
}

CellOracleCounters CellOracle::query_batch_all(std::span<const Vec3f> points, std::vector<std::uint32_t>& offsets,
                                               std::vector<std::uint32_t>& cells, unsigned threads) const {
    const unsigned workers = oracle_thread_count(threads != 0 ? threads : impl_->config.threads, points.size());
    std::vector<CellOracleCounters> partial(workers);
    std::vector<std::vector<std::uint32_t>> per_point(points.size());
    oracle_parallel(points.size(), workers, [&](std::size_t b, std::size_t e, unsigned w) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3f p = points[i];
            per_point[i] = containing({p.x, p.y, p.z}, &partial[w]);
        }
    });
    offsets.assign(1, 0);
    cells.clear();
    for (const auto& list : per_point) {
        cells.insert(cells.end(), list.begin(), list.end());
        offsets.push_back(static_cast<std::uint32_t>(cells.size()));
    }
    CellOracleCounters total;
    for (const CellOracleCounters& c : partial) total += c;
    return total;
}

}  // namespace cylacc
