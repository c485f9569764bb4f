// Pins the two-float path of shaders/raycast.comp (its CYLACC_TWO_FLOAT variant) against
// format/geometry/locate.h on a wall whose first cells are far finer than float32 resolves at their
// radius: the same cell, (u, v, w) and counters bit for bit for points given in double
// (SplitPoint), coherent or not, through every structure; points of known cells found in them;
// the render equal to the CPU's; and the device requirement and bad residuals refused.
#include <chrono>
#include <cstring>
#include <iostream>
#include <numbers>
#include <random>

#include <filesystem>
#include <unistd.h>

#include "format/archive/scene_archive.h"
#include "format/common/error.h"
#include "gpu_scenes.h"
#include "tests/bounds/wall_sector.h"
#include "preprocess/bake/archive_baker.h"
#include "runtime/render/render_context.h"

using namespace cylacc;

namespace {

using Clock = std::chrono::steady_clock;

// The wall of tests/bounds/wall_sector.h with first layers of 1e-9 m: float32's spacing at
// 0.1 m is 7.5e-9 m, so they collapse when stored in float32 alone.
constexpr double kFirstLayer = 1e-9;
constexpr int kLayers = test::kWallLayers, kSectorCells = test::kWallSectorCells, kHeightCells = test::kWallHeightCells;
constexpr double kHeight = 0.02;

std::vector<double> wall_radii() { return test::wall_radii(kFirstLayer); }
HexMesh wall_sector_mesh() { return test::wall_sector_mesh(kFirstLayer); }

// How a wall scene stores its positions: float32 alone, two-float with every cell in double, or as
// `--positions auto` stores them (only the cells float32 loses and their neighbours in double).
enum class WallStorage { kFloat32, kTwoFloat, kAuto };

// The wall (first layers of `first` metres) stored so, a field that changes across every layer,
// the four structures over its stored bounds and its neighbours.
std::unique_ptr<test::PartScene> make_wall_scene(WallStorage storage, double first = kFirstLayer) {
    auto s = std::make_unique<test::PartScene>();
    s->name = storage == WallStorage::kFloat32 ? "wall float32" : storage == WallStorage::kTwoFloat ? "wall two-float"
                                                                                                    : "wall auto";
    const HexMesh hm = test::wall_sector_mesh(first);
    s->mesh = storage == WallStorage::kAuto ? test::auto_stored_mesh(hm)
                                            : make_cell_mesh(hm, AxisFrame{}, storage == WallStorage::kTwoFloat);
    REQUIRE(s->mesh.view().two_float() == (storage != WallStorage::kFloat32));
    const std::size_t nr = wall_radii().size();
    for (std::size_t v = 0; v < hm.vertices.size(); ++v)
        s->field.push_back(static_cast<float>(double(v % nr) / kLayers + 10.0 * hm.vertices[v].z));
    test::build_scene_structures(*s);
    return s;
}

const test::PartScene& wall_two_float() {
    static const std::unique_ptr<test::PartScene> s = make_wall_scene(WallStorage::kTwoFloat);
    return *s;
}
const test::PartScene& wall_float32() {
    static const std::unique_ptr<test::PartScene> s = make_wall_scene(WallStorage::kFloat32);
    return *s;
}
// First layers of 1e-7 m stored as the bake chooses: 704 of the 1536 cells in double.
const test::PartScene& wall_auto() {
    static const std::unique_ptr<test::PartScene> s = make_wall_scene(WallStorage::kAuto, 1e-7);
    return *s;
}

using KnownPoints = test::KnownAnswers;
KnownPoints known_answer_points(const CellMeshView& stored, std::size_t count, std::uint32_t seed) {
    return test::known_answers(stored, count, seed);
}

// Points given in double with the hint each takes: known-answer points and points uniform in the
// wall's box (no hint), and samples along radial lines through the wall, each hinted with the CPU's
// answer for the point before it, as a ray's samples chain.
struct HintedSplitPoints {
    std::vector<SplitPoint> points;
    std::vector<std::uint32_t> hints;
};

// The CPU's answer for one point: locate_hinted (locate without a hint or neighbours), the SplitPoint's
// lo part passed to the predicate, as locate_batch passes it.
struct CpuAnswer {
    std::uint32_t cell = kNoCell;
    Vec3f uvw{};
    LocateCounters counters;
};

CpuAnswer cpu_locate(const test::PartScene& s, StructureKind st, const SplitPoint& p, std::uint32_t hint,
                     std::span<const std::uint32_t> neighbours) {
    CpuAnswer a;
    const CellMeshView mesh = s.mesh.view();
    if (const TwoLevelGrid* g = s.grid(st))
        a.cell = locate_hinted(g->view(), mesh, neighbours, p.hi, hint, a.counters, &a.uvw, p.lo);
    else
        a.cell = locate_hinted(s.bvh(st)->view(), mesh, neighbours, p.hi, hint, a.counters, &a.uvw, p.lo);
    return a;
}

// The point at (v, w) of the wall's column (j, k) (its cells across the layers), a fraction t of
// the way from its inner face (t = 0) to its outer face (t = 1), in double on the stored corners.
// The cells' sides are chords, up to 7.5e-6 m inside the circle of their nodes, far more than the
// wall is thick: points are placed by the mesh, not by the circle.
Vec3d column_point(const CellMeshView& stored, int j, int k, double v, double w, double t) {
    const int columns = static_cast<int>(wall_radii().size()) - 1;
    const auto face_point = [&](int layer, double u) {
        const auto cell = static_cast<std::size_t>((k * kSectorCells + j) * columns + layer);
        const std::array<Vec3d, 8> corners = stored_corners(stored, cell);
        const std::array<double, 8> n = hex_detail::trilinear_weights(Vec3d{u, v, w});
        Vec3d x{};
        for (std::size_t c = 0; c < 8; ++c) x += n[c] * corners[c];
        return x;
    };
    const Vec3d a = face_point(0, 0.0), b = face_point(columns - 1, 1.0);
    return a + t * (b - a);
}

HintedSplitPoints wall_points(const test::PartScene& s, StructureKind st) {
    HintedSplitPoints h;
    const CellMeshView stored = s.mesh.view();
    const KnownPoints known = known_answer_points(stored, 3000, 11u);
    h.points = known.points;
    std::mt19937 rng(5u);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> column_j(0, kSectorCells - 1), column_k(0, kHeightCells - 1);
    // Uniform across the wall and a little beyond it.
    for (int i = 0; i < 1500; ++i)
        h.points.push_back(split_point(
            column_point(stored, column_j(rng), column_k(rng), unit(rng), unit(rng), -0.05 + 1.1 * unit(rng))));
    h.hints.assign(h.points.size(), kNoCell);
    const std::span<const std::uint32_t> neighbours = s.neighbour_entries();
    for (int line = 0; line < 40; ++line) {
        const int j = column_j(rng), k = column_k(rng);
        const double v = unit(rng), w = unit(rng);
        std::uint32_t hint = kNoCell;
        for (int i = 0; i < 60; ++i) {
            h.points.push_back(split_point(column_point(stored, j, k, v, w, -0.02 + 1.04 * (i + 0.5) / 60.0)));
            h.hints.push_back(hint);
            hint = cpu_locate(s, st, h.points.back(), hint, neighbours).cell;
        }
    }
    return h;
}

bool same_bits(Vec3f a, Vec3f b) { return std::memcmp(&a, &b, sizeof(Vec3f)) == 0; }

struct Comparison {
    std::size_t found = 0, cell = 0, uvw = 0, counters = 0, value = 0;
    LocateCounters cpu;
};

Comparison compare(const test::PartScene& s, StructureKind st, const HintedSplitPoints& h, bool coherent,
                   const std::vector<GpuLocateResult>& gpu) {
    Comparison m;
    const std::span<const std::uint32_t> neighbours =
        coherent ? s.neighbour_entries() : std::span<const std::uint32_t>{};
    for (std::size_t i = 0; i < h.points.size(); ++i) {
        const CpuAnswer a = cpu_locate(s, st, h.points[i], coherent ? h.hints[i] : kNoCell, neighbours);
        const LocateCounters& c = a.counters;
        m.cpu += c;
        const GpuLocateResult& g = gpu[i];
        if (g.cell != a.cell) ++m.cell;
        if (g.cells_tested != c.cells_tested || g.internal_nodes != c.internal_nodes_visited ||
            g.leaf_nodes != c.leaf_nodes_visited || g.not_converged != c.not_converged ||
            g.invalid_references != c.invalid_references || g.hint_hits != c.hint_hits ||
            g.walk_steps != c.walk_steps || g.fallbacks != c.fallbacks)
            ++m.counters;
        if (a.cell == kNoCell || g.cell != a.cell) continue;
        ++m.found;
        if (!same_bits(a.uvw, g.uvw)) ++m.uvw;
        const float v = interpolate_trilinear(s.values(a.cell), a.uvw);
        if (std::fabs(v - g.value) > 1e-6f * std::fabs(v) + 1e-6f) ++m.value;
    }
    return m;
}

}  // namespace

namespace {

// Every structure, coherent and not: the GPU's cell, (u, v, w), counters and value against the
// CPU's for wall_points of scene `s`.
void check_wall_points_bit_for_bit(const test::PartScene& s) {
    VulkanContext context(test::validated());
    REQUIRE(context.has_float64());
    GpuRenderer renderer(context);
    // Outside verdicts of both kinds are compared: Newton's (converged outside the cell or stopped
    // by an early exit) in every structure, the box reject's where a structure's boxes exceed the
    // cells' (the grids).
    std::uint64_t outside_box = 0;
    for (StructureKind st : kAllStructures) {
        const HintedSplitPoints h = wall_points(s, st);
        for (const bool coherent : {false, true}) {
            GpuScene::Config config;
            if (coherent) config.neighbours = s.neighbour_entries();
            const GpuScene scene = s.upload(context, st, config);
            REQUIRE(scene.two_float());
            const std::vector<GpuLocateResult> gpu =
                renderer.locate(scene, h.points, Interpolation::kTrilinear,
                                coherent ? std::span<const std::uint32_t>(h.hints) : std::span<const std::uint32_t>{});
            const Comparison m = compare(s, st, h, coherent, gpu);
            std::cout << s.name << " " << structure_name(st) << (coherent ? " coherent" : "") << ": " << h.points.size()
                      << " points, " << m.found << " found, " << m.cpu.cells_tested << " cells tested, "
                      << m.cpu.cells_outside_box << " outside the box, " << m.cpu.cells_outside_newton
                      << " outside by Newton, " << m.cpu.not_converged << " not converged, " << m.cpu.hint_hits
                      << " hint hits, "
                      << m.cpu.walk_steps << " walk steps; mismatches: cell " << m.cell << ", counters " << m.counters
                      << ", uvw " << m.uvw << ", value " << m.value << "\n";
            INFO(structure_name(st) << (coherent ? " coherent" : ""));
            CHECK(m.found > h.points.size() / 2);
            outside_box += m.cpu.cells_outside_box;
            CHECK(m.cpu.cells_outside_newton > 0);
            CHECK(m.cell == 0);
            CHECK(m.counters == 0);
            CHECK(m.uvw == 0);
            CHECK(m.value == 0);
            if (coherent) {
                CHECK(m.cpu.hint_hits > 0);
                CHECK(m.cpu.walk_steps > 0);
            } else {
                // locate_batch over the same SplitPoints: the same cells and (u, v, w).
                std::vector<std::uint32_t> cells(h.points.size());
                std::vector<Vec3f> uvw(h.points.size());
                LocateCounters batch;
                if (const TwoLevelGrid* g = s.grid(st))
                    locate_batch(g->view(), s.mesh.view(), h.points, cells, batch, 2, {}, uvw);
                else
                    locate_batch(s.bvh(st)->view(), s.mesh.view(), h.points, cells, batch, 2, {}, uvw);
                std::size_t batch_mismatch = 0;
                for (std::size_t i = 0; i < cells.size(); ++i)
                    if (cells[i] != gpu[i].cell || (cells[i] != kNoCell && !same_bits(uvw[i], gpu[i].uvw))) ++batch_mismatch;
                CHECK(batch_mismatch == 0);
                CHECK(batch.cells_tested == m.cpu.cells_tested);
            }
        }
    }
    CHECK(outside_box > 0);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

}  // namespace

TEST_CASE("gpu two-float: wall points in double give the CPU's cell, uvw and counters bit for bit, every "
          "structure, coherent and not") {
    check_wall_points_bit_for_bit(wall_two_float());
}

TEST_CASE("gpu two-float: with only the cells float32 loses and their neighbours in double (double_cells), the "
          "wall gives the CPU's cell, uvw and counters bit for bit, and its known-answer points are all found") {
    const test::PartScene& s = wall_auto();
    const CellMeshView stored = s.mesh.view();
    std::size_t in_double = 0;
    for (std::size_t c = 0; c < stored.hexes.size(); ++c) in_double += stored.cell_in_double(c);
    REQUIRE(in_double > 0);
    REQUIRE(in_double < stored.hexes.size());
    check_wall_points_bit_for_bit(s);
    // Known-answer points, found in their own cell or one that holds them by the double predicate.
    const KnownPoints known = known_answer_points(stored, 30000, 77u);
    VulkanContext context(test::validated());
    GpuRenderer renderer(context);
    for (StructureKind st : {StructureKind::cyl_bvh, StructureKind::cyl_grid}) {
        const std::vector<GpuLocateResult> gpu = renderer.locate(s.upload(context, st), known.points);
        std::size_t missed = 0, in_float = 0;
        for (std::size_t i = 0; i < known.points.size(); ++i) {
            const std::uint32_t cell = gpu[i].cell;
            in_float += cell != kNoCell && !stored.cell_in_double(cell);
            if (cell == known.cells[i]) continue;
            if (cell != kNoCell && locate_in_hex<double>(stored_corners(stored, cell), known.exact[i]).inside) continue;
            ++missed;
        }
        std::cout << "wall auto " << structure_name(st) << ": " << in_double << " of " << stored.hexes.size()
                  << " cells in double; " << known.points.size() << " known-answer points, " << missed << " missed, "
                  << in_float << " found in float cells\n";
        INFO(structure_name(st));
        CHECK(missed == 0);
        CHECK(in_float > 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE("gpu two-float: 10^6 points of known wall cells are all found in a cell that holds them, and "
          "float32 storage of the same wall misses some") {
    // 10^6 through the cylindrical BVH, the first 10^5 of them through the Cartesian grid and
    // through the float32 storage.
    constexpr std::size_t kPoints = 1000000, kFewer = 100000;
    const test::PartScene& two_float = wall_two_float();
    const test::PartScene& float32 = wall_float32();
    const CellMeshView stored = two_float.mesh.view();
    const KnownPoints known = known_answer_points(stored, kPoints, 2024u);
    VulkanContext context(test::validated());
    GpuRenderer renderer(context);
    // A found cell holds the point when it is the point's own or the double predicate on its stored
    // corners (hi + lo, the wall as the mesh gave it) accepts the point.
    const auto misses = [&](const std::vector<GpuLocateResult>& gpu) {
        std::size_t missed = 0;
        for (std::size_t i = 0; i < gpu.size(); ++i) {
            const std::uint32_t cell = gpu[i].cell;
            if (cell == known.cells[i]) continue;
            if (cell != kNoCell && locate_in_hex<double>(stored_corners(stored, cell), known.exact[i]).inside) continue;
            ++missed;
        }
        return missed;
    };
    for (StructureKind st : {StructureKind::cyl_bvh, StructureKind::cart_grid}) {
        const GpuScene scene_two_float = two_float.upload(context, st);
        const GpuScene scene_float32 = float32.upload(context, st);
        REQUIRE(scene_two_float.two_float());
        REQUIRE_FALSE(scene_float32.two_float());
        const std::span<const SplitPoint> all(known.points);
        const std::span<const SplitPoint> points = st == StructureKind::cyl_bvh ? all : all.first(kFewer);
        const auto t0 = Clock::now();
        const std::vector<GpuLocateResult> a = renderer.locate(scene_two_float, points);
        const auto t1 = Clock::now();
        const std::vector<GpuLocateResult> b = renderer.locate(scene_float32, all.first(kFewer));
        const auto t2 = Clock::now();
        REQUIRE(a.size() == points.size());
        const std::size_t missed_two_float = misses(a), missed_float32 = misses(b);
        std::size_t own = 0;
        for (std::size_t i = 0; i < a.size(); ++i) own += a[i].cell == known.cells[i] ? 1 : 0;
        std::cout << "wall " << structure_name(st) << ": two-float " << a.size() << " known-answer points, "
                  << missed_two_float << " missed (" << own << " in their own cell), "
                  << std::chrono::duration<double>(t1 - t0).count() << " s; float32 " << kFewer << " points, "
                  << missed_float32 << " missed, " << std::chrono::duration<double>(t2 - t1).count() << " s ("
                  << context.info().summary() << ")\n";
        INFO(structure_name(st));
        CHECK(missed_two_float == 0);
        CHECK(missed_float32 > 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

namespace {

// Rays along the axis through the middle of a wall cell's chord, 4 µm across: a ray whose (x, y)
// lies in the wall's 1.8 µm stays in it from top to bottom.
Camera wall_camera() {
    const Vec3d centre = column_point(wall_two_float().mesh.view(), kSectorCells / 2, 0, 0.5, 0.0, 0.5);
    const double distance = 0.01;
    const double fov = 2 * std::atan(2e-6 / distance) * 180 / std::numbers::pi;
    const double r = std::hypot(centre.x, centre.y);
    return camera_look_at(centre + Vec3d{0, 0, kHeight + distance}, centre, {centre.x / r, centre.y / r, 0}, fov);
}

// The CPU float path of a two-float render: the sample located as the shader does (float sample,
// cells tested in double on hi + lo) and interpolated with the predicate's own (u, v, w); the
// gradient from the hi corners, as the shader takes it.
SampleFunction wall_sampler(const test::PartScene& s, StructureKind st) {
    return [&s, st](const Vec3d& pd, SampleCounters& counters) -> std::optional<double> {
        const Vec3f p{static_cast<float>(pd.x), static_cast<float>(pd.y), static_cast<float>(pd.z)};
        LocateCounters c;
        Vec3f uvw{};
        const std::uint32_t cell = s.grid(st) ? locate(s.grid(st)->view(), s.mesh.view(), p, c, &uvw)
                                              : locate(s.bvh(st)->view(), s.mesh.view(), p, c, &uvw);
        counters.hint = cell;
        counters.add(c);
        if (cell == kNoCell) return std::nullopt;
        if (counters.gradient_wanted) {
            const Vec3f g = trilinear_gradient(s.corners(cell), s.values(cell),
                                               Vec3f{std::clamp(uvw.x, 0.0f, 1.0f), std::clamp(uvw.y, 0.0f, 1.0f),
                                                     std::clamp(uvw.z, 0.0f, 1.0f)});
            counters.gradient = {g.x, g.y, g.z};
        }
        return interpolate_trilinear(s.values(cell), uvw);
    };
}

GpuRenderConfig wall_config(std::uint32_t side) {
    GpuRenderConfig c;
    c.settings.width = side;
    c.settings.height = side;
    c.settings.step = kHeight / 200;
    return c;
}

}  // namespace

TEST_CASE_METHOD(test::GpuDevice, "gpu two-float: the wall renders as the CPU float path renders it, counters "
                                  "exactly") {
    const test::PartScene& s = wall_two_float();
    const GpuRenderConfig config = wall_config(32);
    for (StructureKind st : {StructureKind::cyl_bvh, StructureKind::cart_grid}) {
        const GpuScene scene = s.upload(context, st);
        const RenderResult g = renderer.render(scene, wall_camera(), s.tf, config);
        RenderStats cpu_stats;
        const Image c = render_cpu(wall_camera(), s.bounds, s.tf, wall_sampler(s, st),
                                   {config.settings, 2, RenderPrecision::kFloat}, &cpu_stats);
        const test::ImageDiff d = test::compare(g.image, c);
        std::cout << "wall two-float " << structure_name(st) << ": GPU vs CPU float rmse " << d.rmse << " max "
                  << d.max_abs << ", mean alpha " << d.mean_alpha << ", samples found " << g.stats.frame.samples_found
                  << "\n";
        INFO(structure_name(st));
        CHECK(d.mean_alpha > 0.05);
        CHECK(d.rmse <= 1e-4);
        CHECK(d.max_abs <= 1e-2);
        test::check_same_work(g.stats.frame, cpu_stats);
        CHECK(g.stats.rays_cut_short == 0);
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE("gpu two-float: a device without shaderFloat64 refuses the archive in one line, and bad residuals are "
          "refused before the device sees them") {
    const test::PartScene& s = wall_two_float();
    VulkanContext::Config no_float64 = test::validated();
    no_float64.float64 = false;
    {
        VulkanContext context(no_float64);
        CHECK_FALSE(context.has_float64());
        try {
            (void)s.upload(context, StructureKind::cyl_bvh);
            FAIL("a two-float mesh was uploaded to a device without shaderFloat64");
        } catch (const InputError& e) {
            const std::string what = e.what();
            CHECK(what.find("shaderFloat64") != std::string::npos);
            CHECK(what.find("--device cpu") != std::string::npos);
            CHECK(what.find('\n') == std::string::npos);
        }
        // A float32 archive still renders there, with the module that has no double in it.
        const test::PartScene& f = wall_float32();
        GpuRenderer renderer(context);
        const RenderResult r = renderer.render(f.upload(context, StructureKind::cyl_bvh), wall_camera(), f.tf, wall_config(8));
        CHECK(r.stats.rays_cut_short == 0);
        CYLACC_REQUIRE_VALIDATION_SILENT(context);
    }
    VulkanContext context(test::validated());
    CellMeshView hostile = s.mesh.view();
    hostile.residuals = hostile.residuals.first(hostile.residuals.size() - 1);
    CHECK_THROWS_WITH(GpuScene::upload(context, hostile, s.field, s.cylindrical_bvh.view(), {}),
                      Catch::Contains("position residuals for"));
}

TEST_CASE("gpu two-float: a baked two-float archive is refused by a device without shaderFloat64 in one line naming "
          "it, and goes up with its residuals on one with it") {
    HexMesh mesh = wall_sector_mesh();
    const std::size_t vertices = mesh.vertices.size();
    mesh.fields.push_back(Field{.name = "f", .frame_count = 1, .read = [vertices](std::size_t, std::span<float> out) {
                                    for (std::size_t v = 0; v < vertices; ++v) out[v] = static_cast<float>(v % 25);
                                }});
    BakeConfig config;
    config.structures = {StructureKind::cyl_bvh};
    config.positions = PositionStorage::kTwoFloat;
    BakeOptions options;
    options.input_text = "wall";
    options.progress = false;
    options.threads = 2;
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("cylacc-gpu-two-float-" + std::to_string(::getpid()) + ".cylacc");
    bake_archive(mesh, config, options, path);
    {
        const SceneArchive archive = SceneArchive::open(path);
        REQUIRE(archive.mesh().two_float());
        const AabbD bounds = wall_two_float().bounds;
        VulkanContext::Config no_float64 = test::validated();
        no_float64.float64 = false;
        RenderContext refusing(archive, no_float64);
        try {
            (void)refusing.scene(StructureKind::cyl_bvh, "f", 0, bounds);
            FAIL("a two-float archive went up to a device without shaderFloat64");
        } catch (const InputError& e) {
            const std::string what = e.what();
            std::cout << "without shaderFloat64: " << what << "\n";
            CHECK(what.find(path.string()) != std::string::npos);
            CHECK(what.find("needs a GPU with 64-bit floats (shaderFloat64); render it with --device cpu") !=
                  std::string::npos);
            CHECK(what.find('\n') == std::string::npos);
        }
        CHECK(refusing.uploads() == 0);
        RenderContext context(archive, test::validated());
        const GpuScene& scene = context.scene(StructureKind::cyl_bvh, "f", 0, bounds);
        CHECK(scene.two_float());
        CHECK(scene.load_summary().find("position residuals") != std::string::npos);
        CYLACC_REQUIRE_VALIDATION_SILENT(context.vulkan());
    }
    std::filesystem::remove(path);
}
