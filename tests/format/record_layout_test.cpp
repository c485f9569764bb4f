// Pins the records of the mesh and structure sections (format/geometry/cell_mesh.h, format/geometry/hex.h,
// format/geometry/grid_layout.h, format/geometry/bvh_layout.h), the enumerations they use and the constants of the
// cylindrical conversion and the traversals to the tables of schemas/ARCHIVE.md: a reader written
// from the spec reads the bytes the C++ writes, and computes the same (r, θ, h).
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "format/geometry/bvh_layout.h"
#include "format/geometry/periodic_fold.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/archive/content_layout.h"
#include "format/geometry/cyl_atan2.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/cell_neighbours.h"
#include "format/geometry/hex.h"
#include "tests/format/spec_tables.h"

using namespace cylacc;

using test::check_layout;
using test::spec_table;
using test::SpecRow;
using test::SpecType;
#define FIELD CYLACC_SPEC_TYPED_FIELD

namespace {

// The `Bits` column of CylAtan2Constants, by name, as the f32 it denotes.
std::map<std::string, float> atan2_constants() {
    std::map<std::string, float> out;
    for (const SpecRow& row : spec_table("CylAtan2Constants"))
        out[row.at(0)] = std::bit_cast<float>(static_cast<std::uint32_t>(std::stoul(row.at(1), nullptr, 16)));
    return out;
}

// θ as the spec writes it, from its own constants, every step one f32 operation.
float spec_atan2(const std::map<std::string, float>& k, float y, float x) {
    const float ax = std::fabs(x), ay = std::fabs(y);
    const float mx = ax < ay ? ay : ax;
    const float mn = ay < ax ? ay : ax;
    const float t = mx > 0.0f ? mn / mx : 0.0f;
    const float s = t * t;
    float p = k.at("A8");
    for (int i = 7; i >= 0; --i) {
        const float product = p * s;
        p = product + k.at("A" + std::to_string(i));
    }
    float a = t * p;
    if (ay > ax) a = k.at("half_pi") - a;
    if (x < 0.0f) a = k.at("pi") - a;
    if (y < 0.0f) a = k.at("two_pi") - a;
    if (a >= k.at("two_pi")) a = 0.0f;
    return a;
}

}  // namespace

TEST_CASE("position and hex records match the spec tables") {
    check_layout("Position", {FIELD(Vec3f, x), FIELD(Vec3f, y), FIELD(Vec3f, z)}, sizeof(Vec3f));
    check_layout("Hex", {{"vertices", {0, sizeof(Hex), SpecType<Hex>::name()}}}, sizeof(Hex));
    check_layout("CellNeighbours", {{"across", {0, sizeof(CellNeighbourRow), SpecType<CellNeighbourRow>::name()}}},
                 sizeof(CellNeighbourRow));
    check_layout("PeriodicTurn",
                 {FIELD(PeriodicTurn, cos_turn), FIELD(PeriodicTurn, sin_turn), FIELD(PeriodicTurn, reach),
                  FIELD(PeriodicTurn, reserved)},
                 sizeof(PeriodicTurn));
    check_layout("PositionResidual", {FIELD(Vec3f, x), FIELD(Vec3f, y), FIELD(Vec3f, z)}, sizeof(Vec3f));
}

// The spec's rule for position_residuals (K065): lo = fl(x − hi) beside hi = fl(x), at most half
// the float32 spacing at hi, and hi + lo in binary64 within 2^-47 of x. split_point, which the bake
// stores, is held to it over coordinates of every magnitude a bake writes (up to 2^40), and the
// bound is tight: one whole spacing is beyond it.
TEST_CASE("split_point gives the position residuals the spec defines") {
    std::mt19937_64 rng(0x5eed);
    std::uniform_real_distribution<double> mantissa(-2.0, 2.0);
    std::uniform_int_distribution<int> exponent(-40, 40);
    const auto half_spacing = [](float hi) {
        const double h = std::fabs(double(hi));
        return 0.5 * (double(std::nextafter(float(h), INFINITY)) - h);
    };
    for (int n = 0; n < 100000; ++n) {
        const Vec3d x{std::ldexp(mantissa(rng), exponent(rng)), std::ldexp(mantissa(rng), exponent(rng)),
                      std::ldexp(mantissa(rng), exponent(rng))};
        const SplitPoint s = split_point(x);
        const Vec3d sum = joined(s.hi, s.lo);
        for (int k = 0; k < 3; ++k) {
            INFO("coordinate " << k << " of " << x[k]);
            REQUIRE(s.hi[k] == static_cast<float>(x[k]));
            REQUIRE(s.lo[k] == static_cast<float>(x[k] - double(s.hi[k])));
            REQUIRE(std::fabs(double(s.lo[k])) <= half_spacing(s.hi[k]));
            REQUIRE(std::fabs(sum[k] - x[k]) <= std::ldexp(std::fabs(x[k]), -47));
        }
    }
    const float hi = 0.1f;
    const float spacing = std::nextafter(hi, INFINITY) - hi;
    CHECK(double(spacing) > half_spacing(hi));
    CHECK(double(spacing / 2) <= half_spacing(hi));
    CHECK(split_point(Vec3d{0.5, -3.0, 0.0}).lo == Vec3f{});  // float-exact coordinates: no residual
}

TEST_CASE("grid records match the spec tables") {
    check_layout("GridHeader",
                 {FIELD(GridHeader, lo), FIELD(GridHeader, space), FIELD(GridHeader, hi),
                  FIELD(GridHeader, top_cell_count), FIELD(GridHeader, scale), FIELD(GridHeader, leaf_count),
                  FIELD(GridHeader, res), FIELD(GridHeader, ref_count)},
                 sizeof(GridHeader));
    check_layout("GridTopCell", {FIELD(GridTopCell, leaf_offset), FIELD(GridTopCell, res)}, sizeof(GridTopCell));
    check_layout("GridLeaf", {FIELD(GridLeaf, start), FIELD(GridLeaf, end)}, sizeof(GridLeaf));
}

TEST_CASE("BVH records match the spec tables") {
    check_layout("BvhHeader",
                 {FIELD(BvhHeader, space), FIELD(BvhHeader, node_count), FIELD(BvhHeader, ref_count),
                  FIELD(BvhHeader, depth)},
                 sizeof(BvhHeader));
    check_layout("BvhNode", {FIELD(BvhNode, lo), FIELD(BvhNode, index), FIELD(BvhNode, hi), FIELD(BvhNode, count)},
                 sizeof(BvhNode));
}

TEST_CASE("cell bound record types match the spec tables") {
    check_layout("CellAabb", {FIELD(AabbF, lo), FIELD(AabbF, hi)}, sizeof(AabbF));
    using R = CellCylBoxRecord;
    const std::string f32 = SpecType<float>::name();
    const std::size_t box = offsetof(R, box);
    check_layout("CellCylBox",
                 {{"r_min", {box + offsetof(CylBoxF, r_min), 4, f32}},
                  {"r_max", {box + offsetof(CylBoxF, r_max), 4, f32}},
                  {"theta_min", {box + offsetof(CylBoxF, theta_min), 4, f32}},
                  {"theta_max", {box + offsetof(CylBoxF, theta_max), 4, f32}},
                  {"h_min", {box + offsetof(CylBoxF, h_min), 4, f32}},
                  {"h_max", {box + offsetof(CylBoxF, h_max), 4, f32}},
                  FIELD(R, cell), FIELD(R, flags)},
                 sizeof(R));
}

TEST_CASE("cell flags and structure spaces match the spec tables") {
    const std::map<std::string, std::uint32_t> flags = {
        {"on_axis", kCellOnAxis}, {"crosses_seam", kCellCrossesSeam}, {"inverted", kCellInverted}, {"degenerate", kCellDegenerate}};
    const auto rows = spec_table("CellFlags");
    CHECK(rows.size() == flags.size());
    std::uint32_t all = 0;
    for (const SpecRow& row : rows) {
        INFO("flag " << row.at(1));
        REQUIRE(flags.count(row.at(1)) == 1);
        CHECK((1u << std::stoul(row.at(0))) == flags.at(row.at(1)));
        all |= 1u << std::stoul(row.at(0));
    }
    CHECK(all == kKnownCellFlags);

    const auto spaces = spec_table("StructureSpace");
    REQUIRE(spaces.size() == 2);
    CHECK(std::stoul(spaces[0].at(0)) == static_cast<std::uint32_t>(StructureSpace::kCartesian));
    CHECK(spaces[0].at(1) == "cartesian");
    CHECK(std::stoul(spaces[1].at(0)) == static_cast<std::uint32_t>(StructureSpace::kCylindrical));
    CHECK(spaces[1].at(1) == "cylindrical");
}

TEST_CASE("traversal limits match the spec table") {
    std::map<std::string, std::uint32_t> limits;
    for (const SpecRow& row : spec_table("TraversalLimits")) limits[row.at(0)] = static_cast<std::uint32_t>(std::stoul(row.at(1)));
    CHECK(limits.size() == 2);
    CHECK(limits.at("bvh_stack_entries") == kBvhMaxDepth);
    // The header's depth is checked with `depth >= kBvhMaxDepth` (K049).
    CHECK(limits.at("bvh_max_depth") == kBvhMaxDepth - 1);
}

TEST_CASE("cylindrical conversion constants match the spec table") {
    const auto k = atan2_constants();
    CHECK(k.size() == 15);
    CHECK(std::bit_cast<std::uint32_t>(k.at("pi")) == std::bit_cast<std::uint32_t>(glsl::kCylPiF));
    CHECK(std::bit_cast<std::uint32_t>(k.at("half_pi")) == std::bit_cast<std::uint32_t>(glsl::kCylHalfPiF));
    CHECK(std::bit_cast<std::uint32_t>(k.at("two_pi")) == std::bit_cast<std::uint32_t>(kCylTwoPiF));
    CHECK(std::bit_cast<std::uint32_t>(k.at("atan2_max_error")) == std::bit_cast<std::uint32_t>(kCylAtan2MaxError));
    CHECK(std::bit_cast<std::uint32_t>(k.at("radius_rel_error")) == std::bit_cast<std::uint32_t>(kCylRadiusRelError));
    CHECK(std::bit_cast<std::uint32_t>(k.at("radius_abs_error")) == std::bit_cast<std::uint32_t>(kCylRadiusAbsError));
    // The decimal column is a reading of the bits, to the digits it gives.
    for (const SpecRow& row : spec_table("CylAtan2Constants")) {
        if (row.at(2).find('^') != std::string::npos) continue;  // written as a power of two
        std::string decimal = row.at(2);
        if (decimal.rfind("−", 0) == 0) decimal = "-" + decimal.substr(std::string("−").size());
        const double value = std::stod(decimal);
        INFO("constant " << row.at(0) << " = " << row.at(2));
        CHECK(std::fabs(value - double(k.at(row.at(0)))) <= 1e-7 * std::fabs(value));
    }
}

TEST_CASE("the spec's atan2 is the shaders' bit for bit") {
    const auto k = atan2_constants();
    std::vector<std::pair<float, float>> points = {{0, 0}, {0, 1}, {1, 0}, {0, -1}, {-1, 0}, {1, 1}, {-1, -1},
                                                   {1, -1}, {-1, 1}, {-0.0f, -1}, {1, -0.0f}, {-1e-30f, 1}, {-1e-8f, 1}};
    std::mt19937 rng(4049);
    std::uniform_real_distribution<float> coordinate(-2.0f, 2.0f);
    std::uniform_real_distribution<float> exponent(-30.0f, 30.0f);
    for (int i = 0; i < 200000; ++i) {
        const float scale = std::exp2(exponent(rng));
        points.emplace_back(coordinate(rng) * scale, coordinate(rng) * scale);
    }
    // Near the seam, where θ wraps to 0, and near the octant boundaries.
    for (int i = 1; i < 2000; ++i) {
        const float tiny = float(i) * 1e-9f;
        points.insert(points.end(), {{-tiny, 1.0f}, {tiny, 1.0f}, {1.0f, 1.0f + tiny}, {-1.0f, 1.0f - tiny}});
    }
    int differ = 0;
    for (auto [y, x] : points)
        if (std::bit_cast<std::uint32_t>(spec_atan2(k, y, x)) != std::bit_cast<std::uint32_t>(cyl_atan2(y, x))) ++differ;
    CHECK(differ == 0);
}
