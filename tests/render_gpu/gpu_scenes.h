#pragma once
// Shared by the GPU renderer tests: small pump parts with a field frame and all four structures,
// the test views, the CPU reference sample function (format/geometry/locate.h + interpolation), and image
// comparisons.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "format/geometry/hex_predicate.h"
#include "format/geometry/locate.h"
#include "preprocess/bounds/cell_bounds_builder.h"
#include "preprocess/mesh/face_neighbours.h"
#include "preprocess/structures/binned_sah_builder.h"
#include "preprocess/structures/two_level_grid_builder.h"
#include "preprocess/synthetic/synthetic_pump.h"
#include "runtime/render/camera.h"
#include "runtime/render/cpu_renderer.h"
#include "runtime/render/gpu_renderer.h"
#include "runtime/render/transfer_function.h"
#include "runtime/vulkan/vulkan_context.h"
#include "tests/runtime/validated_context.h"

namespace cylacc::test {

// A validated device and a renderer on it, for the cases that render (TEST_CASE_METHOD).
struct GpuDevice : ValidatedContext {
    GpuRenderer renderer{context};
};

// A part, its first pressure frame and the four structures over its stored bounds.
struct PartScene {
    std::string name;
    CellMesh mesh;
    std::vector<float> field;
    TwoLevelGrid cartesian_grid, cylindrical_grid;
    Bvh cartesian_bvh, cylindrical_bvh;
    std::vector<CellNeighbourRow> neighbours;  // the cell_neighbours a bake stores

    std::span<const std::uint32_t> neighbour_entries() const { return flat_neighbours(neighbours); }
    AabbD bounds;
    TransferFunction tf;

    // The grid of a grid kind, the BVH of a BVH kind; null for the other family.
    const TwoLevelGrid* grid(StructureKind s) const {
        return s == StructureKind::cart_grid ? &cartesian_grid : s == StructureKind::cyl_grid ? &cylindrical_grid : nullptr;
    }
    const Bvh* bvh(StructureKind s) const {
        return s == StructureKind::cart_bvh ? &cartesian_bvh : s == StructureKind::cyl_bvh ? &cylindrical_bvh : nullptr;
    }

    // The CPU point location of one structure, as the shader does it.
    std::uint32_t locate(StructureKind s, Vec3f p, LocateCounters& c) const {
        if (const TwoLevelGrid* g = grid(s)) return cylacc::locate(g->view(), mesh.view(), p, c);
        return cylacc::locate(bvh(s)->view(), mesh.view(), p, c);
    }
    // The same with coherent location from `hint` across `table` (default: the scene's neighbours).
    std::uint32_t locate_hinted(StructureKind s, Vec3f p, std::uint32_t hint, LocateCounters& c,
                                std::optional<std::span<const std::uint32_t>> table = std::nullopt) const {
        const std::span<const std::uint32_t> n = table ? *table : neighbour_entries();
        if (const TwoLevelGrid* g = grid(s)) return cylacc::locate_hinted(g->view(), mesh.view(), n, p, hint, c);
        return cylacc::locate_hinted(bvh(s)->view(), mesh.view(), n, p, hint, c);
    }

    std::array<Vec3f, 8> corners(std::uint32_t cell) const {
        std::array<Vec3f, 8> c;
        for (std::size_t k = 0; k < 8; ++k) c[k] = mesh.positions[mesh.hexes[cell][k]];
        return c;
    }
    std::array<float, 8> values(std::uint32_t cell) const {
        std::array<float, 8> v;
        for (std::size_t k = 0; k < 8; ++k) v[k] = field[mesh.hexes[cell][k]];
        return v;
    }

    GpuScene upload(VulkanContext& context, StructureKind s, const GpuScene::Config& config = {}) const {
        GpuScene::Config c = config;
        c.part_bounds = bounds;
        if (const TwoLevelGrid* g = grid(s)) return GpuScene::upload(context, mesh.view(), field, g->view(), c);
        return GpuScene::upload(context, mesh.view(), field, bvh(s)->view(), c);
    }

    // The CPU reference sample function: locate through `s` in float, then interpolate in the
    // containing cell with the float predicate's (u, v, w) (or inverse distance).
    // With `coherent`, each sample walks from the ray's hint first, as a coherent render does.
    SampleFunction sampler(StructureKind s, Interpolation interpolation = Interpolation::kTrilinear,
                           bool coherent = false) const {
        return [this, s, interpolation, coherent](const Vec3d& pd, SampleCounters& counters) -> std::optional<double> {
            const Vec3f p{static_cast<float>(pd.x), static_cast<float>(pd.y), static_cast<float>(pd.z)};
            LocateCounters c;
            const std::uint32_t cell = coherent ? locate_hinted(s, p, counters.hint, c) : locate(s, p, c);
            counters.hint = cell;
            counters.add(c);
            if (cell == kNoCell) return std::nullopt;
            const std::array<Vec3f, 8> k = corners(cell);
            const Vec3f uvw = locate_in_hex(k, p).uvw;
            if (counters.gradient_wanted) {
                const Vec3f g = trilinear_gradient(k, values(cell), Vec3f{std::clamp(uvw.x, 0.0f, 1.0f),
                                                                          std::clamp(uvw.y, 0.0f, 1.0f),
                                                                          std::clamp(uvw.z, 0.0f, 1.0f)});
                counters.gradient = {g.x, g.y, g.z};
            }
            if (interpolation == Interpolation::kInverseDistance)
                return interpolate_inverse_distance(k, values(cell), p);
            return interpolate_trilinear(values(cell), uvw);
        };
    }
};

// The four structures over the scene's stored bounds, its neighbours, its box and a transfer
// function over its field, once its mesh and field are set.
inline void build_scene_structures(PartScene& scene) {
    const std::vector<CellBounds<float>> bounds = compute_stored_bounds(scene.mesh.view(), 2);
    const StructureParams params{.threads = 2};
    scene.cartesian_grid = build_two_level_grid(bounds, StructureSpace::kCartesian, params);
    scene.cylindrical_grid = build_two_level_grid(bounds, StructureSpace::kCylindrical, params);
    scene.cartesian_bvh = build_binned_sah_bvh(bounds, StructureSpace::kCartesian, params);
    scene.cylindrical_bvh = build_binned_sah_bvh(bounds, StructureSpace::kCylindrical, params);
    scene.neighbours = compute_face_neighbours(scene.mesh.view());
    Vec3f lo = scene.mesh.positions[0], hi = lo;
    for (const Vec3f& p : scene.mesh.positions)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    scene.bounds = {{lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}};
    const auto [fmin, fmax] = std::minmax_element(scene.field.begin(), scene.field.end());
    scene.tf = builtin_transfer_function("viridis");
    scene.tf.set_range(*fmin, *fmax);
}

inline std::unique_ptr<PartScene> make_part_scene(PumpPart part, double scale) {
    auto s = std::make_unique<PartScene>();
    s->name = std::string(pump_part_name(part));
    const HexMesh hm = make_pump_part(part, {.scale = scale, .frame_count = 1, .threads = 2});
    s->mesh = make_cell_mesh(hm, AxisFrame{});
    s->field = hm.find_field("pressure")->frame(0, hm.vertices.size());
    build_scene_structures(*s);
    return s;
}

// Built once per test binary: the rotor (seam column, blades) and the inlet (through the axis).
inline const PartScene& rotor_scene() {
    static const std::unique_ptr<PartScene> s = make_part_scene(PumpPart::rotor, 0.001);
    return *s;
}
inline const PartScene& inlet_scene() {
    static const std::unique_ptr<PartScene> s = make_part_scene(PumpPart::inlet, 0.002);
    return *s;
}

struct TestView {
    std::string name;
    Camera camera;
    bool expect_empty = false;
};

// The views every structure must agree on.
inline std::vector<TestView> test_views(const AabbD& b) {
    const Vec3d c = 0.5 * (b.lo + b.hi);
    const Vec3d axis_point{0, 0, c.z};
    const double d = framing_distance(b, kDefaultVerticalFovDeg, 1.0);
    const double radius = std::max({std::fabs(b.lo.x), std::fabs(b.hi.x), std::fabs(b.lo.y), std::fabs(b.hi.y)});
    std::vector<TestView> v;
    v.push_back({"default view", default_camera_for(b)});
    v.push_back({"view along the axis", camera_orbit(axis_point, 0.0, 90.0, d)});
    v.push_back({"view through the axis", camera_orbit(axis_point, 45.0, 0.0, d)});
    // Inside the part's box at 3/4 of the outer radius, looking across the axis.
    const Vec3d inside{0.75 * radius * std::cos(0.4), 0.75 * radius * std::sin(0.4), c.z};
    v.push_back({"camera inside the volume", camera_look_at(inside, {-inside.x, -inside.y, c.z}, {0, 0, 1}, 70.0)});
    // In the plane θ = 0 (y = 0, x > 0), looking along it towards the axis: the middle column of
    // rays grazes the seam the cylindrical structures split cells at.
    v.push_back({"grazing view along the seam plane", camera_look_at({radius + d, 0.0, c.z}, {0.0, 0.0, c.z}, {0, 0, 1})});
    v.push_back({"empty view", camera_look_at(c + Vec3d{0, 0, d}, c + Vec3d{0, 0, 2 * d}, {1, 0, 0}), true});
    return v;
}

// The frame totals the GPU and the CPU float path agree on exactly whenever they take the same
// samples through the same structure.
inline void check_same_work(const RenderStats& gpu, const RenderStats& cpu) {
    CHECK(gpu.samples == cpu.samples);
    CHECK(gpu.cells_tested == cpu.cells_tested);
    CHECK(gpu.internal_nodes_visited == cpu.internal_nodes_visited);
    CHECK(gpu.samples_found == cpu.samples_found);
}

struct ImageDiff {
    double rmse = 0;    // over all RGBA components
    double max_abs = 0;
    double mean_alpha = 0;  // of the first image: how much there was to compare
};

inline ImageDiff compare(const Image& a, const Image& b) {
    REQUIRE(a.width() == b.width());
    REQUIRE(a.height() == b.height());
    ImageDiff d;
    double sum = 0, alpha = 0;
    for (std::size_t i = 0; i < a.pixel_count(); ++i) {
        for (int k = 0; k < 4; ++k) {
            const double e = static_cast<double>(a.rgba_pixels()[i][k]) - b.rgba_pixels()[i][k];
            sum += e * e;
            d.max_abs = std::max(d.max_abs, std::fabs(e));
        }
        alpha += a.rgba_pixels()[i][3];
    }
    d.rmse = std::sqrt(sum / (4.0 * static_cast<double>(a.pixel_count())));
    d.mean_alpha = alpha / static_cast<double>(a.pixel_count());
    return d;
}

}  // namespace cylacc::test
