#include "preprocess/oracles/agreement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <thread>

#include "format/common/error.h"
#include "format/geometry/error_model.h"
#include "format/geometry/hex.h"
#include "format/geometry/hex_predicate.h"

namespace cylacc {

const char* sample_kind_name(SampleKind kind) {
    switch (kind) {
        case SampleKind::uniform: return "uniform";
        case SampleKind::view_ray: return "view-ray";
        case SampleKind::near_axis: return "near-axis";
        case SampleKind::near_seam: return "near-seam";
        case SampleKind::near_boundary: return "near-boundary";
        case SampleKind::near_face: return "near-face";
    }
    return "?";
}

const char* outcome_name(Outcome outcome) {
    switch (outcome) {
        case Outcome::both_none: return "both-none";
        case Outcome::same_cell: return "same-cell";
        case Outcome::other_containing: return "other-containing";
        case Outcome::face_tie: return "face-tie";
        case Outcome::missed: return "missed";
        case Outcome::wrong_cell: return "wrong-cell";
        case Outcome::spurious: return "spurious";
    }
    return "?";
}

std::uint64_t LocatorReport::count(Outcome o) const {
    std::uint64_t n = 0;
    for (const auto& per_kind : outcomes) n += per_kind[static_cast<std::size_t>(o)];
    return n;
}
std::uint64_t LocatorReport::cell_mismatches() const {
    return count(Outcome::missed) + count(Outcome::wrong_cell) + count(Outcome::spurious);
}
std::uint64_t LocatorReport::surface_mismatch_total() const {
    std::uint64_t n = 0;
    for (std::uint64_t m : surface_mismatches) n += m;
    return n;
}

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): fixed across standard libraries, unlike std's distributions.
struct Random {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1p-53; }  // [0, 1)
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    std::size_t index(std::size_t n) { return static_cast<std::size_t>(uniform() * double(n)) % n; }
    double sign() { return (next() & 1) ? 1.0 : -1.0; }
};

Vec3d to_double(Vec3f p) { return {p.x, p.y, p.z}; }
Vec3f to_float(Vec3d p) { return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}; }

Vec3d bilinear(const std::array<Vec3d, 4>& c, double s, double t) {
    return (1 - s) * (1 - t) * c[0] + s * (1 - t) * c[1] + s * t * c[2] + (1 - s) * t * c[3];
}

// Normal of the bilinear patch at (s,t), right-handed in corner order (outward for a boundary
// quad), and the patch's size there.
Vec3d patch_normal(const std::array<Vec3d, 4>& c, double s, double t, double& size) {
    const Vec3d ds = (1 - t) * (c[1] - c[0]) + t * (c[2] - c[3]);
    const Vec3d dt = (1 - s) * (c[3] - c[0]) + s * (c[2] - c[1]);
    const Vec3d n = cross(ds, dt);
    const double len = length(n);
    size = std::max(length(ds), length(dt));
    if (!(len > 0)) return {0, 0, 0};
    return (1.0 / len) * n;
}

struct Extent {
    Vec3d lo, hi;
    double r_max = 0;
};

Extent extent_of(const CellMeshView& mesh) {
    Extent e;
    e.lo = e.hi = stored_position(mesh, mesh.hexes[0][0]);
    for (const Hex& h : mesh.hexes)
        for (std::uint32_t v : h) {
            const Vec3d p = stored_position(mesh, v);
            for (int k = 0; k < 3; ++k) {
                e.lo[k] = std::min(e.lo[k], p[k]);
                e.hi[k] = std::max(e.hi[k], p[k]);
            }
            e.r_max = std::max(e.r_max, std::hypot(p.x, p.y));
        }
    return e;
}

std::array<Vec3d, 8> corners_of(const CellMeshView& mesh, std::uint32_t cell) { return stored_corners(mesh, cell); }

}  // namespace

std::vector<SamplePoint> draw_agreement_points(const CellMeshView& mesh, const BoundarySurface& surface,
                                               const AgreementConfig& config) {
    if (mesh.hexes.empty()) throw InputError("cell mesh", "no cells to draw agreement points for");
    Random rng{config.seed};
    const Extent ext = extent_of(mesh);
    const Vec3d size = ext.hi - ext.lo;
    const Vec3d grow = 0.05 * size;
    const Vec3d lo = ext.lo - grow, hi = ext.hi + grow;
    const Vec3d centre = 0.5 * (ext.lo + ext.hi);
    const double radius = 0.5 * length(size);

    // Camera basis: `back` from the centre toward the camera, `right` horizontal, `up` the rest.
    const double az = config.view_azimuth_deg * std::numbers::pi / 180, el = config.view_elevation_deg * std::numbers::pi / 180;
    const Vec3d back{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    Vec3d right = cross(Vec3d{0, 0, 1}, back);
    right = (1.0 / length(right)) * right;
    const Vec3d up = cross(back, right);
    const Vec3d camera = centre + (3 * radius) * back;

    double share_sum = 0;
    for (double s : config.shares) share_sum += std::max(0.0, s);
    std::vector<SamplePoint> out;
    out.reserve(config.points);
    std::size_t assigned = 0;
    for (std::size_t k = 0; k < kSampleKindCount; ++k) {
        const std::size_t count = k + 1 == kSampleKindCount
                                  ? config.points - assigned
                                  : static_cast<std::size_t>(double(config.points) * std::max(0.0, config.shares[k]) / share_sum);
        assigned += count;
        const auto kind = static_cast<SampleKind>(k);
        for (std::size_t i = 0; i < count; ++i) {
            Vec3d p{};
            switch (kind) {
                case SampleKind::uniform:
                    p = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
                    break;
                case SampleKind::view_ray: {
                    // A pixel of the view, the ray clipped to the grown box, a point along it.
                    for (int attempt = 0; attempt < 64; ++attempt) {
                        const Vec3d target = centre + (radius * rng.uniform(-1, 1)) * right + (radius * rng.uniform(-1, 1)) * up;
                        const Vec3d dir = target - camera;
                        double t0 = 0, t1 = std::numeric_limits<double>::infinity();
                        for (int a = 0; a < 3; ++a) {
                            const double ta = (lo[a] - camera[a]) / dir[a], tb = (hi[a] - camera[a]) / dir[a];
                            t0 = std::max(t0, std::min(ta, tb));
                            t1 = std::min(t1, std::max(ta, tb));
                        }
                        p = camera + rng.uniform(t0, t1) * dir;
                        if (t0 < t1) break;
                        p = centre;
                    }
                    break;
                }
                case SampleKind::near_axis: {
                    const double u = rng.uniform();
                    const double r = u < 0.05 ? 0.0 : config.axis_width * ext.r_max * u * u;
                    const double theta = rng.uniform(0, 2 * std::numbers::pi);
                    p = {r * std::cos(theta), r * std::sin(theta), rng.uniform(lo.z, hi.z)};
                    if (r == 0) p.x = p.y = 0;
                    break;
                }
                case SampleKind::near_seam: {
                    const double u = rng.uniform();
                    double y = rng.sign() * config.seam_width * ext.r_max * u * u * u;
                    if (u < 0.1) y = 0;
                    else if (u < 0.2) y = rng.sign() * double(std::numeric_limits<float>::min()) * rng.uniform(1, 1e6);
                    p = {rng.uniform(0, 1.05 * ext.r_max), y, rng.uniform(lo.z, hi.z)};
                    break;
                }
                case SampleKind::near_boundary: {
                    if (surface.quads.empty()) {
                        p = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
                        break;
                    }
                    const BoundaryQuad& q = surface.quads[rng.index(surface.quads.size())];
                    std::array<Vec3d, 4> c;
                    for (std::size_t j = 0; j < 4; ++j) c[j] = to_double(surface.positions[q.corners[j]]);
                    const double s = rng.uniform(), t = rng.uniform();
                    double quad_size = 0;
                    const Vec3d n = patch_normal(c, s, t, quad_size);
                    const double decades = std::log10(config.boundary_max_offset / config.boundary_min_offset);
                    const double offset = config.boundary_min_offset * std::pow(10.0, rng.uniform() * decades) * quad_size;
                    p = bilinear(c, s, t) + (rng.sign() * offset) * n;
                    break;
                }
                case SampleKind::near_face: {
                    const auto cell = static_cast<std::uint32_t>(rng.index(mesh.hexes.size()));
                    const std::array<Vec3d, 8> corners = corners_of(mesh, cell);
                    const double u = rng.uniform();
                    if (u < 0.1) {
                        p = corners[rng.index(8)];  // exactly on a corner
                        break;
                    }
                    const auto& face = kHexFaces[rng.index(6)];
                    std::array<Vec3d, 4> c;
                    for (std::size_t j = 0; j < 4; ++j) c[j] = corners[static_cast<std::size_t>(face[j])];
                    const double s = rng.uniform(), t = rng.uniform();
                    double face_size = 0;
                    const Vec3d n = patch_normal(c, s, t, face_size);
                    const double offset = u < 0.3 ? 0.0 : std::pow(10.0, rng.uniform(-9, -3)) * face_size;
                    p = bilinear(c, s, t) + (rng.sign() * offset) * n;
                    break;
                }
            }
            out.push_back({to_float(p), kind});
        }
    }
    return out;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double rate(std::size_t n, double s) { return s > 0 ? double(n) / s : 0.0; }

// What both oracles say of every point: the cell oracle's containing cells (a CSR list, lowest
// first) and the surface oracle's verdict. The locators are judged against these.
struct OracleAnswers {
    std::span<const SamplePoint> points;
    std::vector<Vec3f> p;
    std::vector<std::uint32_t> offsets, containing;
    std::vector<SurfaceQuery> verdicts;

    std::span<const std::uint32_t> cells_of(std::size_t i) const {
        return std::span<const std::uint32_t>(containing.data() + offsets[i], offsets[i + 1] - offsets[i]);
    }
    bool judged(std::size_t i) const {
        return verdicts[i].verdict == SurfaceVerdict::inside || verdicts[i].verdict == SurfaceVerdict::outside;
    }
    bool surface_inside(std::size_t i) const { return verdicts[i].verdict == SurfaceVerdict::inside; }
    Mismatch mismatch(std::size_t i, std::optional<std::uint32_t> located, Outcome o, bool surface) const {
        const auto list = cells_of(i);
        return Mismatch{i, points[i].kind, p[i], located, {list.begin(), list.end()}, o, surface, verdicts[i].verdict};
    }
};

// The oracles, timed: first containing cell on all threads and on one (the one-thread time is
// the one comparable with the locators), every containing cell (for the comparisons), the
// surface verdicts.
void run_oracles(const CellOracle& cells, const SurfaceOracle& surface, OracleAnswers& answers,
                 AgreementReport& report) {
    const std::size_t n = answers.p.size();
    std::vector<std::uint32_t> first(n);
    auto t0 = Clock::now();
    report.cell_oracle = cells.query_batch(answers.p, first, report.oracle_threads);
    report.cell_oracle_seconds = seconds_since(t0);
    report.cell_oracle_qps = rate(n, report.cell_oracle_seconds);
    t0 = Clock::now();
    cells.query_batch(answers.p, first, 1);
    report.cell_oracle_seconds_single = seconds_since(t0);
    report.cell_oracle_qps_single = rate(n, report.cell_oracle_seconds_single);
    // first() stops looking once it has the lowest cell, so only this pass sees shared points.
    report.cell_oracle.shared =
        cells.query_batch_all(answers.p, answers.offsets, answers.containing, report.oracle_threads).shared;
    answers.verdicts.resize(n);
    t0 = Clock::now();
    report.surface_oracle = surface.classify_batch(answers.p, answers.verdicts, report.oracle_threads);
    report.surface_oracle_seconds = seconds_since(t0);
}

void count_oracle_disagreements(const OracleAnswers& answers, const AgreementConfig& config, AgreementReport& report) {
    for (std::size_t i = 0; i < answers.p.size(); ++i) {
        if (!answers.judged(i)) continue;
        if (answers.surface_inside(i) != !answers.cells_of(i).empty()) {
            ++report.oracle_disagreements;
            if (report.oracle_listed.size() < config.max_listed)
                report.oracle_listed.push_back(answers.mismatch(i, std::nullopt, Outcome::both_none, true));
        }
    }
}

// How far (metres, in the axis frame) q lies outside the cell, at most: the double predicate's
// Newton run without its box test, its (u, v, w) clamped to the unit cube and mapped back in
// double; that image is a point of the cell, so the distance to it bounds the distance to the
// cell from above, and an excuse based on it is never too generous.
}  // namespace

double distance_outside(const CellMeshView& mesh, std::uint32_t cell, Vec3d q) {
    const std::array<Vec3d, 8> c = corners_of(mesh, cell);
    const HexLocation<double> loc = locate_in_hex(c, q, HexMode::kNewtonOnly);
    Vec3d at;
    for (int k = 0; k < 3; ++k) at[k] = std::isfinite(loc.uvw[k]) ? std::clamp(loc.uvw[k], 0.0, 1.0) : 0.5;
    const std::array<double, 8> n = hex_detail::trilinear_weights(at);
    Vec3d x{};
    for (int i = 0; i < 8; ++i) x += n[i] * c[i];
    return length(q - x);
}

namespace {

double distance_outside(const CellMeshView& mesh, std::uint32_t cell, Vec3f q) {
    return distance_outside(mesh, cell, to_double(q));
}

// The locator's answer `a` for q against the oracle's containing cells `list`, by the rules of
// agreement.h; `excused` gets the distance (metres) and the allowance of a face tie.
Outcome classify(const CellMeshView& mesh, Vec3f q, std::optional<std::uint32_t> a,
                 std::span<const std::uint32_t> list, const AgreementConfig& config, std::array<double, 2>& excused) {
    if (!a && list.empty()) return Outcome::both_none;
    if (!a && config.wheel_miss_distance) {
        for (std::uint32_t cell : list) {
            const double distance = config.wheel_miss_distance(q, cell);
            if (!(distance <= config.wheel_rounding)) continue;
            excused = {distance, config.wheel_rounding};
            return Outcome::face_tie;
        }
    }
    if (!a) return Outcome::missed;
    if (!list.empty() && *a == list.front()) return Outcome::same_cell;
    if (std::binary_search(list.begin(), list.end(), *a)) return Outcome::other_containing;
    const Outcome wrong = list.empty() ? Outcome::spurious : Outcome::wrong_cell;
    if (*a >= mesh.hexes.size()) return wrong;
    const double distance = distance_outside(mesh, *a, q);
    const double allowed = accepted_distance(cell_error_scale(corners_of(mesh, *a), mesh.cell_in_double(*a)));
    if (!(distance <= allowed)) return wrong;
    excused = {distance, allowed};
    return Outcome::face_tie;
}

// The locate calls are timed alone, before any judging, so the rate is the locator's own.
LocatorReport judge_locator(const NamedLocator& locator, const CellMeshView& mesh, const OracleAnswers& answers,
                            const AgreementConfig& config) {
    const std::size_t n = answers.p.size();
    LocatorReport lr;
    lr.name = locator.name;
    std::vector<std::optional<std::uint32_t>> located(n);
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) located[i] = locator.locate(answers.p[i]);
    lr.seconds = seconds_since(t0);
    lr.queries_per_second = rate(n, lr.seconds);

    for (std::size_t i = 0; i < n; ++i) {
        const std::optional<std::uint32_t> a = located[i];
        std::array<double, 2> excused{0, 0};
        const Outcome o = classify(mesh, answers.p[i], a, answers.cells_of(i), config, excused);
        if (o == Outcome::face_tie && !a) {
            ++lr.wheel_ties;
            lr.max_wheel_tie_distance = std::max(lr.max_wheel_tie_distance, excused[0]);
        }
        if (o == Outcome::face_tie) {
            lr.max_excused_distance = std::max(lr.max_excused_distance, excused[0]);
            lr.max_excused_share = std::max(lr.max_excused_share, excused[0] / excused[1]);
        }
        const auto kind = static_cast<std::size_t>(answers.points[i].kind);
        ++lr.outcomes[kind][static_cast<std::size_t>(o)];
        if (is_mismatch(o) && lr.listed.size() < config.max_listed) lr.listed.push_back(answers.mismatch(i, a, o, false));
        if (answers.judged(i)) {
            ++lr.surface_judged[kind];
            if (answers.surface_inside(i) != a.has_value()) {
                ++lr.surface_mismatches[kind];
                if (lr.listed.size() < config.max_listed) lr.listed.push_back(answers.mismatch(i, a, o, true));
            }
        }
    }
    return lr;
}

}  // namespace

AgreementReport run_agreement(const CellOracle& cells, const SurfaceOracle& surface, std::span<const SamplePoint> points,
                              std::span<const NamedLocator> locators, const AgreementConfig& config) {
    AgreementReport report;
    report.points = points.size();
    report.band = surface.band();
    report.oracle_threads = config.oracle_threads != 0 ? config.oracle_threads
                                                       : std::max(1u, std::thread::hardware_concurrency());
    OracleAnswers answers{points, std::vector<Vec3f>(points.size()), {}, {}, {}};
    for (std::size_t i = 0; i < points.size(); ++i) {
        answers.p[i] = points[i].p;
        ++report.points_per_kind[static_cast<std::size_t>(points[i].kind)];
    }
    run_oracles(cells, surface, answers, report);
    count_oracle_disagreements(answers, config, report);
    for (const NamedLocator& locator : locators)
        report.locators.push_back(judge_locator(locator, cells.mesh(), answers, config));
    return report;
}

std::string format_agreement_report(const AgreementReport& r) {
    std::ostringstream os;
    os.precision(4);
    os << r.points << " points:";
    for (std::size_t k = 0; k < kSampleKindCount; ++k)
        os << ' ' << sample_kind_name(static_cast<SampleKind>(k)) << ' ' << r.points_per_kind[k];
    os << "\ncell oracle: " << r.cell_oracle.found << " in a cell, " << r.cell_oracle.shared << " in several, "
       << r.cell_oracle.not_converged << " predicate calls not converged, "
       << double(r.cell_oracle.cells_tested) / double(std::max<std::uint64_t>(1, r.cell_oracle.queries))
       << " cells tested per query; " << r.cell_oracle_qps << " queries/s on " << r.oracle_threads << " threads, "
       << r.cell_oracle_qps_single << " on one\n";
    const SurfaceOracleCounters& s = r.surface_oracle;
    os << "surface oracle: " << s.inside << " inside, " << s.outside << " outside, " << s.in_band << " in the band, "
       << s.undetermined << " undetermined; " << s.degenerate_rays << " of " << s.rays << " rays abstained ("
       << s.degenerate_hits << " edge/vertex hits), " << s.split_votes << " split votes; "
       << (r.surface_oracle_seconds > 0 ? double(r.points) / r.surface_oracle_seconds : 0.0) << " queries/s\n";
    os << "band: deviation max " << r.band.max_deviation << " mean " << r.band.mean_deviation << ", reach "
       << r.band.reach << ", floor " << r.band.floor << ", max " << r.band.max_band << '\n';
    os << "oracles disagree on " << r.oracle_disagreements << " judged points\n";
    const auto print = [&](const Mismatch& m) {
        os << "    #" << m.index << ' ' << sample_kind_name(m.kind) << " (" << m.p.x << ", " << m.p.y << ", " << m.p.z
           << ") " << (m.surface ? "surface " : "") << outcome_name(m.outcome) << ": located ";
        if (m.located) os << *m.located;
        else os << "none";
        os << ", oracle cells [";
        for (std::size_t j = 0; j < m.oracle_cells.size(); ++j) os << (j ? " " : "") << m.oracle_cells[j];
        os << "]\n";
    };
    for (const Mismatch& m : r.oracle_listed) print(m);
    for (const LocatorReport& lr : r.locators) {
        os << lr.name << ": " << lr.queries_per_second << " queries/s (one thread), " << lr.cell_mismatches()
           << " cell mismatches, " << lr.surface_mismatch_total() << " surface mismatches; "
           << lr.count(Outcome::face_tie) << " face ties excused, the farthest " << lr.max_excused_distance
           << " m outside its cell (" << lr.max_excused_share * 100.0 << "% of its allowance)\n";
        for (std::size_t k = 0; k < kSampleKindCount; ++k) {
            os << "  " << sample_kind_name(static_cast<SampleKind>(k)) << ':';
            for (std::size_t o = 0; o < kOutcomeCount; ++o)
                if (lr.outcomes[k][o]) os << ' ' << outcome_name(static_cast<Outcome>(o)) << ' ' << lr.outcomes[k][o];
            os << "; surface judged " << lr.surface_judged[k] << ", mismatched " << lr.surface_mismatches[k] << '\n';
        }
        for (const Mismatch& m : lr.listed) print(m);
    }
    return os.str();
}

}  // namespace cylacc
