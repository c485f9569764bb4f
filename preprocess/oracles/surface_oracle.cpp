#include "preprocess/oracles/surface_oracle.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "format/geometry/error_model.h"
#include "format/geometry/hex.h"
#include "preprocess/oracles/embree_device.h"
#include "preprocess/oracles/oracle_threads.h"

namespace cylacc {

std::vector<Vec3d> default_ray_directions() {
    // Components are square roots of distinct primes (and their quotients): no direction is
    // parallel to a coordinate plane, to another, or to the axis.
    return {
        {1.0, std::sqrt(2.0), std::sqrt(3.0)},
        {-std::sqrt(5.0), 1.0, std::sqrt(7.0) / 2},
        {std::sqrt(11.0) / 3, -std::sqrt(3.0), 1.0 / std::sqrt(2.0)},
        {-1.0 / std::sqrt(3.0), -std::sqrt(2.0 / 5.0), -1.0},
        {std::sqrt(13.0) / 5, std::sqrt(5.0) / 7, -std::sqrt(2.0)},
    };
}

namespace {

Vec3d to_double(Vec3f p) { return {p.x, p.y, p.z}; }

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, §5.1.5).
Vec3d closest_on_triangle(Vec3d p, Vec3d a, Vec3d b, Vec3d c) {
    const Vec3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3d bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const Vec3d cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = 1.0 / (va + vb + vc);
    return a + (vb * denom) * ab + (vc * denom) * ac;
}

struct Hit {
    unsigned prim;
    float t, u, v;
};

// Embree passes the context to the filter; the hits travel behind it (the context extension
// Embree's own tutorials use: RTCIntersectContext first, so the pointer converts back).
struct RayContext {
    RTCIntersectContext context;
    std::vector<Hit>* hits;
};

void collect_hit(const RTCFilterFunctionNArguments* args) {
    auto* ray_context = reinterpret_cast<RayContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        ray_context->hits->push_back({RTCHitN_primID(args->hit, args->N, i), RTCRayN_tfar(args->ray, args->N, i),
                                      RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)});
        args->valid[i] = 0;  // reject, so the traversal goes on to the next hit
    }
}

}  // namespace

struct SurfaceOracle::Impl {
    SurfaceOracleConfig config;
    EmbreeDevice device;
    RTCScene scene = nullptr;
    std::vector<Vec3f> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<std::uint32_t> triangle_quad;
    std::vector<double> quad_band;
    std::vector<Vec3f> directions;
    SurfaceBand band;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
    }

    double triangle_distance(std::size_t t, Vec3d p) const {
        const auto& tri = triangles[t];
        const Vec3d a = to_double(positions[tri[0]]), b = to_double(positions[tri[1]]), c = to_double(positions[tri[2]]);
        return length(p - closest_on_triangle(p, a, b, c));
    }

    struct BandQuery {
        const Impl* self;
        Vec3d p;
        bool in_band = false;
    };

    static bool band_callback(RTCPointQueryFunctionArguments* args) {
        auto& q = *static_cast<BandQuery*>(args->userPtr);
        const double d = q.self->triangle_distance(args->primID, q.p);
        if (d <= q.self->quad_band[q.self->triangle_quad[args->primID]]) {
            q.in_band = true;
            args->query->radius = 0;  // decided: the rest need not be looked at
            return true;
        }
        return false;
    }

    bool within_band(Vec3f p) const {
        BandQuery q{this, to_double(p)};
        RTCPointQuery query;
        query.x = p.x;
        query.y = p.y;
        query.z = p.z;
        query.time = 0;
        // Rounded up so that a box at exactly the largest band is visited.
        query.radius = static_cast<float>(band.max_band) * (1 + 0x1p-20f);
        RTCPointQueryContext context;
        rtcInitPointQueryContext(&context);
        rtcPointQuery(scene, &query, &context, band_callback, &q);
        return q.in_band;
    }

    SurfaceQuery classify(Vec3f p, SurfaceOracleCounters& counters) const {
        ++counters.queries;
        SurfaceQuery out;
        if (within_band(p)) {
            out.verdict = SurfaceVerdict::in_band;
            ++counters.in_band;
            return out;
        }
        std::vector<Hit> hits;
        const double t_floor = band.floor;
        for (const Vec3f& d : directions) {
            hits.clear();
            RayContext ctx;
            rtcInitIntersectContext(&ctx.context);
            ctx.hits = &hits;
            RTCRayHit rh;
            rh.ray.org_x = p.x;
            rh.ray.org_y = p.y;
            rh.ray.org_z = p.z;
            rh.ray.dir_x = d.x;
            rh.ray.dir_y = d.y;
            rh.ray.dir_z = d.z;
            rh.ray.tnear = 0;
            rh.ray.tfar = std::numeric_limits<float>::infinity();
            rh.ray.time = 0;
            rh.ray.mask = 0xffffffffu;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx.context, &rh);
            ++counters.rays;
            // A BVH with references split across leaves may report a triangle twice.
            std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.prim < b.prim; });
            hits.erase(std::unique(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.prim == b.prim; }),
                       hits.end());
            bool degenerate = false;
            for (const Hit& h : hits) {
                const double w = 1.0 - double(h.u) - double(h.v);
                const double m = std::min({double(h.u), double(h.v), w});
                if (m < config.edge_barycentric || double(h.t) <= t_floor) {
                    ++counters.degenerate_hits;
                    degenerate = true;
                }
            }
            if (degenerate) {
                ++counters.degenerate_rays;
                ++out.abstained;
            } else if (hits.size() % 2 == 1) {
                ++out.inside_votes;
            } else {
                ++out.outside_votes;
            }
        }
        if (out.inside_votes > 0 && out.outside_votes > 0) ++counters.split_votes;
        if (out.inside_votes > out.outside_votes) {
            out.verdict = SurfaceVerdict::inside;
            ++counters.inside;
        } else if (out.outside_votes > out.inside_votes) {
            out.verdict = SurfaceVerdict::outside;
            ++counters.outside;
        } else {
            out.verdict = SurfaceVerdict::undetermined;
            ++counters.undetermined;
        }
        return out;
    }
};

namespace {

// How far beyond a cell the predicates accept (see the header): τ(1+2τ)²(L_u+L_v+L_w) + √3(ε+32u)·S.
// For a cell located in double the structures' predicate is the two-float one (error_model.h,
// step 7) and the boundary triangles hold the positions' hi parts, up to a float spacing off.
double cell_reach(const CellMeshView& mesh, std::size_t cell, double tau, double converge) {
    const std::array<Vec3d, 8> c = stored_corners(mesh, cell);
    if (mesh.cell_in_double(cell)) {
        const CellErrorScale scale = cell_error_scale(c, true);
        return accepted_distance(scale) + scale.point_spacing;
    }
    Vec3d lo = c[0], hi = c[0];
    for (const Vec3d& p : c)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    const double size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    double edge_sum = 0;
    for (std::size_t dir = 0; dir < 3; ++dir) {
        double longest = 0;
        for (const auto& e : kHexEdges) {
            if (kHexCornerUvw[static_cast<std::size_t>(e[0])][dir] == kHexCornerUvw[static_cast<std::size_t>(e[1])][dir])
                continue;
            longest = std::max(longest, length(c[static_cast<std::size_t>(e[1])] - c[static_cast<std::size_t>(e[0])]));
        }
        edge_sum += longest;
    }
    return tau * (1 + 2 * tau) * (1 + 2 * tau) * edge_sum + std::sqrt(3.0) * (converge + 32 * 0x1p-24) * size;
}

}  // namespace

SurfaceOracle::SurfaceOracle(const CellMeshView& mesh, const BoundarySurface& surface, const SurfaceOracleConfig& config)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.config = config;
    for (const Vec3d& d : config.directions) {
        const double len = length(d);
        if (!(len > 0) || !std::isfinite(len)) throw std::invalid_argument("surface oracle: a ray direction is zero");
        m.directions.push_back({static_cast<float>(d.x / len), static_cast<float>(d.y / len), static_cast<float>(d.z / len)});
    }
    m.positions = surface.positions;
    m.triangles = surface.triangles(&m.triangle_quad);

    // The band (see the header).
    Vec3d lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity()};
    Vec3d hi = -1.0 * lo;
    for (const Vec3f& pf : mesh.positions)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(pf[k]));
            hi[k] = std::max(hi[k], double(pf[k]));
        }
    const double diagonal = mesh.positions.empty() ? 0.0 : length(hi - lo);
    m.band.floor = config.band_floor * diagonal;
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c)
        m.band.reach = std::max(m.band.reach, cell_reach(mesh, c, config.tau, config.converge));
    m.quad_band.resize(surface.quads.size());
    double deviation_sum = 0;
    for (std::size_t q = 0; q < surface.quads.size(); ++q) {
        const auto& k = surface.quads[q].corners;
        const Vec3d twist = to_double(m.positions[k[0]]) - to_double(m.positions[k[1]]) + to_double(m.positions[k[2]]) -
                            to_double(m.positions[k[3]]);
        const double dev = 0.25 * length(twist);
        deviation_sum += dev;
        m.band.max_deviation = std::max(m.band.max_deviation, dev);
        m.quad_band[q] = (dev + m.band.reach + m.band.floor) * (1 + 0x1p-30);
        m.band.max_band = std::max(m.band.max_band, m.quad_band[q]);
    }
    m.band.mean_deviation = surface.quads.empty() ? 0.0 : deviation_sum / double(surface.quads.size());

    RTCDevice device = m.device.get();
    m.scene = rtcNewScene(device);
    rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), m.positions.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), m.triangles.size()));
    m.device.check("allocating the surface oracle's buffers");
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        vertices[3 * i] = m.positions[i].x;
        vertices[3 * i + 1] = m.positions[i].y;
        vertices[3 * i + 2] = m.positions[i].z;
    }
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        for (std::size_t k = 0; k < 3; ++k) indices[3 * t + k] = m.triangles[t][k];
    rtcSetGeometryIntersectFilterFunction(geometry, collect_hit);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(m.scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(m.scene);
    m.device.check("building the surface oracle's scene");
}

SurfaceOracle::~SurfaceOracle() = default;
SurfaceOracle::SurfaceOracle(SurfaceOracle&&) noexcept = default;
SurfaceOracle& SurfaceOracle::operator=(SurfaceOracle&&) noexcept = default;

const SurfaceBand& SurfaceOracle::band() const { return impl_->band; }
double SurfaceOracle::face_band(std::size_t quad) const { return impl_->quad_band.at(quad); }

SurfaceQuery SurfaceOracle::classify(Vec3f p, SurfaceOracleCounters* counters) const {
    SurfaceOracleCounters local;
    const SurfaceQuery q = impl_->classify(p, local);
    if (counters) *counters += local;
    return q;
}

SurfaceOracleCounters SurfaceOracle::classify_batch(std::span<const Vec3f> points, std::span<SurfaceQuery> out,
                                                    unsigned threads) const {
    if (out.size() < points.size()) throw std::invalid_argument("classify_batch: output shorter than input");
    const unsigned workers = oracle_thread_count(threads != 0 ? threads : impl_->config.threads, points.size());
    std::vector<SurfaceOracleCounters> partial(workers);
    oracle_parallel(points.size(), workers, [&](std::size_t b, std::size_t e, unsigned w) {
        for (std::size_t i = b; i < e; ++i) out[i] = impl_->classify(points[i], partial[w]);
    });
    SurfaceOracleCounters total;
    for (const SurfaceOracleCounters& c : partial) total += c;
    return total;
}

double SurfaceOracle::distance_to_surface(Vec3f p) const {
    double best = std::numeric_limits<double>::infinity();
    const Vec3d pd = to_double(p);
    for (std::size_t t = 0; t < impl_->triangles.size(); ++t) best = std::min(best, impl_->triangle_distance(t, pd));
    return best;
}

}  // namespace cylacc
