// Invariants of the built structures, each against an independent reference: grid references
// cover every cell whose stored bounds meet a grid cell, BVH nodes contain their children and
// reach every cell, the resolutions follow the paper's eq. (1) and (2), the cylindrical area
// formula is the area of the wedge, hostile views fail safely, and the statistics count what
// is there.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <random>
#include <set>
#include <sstream>

#include <catch2/catch.hpp>

#include "preprocess/structures/binned_sah_builder.h"
#include "preprocess/structures/structure_boxes.h"
#include "preprocess/structures/structure_stats.h"
#include "preprocess/structures/two_level_grid_builder.h"
#include "structure_cases.h"

namespace cylacc::test {
namespace {

constexpr double kTwoPi = 6.283185307179586;

bool leaf_references(const TwoLevelGrid& g, std::uint32_t leaf, std::uint32_t cell) {
    const GridLeaf l = g.leaves[leaf];
    return std::binary_search(g.refs.begin() + l.start, g.refs.begin() + l.end, cell);
}

// Floats in order as unsigned integers, so that bisection can walk them one by one.
std::uint32_t float_key(float f) {
    const auto u = std::bit_cast<std::uint32_t>(f);
    return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
float key_float(std::uint32_t k) {
    return std::bit_cast<float>((k & 0x80000000u) ? (k & 0x7fffffffu) : ~k);
}

// The pairs of adjacent floats, along `axis` inside the box, where the leaf changes: the
// grid-cell boundaries as the float query sees them, where an off-by-one-ulp disagreement
// between builder and query would drop a reference.
std::vector<Vec3f> leaf_boundary_points(const GridView& g, const Box3f& box, Vec3f base, int axis) {
    std::vector<Vec3f> out;
    auto at = [&](std::uint32_t key) {
        Vec3f p = base;
        p[axis] = key_float(key);
        return p;
    };
    const std::uint32_t lo = float_key(box.lo[axis]), hi = float_key(box.hi[axis]);
    constexpr int kSteps = 16;
    std::uint32_t prev = lo;
    for (int s = 1; s <= kSteps; ++s) {
        const std::uint32_t next = lo + static_cast<std::uint32_t>((std::uint64_t{hi - lo} * s) / kSteps);
        std::uint32_t a = prev, b = next;
        if (grid_find_leaf(g, at(a)) != grid_find_leaf(g, at(b))) {
            const std::uint32_t leaf_a = grid_find_leaf(g, at(a));
            while (b - a > 1) {
                const std::uint32_t m = a + (b - a) / 2;
                (grid_find_leaf(g, at(m)) == leaf_a ? a : b) = m;
            }
            out.push_back(at(a));
            out.push_back(at(b));
        }
        prev = next;
    }
    return out;
}

// Samples each stored box of every cell (its corners, points on its faces, its inside) in grid
// coordinates; the leaf each sample falls in must reference the cell.
void check_grid_coverage(const std::string& mesh_name, const std::vector<CellBounds<float>>& bounds,
                         const TwoLevelGrid& g) {
    struct {
        const std::vector<CellBounds<float>>& bounds;
    } c{bounds};
    const auto space = static_cast<StructureSpace>(g.header.space);
    for (const GridLeaf& l : g.leaves) {  // ascending and unique within every leaf
        REQUIRE(l.start <= l.end);
        REQUIRE(std::adjacent_find(g.refs.begin() + l.start, g.refs.begin() + l.end,
                                   [](std::uint32_t a, std::uint32_t b) { return a >= b; }) ==
                g.refs.begin() + l.end);
    }
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::size_t samples = 0, misses = 0, boundary_samples = 0;
    for (std::size_t cell = 0; cell < c.bounds.size(); ++cell) {
        Box3f boxes[2];
        const int k = structure_boxes(c.bounds[cell], space, boxes);
        for (int b = 0; b < k; ++b) {
            const Box3f& box = boxes[b];
            for (int sample = 0; sample < 40; ++sample) {
                Vec3f p;
                for (int a = 0; a < 3; ++a) {
                    const int mode = sample < 8 ? ((sample >> a) & 1) : (sample + a) % 3;
                    p[a] = mode == 0 ? box.lo[a] : mode == 1 ? box.hi[a] : box.lo[a] + unit(rng) * (box.hi[a] - box.lo[a]);
                }
                std::vector<Vec3f> points{p};
                if (sample % 8 == 7) {
                    const std::vector<Vec3f> edge = leaf_boundary_points(g.view(), box, p, sample % 3);
                    boundary_samples += edge.size();
                    points.insert(points.end(), edge.begin(), edge.end());
                }
                for (const Vec3f& q : points) {
                    const std::uint32_t leaf = grid_find_leaf(g.view(), q);
                    ++samples;
                    if (leaf == kNoGridLeaf || !leaf_references(g, leaf, static_cast<std::uint32_t>(cell))) ++misses;
                }
            }
        }
    }
    CHECK(boundary_samples > c.bounds.size());
    INFO(mesh_name << ": " << samples << " samples");
    CHECK(misses == 0);
}

void check_grid_coverage(StructureKind kind, const std::string& mesh_name) {
    const MeshCase c = make_case(mesh_name);
    check_grid_coverage(mesh_name, c.bounds, build_structure(kind, c.bounds).grid());
}

// Boxes on a unit lattice in [0, 8]³, and the same shifted by a half: with λ1 ≈ 512/N the top
// grid is 8³ with scale exactly 1, so box faces lie exactly on top and second-level
// boundaries, where builder and query must agree to the last bit.
std::vector<CellBounds<float>> lattice_bounds(StructureSpace space) {
    std::vector<CellBounds<float>> out;
    for (float shift : {0.0f, 0.5f})
        for (int k = 0; k < 8; ++k)
            for (int j = 0; j < 8; ++j)
                for (int i = 0; i < 8; ++i) {
                    if (shift > 0.0f && (i == 7 || j == 7 || k == 7)) continue;
                    CellBounds<float> b;
                    const Vec3f lo{float(i) + shift, float(j) + shift, float(k) + shift};
                    const Vec3f hi{lo.x + 1.0f, lo.y + 1.0f, lo.z + 1.0f};
                    b.box = {lo, hi};
                    b.cyl[0] = {lo.x, hi.x, lo.y * 0.5f, hi.y * 0.5f, lo.z, hi.z};
                    if (space == StructureSpace::kCylindrical) b.box = {{-hi.x, -hi.x, lo.z}, {hi.x, hi.x, hi.z}};
                    out.push_back(b);
                }
    return out;
}

// Walks the tree from the root with the layout's rules and checks every node on the way.
void check_bvh_invariants(StructureKind kind, const std::string& mesh_name, std::uint32_t leaf_size) {
    const MeshCase c = make_case(mesh_name);
    const BuiltStructure s = build_structure(kind, c.bounds, {.bvh_leaf_size = leaf_size});
    const Bvh& bvh = s.bvh();
    const auto space = static_cast<StructureSpace>(bvh.header.space);
    REQUIRE(bvh.nodes.size() == bvh.header.node_count);
    REQUIRE(bvh.refs.size() == bvh.header.ref_count);
    std::vector<int> visits(bvh.nodes.size(), 0);
    std::vector<int> refs_per_cell(c.bounds.size(), 0);
    std::vector<char> ref_seen(bvh.refs.size(), 0);
    std::uint32_t max_depth = 0;
    std::size_t box_failures = 0, leaf_failures = 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0u, 0u}};
    while (!stack.empty()) {
        const auto [i, depth] = stack.back();
        stack.pop_back();
        REQUIRE(i < bvh.nodes.size());
        ++visits[i];
        max_depth = std::max(max_depth, depth);
        const BvhNode& n = bvh.nodes[i];
        const Box3f nb{n.lo, n.hi};
        if (space == StructureSpace::kCylindrical) {  // θ never wraps
            CHECK(n.lo.y >= 0.0f);
            CHECK(n.lo.y <= n.hi.y);
            CHECK(n.hi.y <= 6.2832f);
        }
        if (n.is_leaf()) {
            CHECK(n.count <= leaf_size);
            REQUIRE(std::size_t{n.index} + n.count <= bvh.refs.size());
            for (std::uint32_t r = n.index; r < n.index + n.count; ++r) {
                ++ref_seen[r];
                const std::uint32_t cell = bvh.refs[r];
                REQUIRE(cell < c.bounds.size());
                ++refs_per_cell[cell];
                Box3f boxes[2];
                const int k = structure_boxes(c.bounds[cell], space, boxes);
                if (!nb.contains(boxes[0]) && !(k == 2 && nb.contains(boxes[1]))) ++leaf_failures;
            }
        } else {
            const std::uint32_t left = i + 1, right = n.index;
            REQUIRE(right > left);
            REQUIRE(right < bvh.nodes.size());
            for (std::uint32_t child : {left, right}) {
                if (!nb.contains(Box3f{bvh.nodes[child].lo, bvh.nodes[child].hi})) ++box_failures;
                stack.push_back({child, depth + 1});
            }
        }
    }
    CHECK(box_failures == 0);
    CHECK(leaf_failures == 0);
    CHECK(std::all_of(visits.begin(), visits.end(), [](int v) { return v == 1; }));
    CHECK(std::all_of(ref_seen.begin(), ref_seen.end(), [](char v) { return v == 1; }));
    std::size_t boxes_total = 0;
    for (std::size_t cell = 0; cell < c.bounds.size(); ++cell) {
        Box3f boxes[2];
        const int k = structure_boxes(c.bounds[cell], space, boxes);
        boxes_total += static_cast<std::size_t>(k);
        CHECK(refs_per_cell[cell] == k);  // every cell reachable, every box of it exactly once
    }
    CHECK(bvh.refs.size() == boxes_total);
    CHECK(max_depth == bvh.header.depth);
    CHECK(max_depth < kBvhMaxDepth);
    if (leaf_size == 1) CHECK(bvh.nodes.size() == 2 * boxes_total - 1);
}

}  // namespace

TEST_CASE("layouts: BVH node is 32 bytes and grid records are 16-byte rows") {
    CHECK(sizeof(BvhNode) == 32);
    CHECK(offsetof(BvhNode, index) == 12);
    CHECK(offsetof(BvhNode, hi) == 16);
    CHECK(offsetof(BvhNode, count) == 28);
    CHECK(sizeof(BvhHeader) == 16);
    CHECK(sizeof(GridHeader) == 64);
    CHECK(offsetof(GridHeader, hi) == 16);
    CHECK(offsetof(GridHeader, scale) == 32);
    CHECK(offsetof(GridHeader, res) == 48);
    CHECK(sizeof(GridTopCell) == 16);
    CHECK(sizeof(GridLeaf) == 8);
}

TEST_CASE("cartesian grid references every cell whose bounds meet a grid cell: seam annulus") {
    check_grid_coverage(StructureKind::cart_grid, "seam annulus");
}
TEST_CASE("cartesian grid references every cell whose bounds meet a grid cell: pump rotor") {
    check_grid_coverage(StructureKind::cart_grid, "pump rotor");
}
TEST_CASE("cylindrical grid references every cell whose bounds meet a grid cell: seam annulus") {
    check_grid_coverage(StructureKind::cyl_grid, "seam annulus");
}
TEST_CASE("cylindrical grid references every cell whose bounds meet a grid cell: twisted pipe") {
    check_grid_coverage(StructureKind::cyl_grid, "twisted pipe");
}
TEST_CASE("cylindrical grid references every cell whose bounds meet a grid cell: pump inlet") {
    check_grid_coverage(StructureKind::cyl_grid, "pump inlet");
}

TEST_CASE("cartesian grid references boxes that end exactly on grid-cell boundaries") {
    const auto bounds = lattice_bounds(StructureSpace::kCartesian);
    const TwoLevelGrid g =
        build_two_level_grid(bounds, StructureSpace::kCartesian, {.lambda1 = 0.95 * 512.0 / double(bounds.size())});
    REQUIRE(g.header.res[0] == 8);
    REQUIRE(g.header.scale.x == 1.0f);
    check_grid_coverage("lattice", bounds, g);
}
TEST_CASE("cylindrical grid references boxes that end exactly on grid-cell boundaries") {
    const auto bounds = lattice_bounds(StructureSpace::kCylindrical);
    const TwoLevelGrid g = build_two_level_grid(bounds, StructureSpace::kCylindrical, {.lambda1 = 1.0});
    check_grid_coverage("lattice", bounds, g);
}

TEST_CASE("cylindrical grid references axis cells from every θ cell of their r range") {
    const MeshCase c = make_case("pipe");
    const TwoLevelGrid g = build_two_level_grid(c.bounds, StructureSpace::kCylindrical);
    REQUIRE(g.header.res[1] > 1);
    std::size_t axis_cells = 0;
    for (std::size_t cell = 0; cell < c.bounds.size(); ++cell) {
        const CellBounds<float>& b = c.bounds[cell];
        if (!(b.flags & kCellOnAxis)) continue;
        ++axis_cells;
        const CylBoxF& box = b.cyl[0];
        CHECK(box.r_min == 0.0f);
        for (std::uint32_t k = 0; k < 4 * g.header.res[1]; ++k) {
            const float theta = g.header.lo.y + (g.header.hi.y - g.header.lo.y) * (static_cast<float>(k) + 0.5f) /
                                                    static_cast<float>(4 * g.header.res[1]);
            const Vec3f p{0.5f * (box.r_min + box.r_max), theta, 0.5f * (box.h_min + box.h_max)};
            const std::uint32_t leaf = grid_find_leaf(g.view(), p);
            REQUIRE(leaf != kNoGridLeaf);
            CHECK(leaf_references(g, leaf, static_cast<std::uint32_t>(cell)));
        }
    }
    CHECK(axis_cells > 0);
}

TEST_CASE("cylindrical grid references seam-split cells on both sides of the seam") {
    const MeshCase c = make_case("seam annulus");
    const TwoLevelGrid g = build_two_level_grid(c.bounds, StructureSpace::kCylindrical);
    std::size_t split = 0;
    for (std::size_t cell = 0; cell < c.bounds.size(); ++cell) {
        const CellBounds<float>& b = c.bounds[cell];
        if (b.cyl_count != 2) continue;
        ++split;
        const CylBoxF& high = b.cyl[0].theta_max > b.cyl[1].theta_max ? b.cyl[0] : b.cyl[1];
        const CylBoxF& low = b.cyl[0].theta_max > b.cyl[1].theta_max ? b.cyl[1] : b.cyl[0];
        CHECK(low.theta_min == 0.0f);
        for (const Vec3f p : {Vec3f{0.5f * (low.r_min + low.r_max), 0.0f, 0.5f * (low.h_min + low.h_max)},
                              Vec3f{0.5f * (high.r_min + high.r_max), high.theta_max, 0.5f * (high.h_min + high.h_max)}}) {
            const std::uint32_t leaf = grid_find_leaf(g.view(), p);
            REQUIRE(leaf != kNoGridLeaf);
            CHECK(leaf_references(g, leaf, static_cast<std::uint32_t>(cell)));
        }
    }
    CHECK(split > 0);
}

TEST_CASE("cartesian bvh nodes contain their children and reach every cell: twisted pipe") {
    check_bvh_invariants(StructureKind::cart_bvh, "twisted pipe", 1);
}
TEST_CASE("cartesian bvh nodes contain their children and reach every cell: pump diffuser") {
    check_bvh_invariants(StructureKind::cart_bvh, "pump diffuser", 1);
}
TEST_CASE("cylindrical bvh nodes contain their children and reach every cell: seam annulus") {
    check_bvh_invariants(StructureKind::cyl_bvh, "seam annulus", 1);
}
TEST_CASE("cylindrical bvh nodes contain their children and reach every cell: pump rotor") {
    check_bvh_invariants(StructureKind::cyl_bvh, "pump rotor", 1);
}
TEST_CASE("cylindrical bvh with leaf size 3 keeps its invariants: pump inlet") {
    check_bvh_invariants(StructureKind::cyl_bvh, "pump inlet", 3);
}

TEST_CASE("cylindrical bvh has two leaves with one cell index for seam-split cells") {
    const MeshCase c = make_case("seam annulus");
    const Bvh bvh = build_binned_sah_bvh(c.bounds, StructureSpace::kCylindrical);
    const auto split = static_cast<std::size_t>(std::count_if(
        c.bounds.begin(), c.bounds.end(), [](const CellBounds<float>& b) { return b.cyl_count == 2; }));
    CHECK(split > 0);
    CHECK(bvh.refs.size() == c.bounds.size() + split);
    const Bvh cart = build_binned_sah_bvh(c.bounds, StructureSpace::kCartesian);
    CHECK(cart.refs.size() == c.bounds.size());
}

TEST_CASE("builds do not depend on the thread count") {
    const MeshCase c = make_case("pump rotor");
    for (unsigned threads : {1u, 2u}) {
        INFO(threads << " threads");
        const TwoLevelGrid a = build_two_level_grid(c.bounds, StructureSpace::kCylindrical, {.threads = 1});
        const TwoLevelGrid b = build_two_level_grid(c.bounds, StructureSpace::kCylindrical, {.threads = threads});
        CHECK(a.refs == b.refs);
        CHECK(a.leaves.size() == b.leaves.size());
        const Bvh x = build_binned_sah_bvh(c.bounds, StructureSpace::kCartesian, {.threads = 1});
        const Bvh y = build_binned_sah_bvh(c.bounds, StructureSpace::kCartesian,
                                           {.bvh_parallel_subtree_min = 8, .threads = threads});
        CHECK(x.refs == y.refs);
        REQUIRE(x.nodes.size() == y.nodes.size());
        bool same = true;
        for (std::size_t i = 0; i < x.nodes.size(); ++i)
            same = same && x.nodes[i].index == y.nodes[i].index && x.nodes[i].count == y.nodes[i].count &&
                   x.nodes[i].lo == y.nodes[i].lo && x.nodes[i].hi == y.nodes[i].hi;
        CHECK(same);
    }
}

// The wedge [r, r+dr]×[θ, θ+dθ]×[h, h+dh] tessellated into small triangles, whose areas sum
// to the surface area as the tessellation refines.
double tessellated_wedge_area(double r, double dr, double t, double dt, double h, double dh, int n) {
    auto point = [&](double rr, double tt, double hh) { return Vec3d{rr * std::cos(tt), rr * std::sin(tt), hh}; };
    auto patch = [&](auto&& f) {  // f(s, u) over [0,1]², n×n quads, two triangles each
        double area = 0.0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const Vec3d a = f(double(i) / n, double(j) / n), b = f(double(i + 1) / n, double(j) / n),
                            cc = f(double(i + 1) / n, double(j + 1) / n), d = f(double(i) / n, double(j + 1) / n);
                area += 0.5 * length(cross(b - a, cc - a)) + 0.5 * length(cross(cc - a, d - a));
            }
        return area;
    };
    double total = 0.0;
    for (double rr : {r, r + dr})
        total += patch([&](double s, double u) { return point(rr, t + s * dt, h + u * dh); });
    for (double hh : {h, h + dh})
        total += patch([&](double s, double u) { return point(r + s * dr, t + u * dt, hh); });
    for (double tt : {t, t + dt})
        total += patch([&](double s, double u) { return point(r + s * dr, tt, h + u * dh); });
    return total;
}

TEST_CASE("cylindrical surface area formula matches the tessellated wedge") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 12; ++i) {
        const double r = i < 3 ? 0.0 : 2.0 * unit(rng), dr = 0.05 + unit(rng), dt = i == 3 ? kTwoPi : 0.05 + 3.0 * unit(rng);
        const double t = unit(rng), h = unit(rng) - 0.5, dh = 0.05 + unit(rng);
        const Box3f box{{float(r), float(t), float(h)}, {float(r + dr), float(t + dt), float(h + dh)}};
        // The formula on the float box against the tessellation of the same float box.
        const double fr = box.lo.x, fdr = double(box.hi.x) - fr, ft = box.lo.y, fdt = double(box.hi.y) - ft;
        const double fh = box.lo.z, fdh = double(box.hi.z) - fh;
        const double expected = tessellated_wedge_area(fr, fdr, ft, fdt, fh, fdh, 200);
        INFO("r " << r << " dr " << dr << " dθ " << dt << " dh " << dh);
        CHECK(cylindrical_area(box) == Approx(expected).epsilon(2e-4));
    }
    const Box3f cube{{0, 0, 0}, {1, 2, 3}};
    CHECK(cartesian_area(cube) == Approx(2.0 * (2 + 3 + 6)));
}

// Eq. (1)/(2) from the union of the stored boxes, computed here from scratch.
std::array<std::uint32_t, 3> expected_resolution(StructureSpace space, const Box3f& domain, double lambda, double n) {
    double w[3] = {double(domain.hi.x) - domain.lo.x, double(domain.hi.y) - domain.lo.y,
                   double(domain.hi.z) - domain.lo.z};
    if (space == StructureSpace::kCylindrical) w[1] *= (2.0 * domain.lo.x + w[0]) / 2.0;  // dθ·(2r+dr)/2
    const double k = std::cbrt(lambda * n / (w[0] * w[1] * w[2]));
    return {static_cast<std::uint32_t>(std::ceil(w[0] * k)), static_cast<std::uint32_t>(std::ceil(w[1] * k)),
            static_cast<std::uint32_t>(std::ceil(w[2] * k))};
}

void check_top_resolution(StructureSpace space) {
    const MeshCase c = make_case("pump diffuser");
    Box3f domain;
    for (const CellBounds<float>& b : c.bounds) {
        Box3f boxes[2];
        const int k = structure_boxes(b, space, boxes);
        for (int j = 0; j < k; ++j) domain.grow(boxes[j]);
    }
    std::uint64_t previous = 0;
    for (double lambda : {1.0 / 64.0, 1.0 / 16.0, 0.25, 1.0}) {
        const TwoLevelGrid g = build_two_level_grid(c.bounds, space, {.lambda1 = lambda});
        const auto expected = expected_resolution(space, domain, lambda, double(c.bounds.size()));
        INFO("λ1 = " << lambda);
        CHECK(g.header.res[0] == expected[0]);
        CHECK(g.header.res[1] == expected[1]);
        CHECK(g.header.res[2] == expected[2]);
        const std::uint64_t cells = std::uint64_t{g.header.res[0]} * g.header.res[1] * g.header.res[2];
        CHECK(double(cells) >= lambda * double(c.bounds.size()));  // ceil never undershoots λN
        CHECK(cells > previous);
        previous = cells;
    }
}

TEST_CASE("λ1 sets the cartesian top resolution as eq. (1) says") { check_top_resolution(StructureSpace::kCartesian); }
TEST_CASE("λ1 sets the cylindrical top resolution as eq. (2) says") { check_top_resolution(StructureSpace::kCylindrical); }

void check_second_level(StructureSpace space, double lambda2) {
    const MeshCase c = make_case("pump rotor");
    const TwoLevelGrid g = build_two_level_grid(c.bounds, space, {.lambda2 = lambda2});
    const GridHeader& h = g.header;
    std::size_t checked = 0, wrong = 0;
    for (std::uint32_t t = 0; t < g.top.size(); ++t) {
        const GridTopCell& top = g.top[t];
        if (top.res[0] == 0) continue;
        std::set<std::uint32_t> cells;  // the top cell's own primitives: the union of its leaves
        const std::uint32_t leaves = top.res[0] * top.res[1] * top.res[2];
        for (std::uint32_t l = top.leaf_offset; l < top.leaf_offset + leaves; ++l)
            cells.insert(g.refs.begin() + g.leaves[l].start, g.refs.begin() + g.leaves[l].end);
        const std::uint32_t i[3] = {t % h.res[0], (t / h.res[0]) % h.res[1], t / (h.res[0] * h.res[1])};
        Box3f cell;
        for (int a = 0; a < 3; ++a) {
            const double d = (double(h.hi[a]) - h.lo[a]) / h.res[a];
            cell.lo[a] = float(h.lo[a] + i[a] * d);
            cell.hi[a] = float(h.lo[a] + (i[a] + 1) * d);
        }
        const auto expected = expected_resolution(space, cell, lambda2, double(cells.size()));
        ++checked;
        // The float corners of the top cell can move a ceil by one; anything more is wrong.
        for (int a = 0; a < 3; ++a)
            if (std::abs(int(top.res[a]) - int(std::max(1u, expected[static_cast<std::size_t>(a)]))) > 1) ++wrong;
    }
    CHECK(checked > 10);
    CHECK(wrong == 0);
}

TEST_CASE("λ2 sets each cartesian top cell's resolution from its own cells, eq. (1)") {
    check_second_level(StructureSpace::kCartesian, 4.0);
    check_second_level(StructureSpace::kCartesian, 20.0);
}
TEST_CASE("λ2 sets each cylindrical top cell's resolution from its own cells, eq. (2)") {
    check_second_level(StructureSpace::kCylindrical, 4.0);
    check_second_level(StructureSpace::kCylindrical, 20.0);
}

TEST_CASE("larger λ2 gives more grid cells and fewer cells per grid cell") {
    const MeshCase c = make_case("pump rotor");
    const TwoLevelGrid coarse = build_two_level_grid(c.bounds, StructureSpace::kCylindrical, {.lambda2 = 1.0});
    const TwoLevelGrid fine = build_two_level_grid(c.bounds, StructureSpace::kCylindrical, {.lambda2 = 16.0});
    CHECK(fine.leaves.size() > 4 * coarse.leaves.size());
    CHECK(double(fine.refs.size()) / double(fine.leaves.size()) <
          double(coarse.refs.size()) / double(coarse.leaves.size()));
}

TEST_CASE("hostile BVH views report invalid references and never hang") {
    const MeshCase c = make_case("pipe");
    const CellMeshView mesh = c.mesh.view();
    const Vec3f p = c.mesh.positions[c.mesh.hexes[0][0]];
    const BvhNode all{{-1e30f, -1e30f, -1e30f}, 0, {1e30f, 1e30f, 1e30f}, 0};
    std::vector<std::uint32_t> refs{0};
    auto run = [&](std::vector<BvhNode> nodes, std::vector<std::uint32_t> r) {
        LocateCounters counters;
        const BvhView view{{0, static_cast<std::uint32_t>(nodes.size()), static_cast<std::uint32_t>(r.size()), 0}, nodes, r};
        const std::uint32_t got = locate(view, mesh, p, counters);
        CHECK(got == kNoCell);
        CHECK(counters.invalid_references > 0);
    };
    BvhNode cycle = all;  // right child is the node itself
    run({cycle, all}, refs);
    BvhNode out_of_range = all;
    out_of_range.index = 7;
    run({out_of_range, all}, refs);
    BvhNode bad_leaf = all;
    bad_leaf.index = 0xffffffffu;
    bad_leaf.count = 2;  // index + count overflows
    run({bad_leaf}, refs);
    BvhNode bad_cell = all;
    bad_cell.count = 1;
    run({bad_cell}, {static_cast<std::uint32_t>(c.mesh.hexes.size())});
    // A chain deeper than the stack where both children always contain the point.
    std::vector<BvhNode> chain;
    const std::uint32_t depth = 2 * kBvhMaxDepth;
    for (std::uint32_t i = 0; i < depth; ++i) {
        BvhNode n = all;
        n.index = depth + 1;  // right child: the one leaf after the chain
        chain.push_back(n);
    }
    BvhNode empty_leaf = all;
    empty_leaf.lo = {1e30f, 1e30f, 1e30f};  // the chain's last left child misses the point
    chain.push_back(empty_leaf);
    BvhNode leaf = all;
    leaf.count = 1;
    leaf.index = 0;
    chain.push_back(leaf);
    run(chain, {static_cast<std::uint32_t>(c.mesh.hexes.size())});
}

TEST_CASE("hostile grid views report invalid references or nothing, and never read out of range") {
    const MeshCase c = make_case("pipe");
    const CellMeshView mesh = c.mesh.view();
    const TwoLevelGrid g = build_two_level_grid(c.bounds, StructureSpace::kCartesian);
    const Vec3f p = c.mesh.positions[c.mesh.hexes[0][6]];
    LocateCounters ok;
    REQUIRE(locate(g.view(), mesh, p, ok) != kNoCell);

    std::vector<GridLeaf> leaves = g.leaves;
    for (GridLeaf& l : leaves) l = {0, static_cast<std::uint32_t>(g.refs.size() + 5)};
    GridView v = g.view();
    v.leaves = leaves;
    LocateCounters a;
    CHECK(locate(v, mesh, p, a) == kNoCell);
    CHECK(a.invalid_references > 0);

    std::vector<GridTopCell> top = g.top;
    for (GridTopCell& t : top) t = {0xfffffff0u, {1000, 1000, 1000}};
    v = g.view();
    v.top = top;
    LocateCounters b;
    CHECK(locate(v, mesh, p, b) == kNoCell);

    v = g.view();
    v.header.res[0] *= 50;  // more top cells than stored
    LocateCounters d;
    locate(v, mesh, p, d);  // any answer, but no read beyond the arrays (checked under ASan)

    std::vector<std::uint32_t> refs(g.refs.size(), 0xfffffff0u);
    v = g.view();
    v.refs = refs;
    LocateCounters e;
    CHECK(locate(v, mesh, p, e) == kNoCell);
    CHECK(e.invalid_references > 0);

    std::vector<Hex> hexes = c.mesh.hexes;
    for (Hex& hx : hexes) hx[3] = 0xffffff00u;
    const CellMeshView broken{mesh.frame, mesh.positions, hexes, {}, {}};
    LocateCounters f;
    CHECK(locate(g.view(), broken, p, f) == kNoCell);
    CHECK(f.invalid_references > 0);
}

TEST_CASE("statistics count what the structures hold") {
    const MeshCase c = make_case("seam annulus");
    const CellMeshView mesh = c.mesh.view();
    const TwoLevelGrid g = build_two_level_grid(c.bounds, StructureSpace::kCylindrical);
    const StructureStats gs = grid_stats(g, mesh, c.bounds);
    std::uint64_t refs = 0;
    std::uint32_t lo = 0xffffffffu, hi = 0;
    for (const GridLeaf& l : g.leaves) {
        refs += l.end - l.start;
        lo = std::min(lo, l.end - l.start);
        hi = std::max(hi, l.end - l.start);
    }
    CHECK(gs.references == refs);
    CHECK(gs.refs_per_cell_min == lo);
    CHECK(gs.refs_per_cell_max == hi);
    CHECK(gs.grid_cells == g.leaves.size());
    CHECK(gs.structure_bytes == 64 + 16 * g.top.size() + 8 * g.leaves.size() + 4 * refs);
    CHECK(gs.mesh_bytes == 12 * c.mesh.positions.size() + 32 * c.mesh.hexes.size());
    CHECK(gs.top_resolution[1] == g.header.res[1]);

    const Bvh b = build_binned_sah_bvh(c.bounds, StructureSpace::kCylindrical);
    const StructureStats bs = bvh_stats(b, mesh, c.bounds);
    double area = 0.0;
    std::size_t boxes = 0;
    for (const CellBounds<float>& cb : c.bounds)
        for (int k = 0; k < cb.cyl_count; ++k) {
            const CylBoxF& w = cb.cyl[static_cast<std::size_t>(k)];
            const double r = w.r_min, dr = double(w.r_max) - w.r_min, dt = double(w.theta_max) - w.theta_min,
                         dh = double(w.h_max) - w.h_min;
            area += (2 * r + dr) * (dr + dh) * dt + 2 * dr * dh;
            ++boxes;
        }
    CHECK(bs.bounds_area == Approx(area));
    CHECK(bs.bounding_volumes == boxes);
    CHECK(bs.nodes == 2 * boxes - 1);
    CHECK(bs.leaves == boxes);
    CHECK(bs.tree_levels == b.header.depth + 1);
    CHECK(bs.tree_levels >= static_cast<std::uint32_t>(std::ceil(std::log2(double(boxes)))) + 1);

    const nlohmann::json j = gs.to_json();
    CHECK(j.at("references").get<std::uint64_t>() == refs);
    CHECK(j.at("refs_per_grid_cell").at("max").get<std::uint32_t>() == hi);
    CHECK(bs.to_json().at("tree_levels").get<std::uint32_t>() == bs.tree_levels);
    std::ostringstream text;
    const StructureStats both[] = {gs, bs};
    print_stats_table(text, both);
    CHECK(text.str().find("top grid resolution") != std::string::npos);
    CHECK(text.str().find("tree levels") != std::string::npos);
    // A unit cube's six faces: the hexahedra area of a single cell is exact.
    CellMesh cube;
    cube.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    cube.hexes = {Hex{0, 1, 2, 3, 4, 5, 6, 7}};
    CHECK(hex_surface_area(cube.view()) == Approx(6.0));
}

}  // namespace cylacc::test
