// Rotational periodicity (format/geometry/periodic_fold.h): an N-fold sector baked once answers
// for the whole wheel. The reference is the wheel this test builds itself, copying the sector N
// times in double (vertices turned about the axis, vectors turned with them, scalars copied) and
// baking it whole: the folded sector must render the same images, on the CPU and on the Vulkan
// device, locate as the wheel's oracles say, and take about 1/N of its bytes. Sectors: the
// synthetic rotor and diffuser passages (blade-following periodic boundaries, θ extents of
// several periods) and the OpenFOAM mixer (a 90° sector written by foamToVTK).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "format/archive/scene_archive.h"
#include "format/common/error.h"
#include "format/geometry/locate.h"
#include "preprocess/bake/archive_baker.h"
#include "preprocess/cli/mesh_input.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/periodic/periodicity_check.h"
#include "preprocess/validate/archive_validator.h"
#include "runtime/render/gpu_renderer.h"
#include "runtime/render/render_job.h"
#include "tests/bake/bake_test_support.h"
#include "tests/format/archive_samples.h"
#include "tests/render_gpu/gpu_scenes.h"
#include "tests/runtime/validated_context.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The sector copied `copies` times about the world z axis in double: copy k's vertices turned by
// k·2π/N, its cells the sector's with indices shifted by k·V, a 3-vector field's values turned
// with them, every other field copied. Copies do not share vertices, as a viewer's copies do not.
HexMesh replicate_in_double(const HexMesh& sector, std::uint32_t copies) {
    HexMesh wheel;
    wheel.name = sector.name + "-wheel";
    wheel.frame_times = sector.frame_times;
    const std::size_t v_count = sector.vertices.size(), c_count = sector.hexes.size();
    for (std::uint32_t k = 0; k < copies; ++k) {
        const double a = kTwoPi * k / copies, c = std::cos(a), s = std::sin(a);
        for (const Vec3d& v : sector.vertices) wheel.vertices.push_back({c * v.x - s * v.y, s * v.x + c * v.y, v.z});
        for (Hex h : sector.hexes) {
            for (std::uint32_t& i : h) i += static_cast<std::uint32_t>(k * v_count);
            wheel.hexes.push_back(h);
        }
    }
    for (const Field& f : sector.fields) {
        Field copy = f;
        copy.read = [f, copies, v_count, c_count](std::size_t frame, std::span<float> out) {
            const std::vector<float> one = f.frame(frame, v_count, c_count);
            for (std::uint32_t k = 0; k < copies; ++k) {
                const double a = kTwoPi * k / copies, c = std::cos(a), s = std::sin(a);
                float* to = out.data() + k * one.size();
                for (std::size_t i = 0; i < one.size(); ++i) to[i] = one[i];
                if (f.components != 3) continue;
                for (std::size_t i = 0; i < one.size(); i += 3) {
                    to[i] = static_cast<float>(c * one[i] - s * one[i + 1]);
                    to[i + 1] = static_cast<float>(s * one[i] + c * one[i + 1]);
                }
            }
        };
        wheel.fields.push_back(copy);
    }
    return wheel;
}

const HexMesh& passage(const std::string& part) {
    static std::map<std::string, HexMesh> cache;
    auto it = cache.find(part);
    if (it == cache.end()) {
        InputOptions options;
        options.synthetic_frames = 1;
        it = cache.emplace(part, load_input(parse_input_spec("synthetic:" + part + ":0.01"), options)).first;
    }
    return it->second;
}

const HexMesh& mixer() {
    static const HexMesh mesh = read_mesh(std::string(CYLACC_SOURCE_DIR) + "/tests/mesh/data/openfoam_mixer.vtu");
    return mesh;
}

struct Pair {
    std::filesystem::path folded, wheel;
    std::uint32_t copies = 1;
};

// The sector baked folded (`periodic`: N, or kPeriodicAuto for a declared one) and its wheel
// replicated in double baked whole in the folded archive's axis frame, so that both archives
// see the same rays and samples.
Pair bake_pair(const std::string& name, const HexMesh& sector, std::uint32_t periodic, std::uint32_t copies) {
    Pair p;
    p.copies = copies;
    p.folded = test_dir() / (name + "-folded.cylacc");
    p.wheel = test_dir() / (name + "-wheel.cylacc");
    if (!std::filesystem::exists(p.wheel)) {
        BakeConfig folded;
        folded.periodic = periodic;
        const BakeReport r = bake_archive(sector, folded, quiet_options(), p.folded);
        REQUIRE(r.periodic);
        BakeConfig whole;
        whole.periodic = kPeriodicNone;
        whole.axis = SceneArchive::open(p.folded).mesh().frame;
        bake_archive(replicate_in_double(sector, copies), whole, quiet_options(), p.wheel);
    }
    return p;
}

RenderOutcome render(const std::filesystem::path& path, RenderDevice device, const std::string& field,
                     std::optional<std::pair<double, double>> range) {
    const SceneArchive archive = SceneArchive::open(path);
    double r_max = 0, h_lo = 1e30, h_hi = -1e30;
    for (const Vec3f& q : archive.mesh().positions) {
        r_max = std::max(r_max, std::hypot(double(q.x), double(q.y)));
        h_lo = std::min(h_lo, double(q.z));
        h_hi = std::max(h_hi, double(q.z));
    }
    RenderRequest request;
    request.device = device;
    request.field = field;
    request.range = range;
    request.settings.width = request.settings.height = 72;
    request.settings.step = request.settings.reference_step = r_max / 120;
    request.camera.target = Vec3d{0, 0, 0.5 * (h_lo + h_hi)};
    request.camera.azimuth_deg = 30;
    request.camera.elevation_deg = 40;
    request.camera.distance = 3.5 * r_max;
    return render_archive(archive, request);
}

// The folded and the replicated archive's images of `field`, RMSE over RGBA.
void check_same_images(const Pair& pair, const std::string& field) {
    for (RenderDevice device : {RenderDevice::cpu, RenderDevice::gpu}) {
        const RenderOutcome folded = render(pair.folded, device, field, std::nullopt);
        const RenderOutcome wheel = render(pair.wheel, device, field, folded.range);
        const ImageDiff d = compare(folded.result.image, wheel.result.image);
        INFO(field << " on " << (device == RenderDevice::cpu ? "the CPU" : folded.result.device) << ": RMSE " << d.rmse
                   << ", largest difference " << d.max_abs << ", mean alpha " << d.mean_alpha);
        CHECK(d.mean_alpha > 0.05);  // there was something to compare
        CHECK(d.rmse <= 1e-6);
        CHECK(folded.result.stats.frame.samples_found == wheel.result.stats.frame.samples_found);
    }
}

}  // namespace

TEST_CASE("the folded rotor passage renders the image of the wheel replicated from it, CPU and Vulkan") {
    const Pair pair = bake_pair("rotor-passage", passage("rotor-passage"), kPeriodicAuto, 7);
    check_same_images(pair, "pressure");
}

TEST_CASE("the folded diffuser passage renders the image of the wheel replicated from it, CPU and Vulkan") {
    const Pair pair = bake_pair("diffuser-passage", passage("diffuser-passage"), kPeriodicAuto, 12);
    check_same_images(pair, "velocity");
}

TEST_CASE("the OpenFOAM mixer's 90° sector folded by --periodic 4 renders its wheel's images, a cell vector's "
          "world component turned with each copy") {
    const Pair pair = bake_pair("mixer", mixer(), 4, 4);
    check_same_images(pair, "p");
    check_same_images(pair, "Urel:x");
    check_same_images(pair, "Urel:tangential");
}

TEST_CASE("a folded archive takes at most 1/N + 5% of its replicated wheel's bytes") {
    for (const Pair& pair : {bake_pair("rotor-passage", passage("rotor-passage"), kPeriodicAuto, 7),
                             bake_pair("diffuser-passage", passage("diffuser-passage"), kPeriodicAuto, 12),
                             bake_pair("mixer", mixer(), 4, 4)}) {
        const double folded = double(std::filesystem::file_size(pair.folded));
        const double wheel = double(std::filesystem::file_size(pair.wheel));
        INFO(pair.folded.filename() << ": " << folded << " bytes against " << wheel << ", share " << folded / wheel);
        CHECK(folded <= (1.0 / pair.copies + 0.05) * wheel);
    }
}

TEST_CASE("location through the folded structures agrees with the replicated wheel's oracles, seams included") {
    for (const Pair& pair : {bake_pair("rotor-passage", passage("rotor-passage"), kPeriodicAuto, 7),
                             bake_pair("mixer", mixer(), 4, 4)}) {
        ValidateConfig options;
        options.oracle_points = 30000;
        const ValidateResult result = validate_scene_archive(pair.folded, options);
        INFO(result.report.to_text());
        CHECK(result.report.ok());
        CHECK_FALSE(result.report.has("O001"));
        CHECK_FALSE(result.report.has("O003"));
        const nlohmann::json& oracle = result.details.at("oracle");
        CHECK(oracle.at("periodic_wheel").at("copies") == pair.copies);
        CHECK(oracle.at("periodic_wheel").at("cells") == pair.copies * SceneArchive::open(pair.folded).cell_count());
        for (const nlohmann::json& s : oracle.at("structures")) {
            CHECK(s.at("agreement") == 1.0);
            // misses are excused only within the copies' rounding, a few nanometres
            CHECK(s.at("excused").at("max_wheel_seam_distance_m").get<double>() <=
                  oracle.at("periodic_wheel").at("miss_allowance_m").get<double>());
            CHECK(oracle.at("periodic_wheel").at("miss_allowance_m").get<double>() < 1e-7);
        }
    }
}

TEST_CASE("points found through the fold lie in the replicated wheel's cell (copy, sector cell) by the double "
          "predicate, and every copy is reached") {
    const Pair pair = bake_pair("mixer", mixer(), 4, 4);
    const SceneArchive folded = SceneArchive::open(pair.folded);
    const HexMesh wheel = replicate_in_double(mixer(), 4);
    const AxisFrame frame = folded.mesh().frame;
    const std::size_t sector_cells = folded.cell_count();
    // Cell centroids of the wheel (in the folded archive's frame), nudged: inside their cell.
    std::vector<Vec3f> points;
    std::vector<std::size_t> expected;
    for (std::size_t c = 0; c < wheel.hexes.size(); c += 7) {
        Vec3d centre{0, 0, 0};
        for (std::uint32_t v : wheel.hexes[c]) centre += 0.125 * frame.to_local(wheel.vertices[v]);
        points.push_back({float(centre.x), float(centre.y), float(centre.z)});
        expected.push_back(c);
    }
    std::vector<std::uint32_t> cells(points.size()), copies(points.size());
    LocateCounters counters;
    locate_batch(*folded.bvh(StructureKind::cyl_bvh), folded.mesh(), points, std::span(cells), counters, 2,
                 folded.cell_neighbours(), {}, folded.periodic_turns(), std::span(copies));
    std::array<std::size_t, 4> per_copy{};
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        REQUIRE(cells[i] != kNoCell);
        // The folded answer names wheel cell copy·M + cell: it must contain the point in double.
        const std::size_t named = copies[i] * sector_cells + cells[i];
        std::array<Vec3d, 8> corners;
        for (int k = 0; k < 8; ++k) corners[k] = frame.to_local(wheel.vertices[wheel.hexes[named][k]]);
        const HexLocation<double> loc = locate_in_hex(corners, Vec3d{points[i].x, points[i].y, points[i].z});
        if (!loc.inside) ++wrong;
        ++per_copy.at(copies[i]);
        if (named != expected[i]) INFO("point " << i << " named wheel cell " << named << ", made in " << expected[i]);
    }
    CHECK(wrong == 0);
    for (std::size_t n : per_copy) CHECK(n > points.size() / 8);
    CHECK(counters.found == points.size());
}

TEST_CASE("a periodicity the mesh contradicts is refused with one line naming the mesh and the problem") {
    const auto refused = [](const HexMesh& mesh, std::uint32_t n, const std::string& says) {
        BakeConfig config;
        config.periodic = n;
        const auto out = test_dir() / "refused.cylacc";
        std::filesystem::remove(out);
        INFO("--periodic " << n);
        CHECK_THROWS_WITH(bake_archive(mesh, config, quiet_options(), out), Catch::Contains(says));
        CHECK_FALSE(std::filesystem::exists(out));
    };
    refused(mixer(), 3, "less than 360°/3 = 120°: 3 copies would leave gaps");
    refused(mixer(), 5, "no boundary face lands on another when turned by 360°/5 = 72°");
    refused(mixer(), 8, "the periodic boundaries do not match");
    // A whole wheel has nothing to fold.
    refused(replicate_in_double(mixer(), 4), 4, "covers the whole circle");
    // One periodic side pushed 0.1 mm off: the sides no longer match under the turn.
    HexMesh bent = mixer();
    for (Vec3d& v : bent.vertices) {
        const double theta = std::atan2(v.y, v.x);
        if (std::abs(theta - std::numbers::pi / 2) < 1e-6 && std::hypot(v.x, v.y) > 0.05) v.z += 1e-4;
    }
    refused(bent, 4, "the periodic boundaries do not match");
    const PeriodicityCheck check = check_periodicity(bent, AxisFrame{}, 4);
    CHECK(check.worst_mismatch == Approx(1e-4).epsilon(0.01));
}

TEST_CASE("a synthetic passage declares its periodicity and folds without --periodic, and --periodic none bakes "
          "it as a sector") {
    const HexMesh& rotor = passage("rotor-passage");
    CHECK(declared_periodic_copies(rotor, AxisFrame{}) == 7);
    CHECK(declared_periodic_copies(passage("diffuser-passage"), AxisFrame{}) == 12);
    const PeriodicityCheck check = check_periodicity(rotor, AxisFrame{}, 7);
    INFO(check.summary());
    CHECK(check.ok());
    CHECK(check.face_pairs > 0);
    CHECK(check.extent > 3 * kTwoPi / 7);  // the blade wraps: more than three periods
    CHECK(check.reach == 2);
    BakeConfig none;
    none.periodic = kPeriodicNone;
    const auto out = test_dir() / "rotor-passage-none.cylacc";
    bake_archive(rotor, none, quiet_options(), out);
    CHECK(SceneArchive::open(out).periodic_turns().empty());
}

TEST_CASE("GPU location folds as the CPU does: the same cell and copy for every point") {
    const Pair pair = bake_pair("rotor-passage", passage("rotor-passage"), kPeriodicAuto, 7);
    const SceneArchive archive = SceneArchive::open(pair.folded);
    const std::span<const PeriodicTurn> turns = archive.periodic_turns();
    REQUIRE(turns.size() == 7);
    // Points over the wheel's box, a third of them outside every copy.
    const AabbD box = part_bounds(archive);
    std::vector<Vec3f> points;
    std::uint64_t state = 12345;
    const auto next = [&] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return double(state >> 11) * 0x1p-53;
    };
    for (int i = 0; i < 20000; ++i)
        points.push_back({float(box.lo.x + next() * (box.hi.x - box.lo.x)), float(box.lo.y + next() * (box.hi.y - box.lo.y)),
                          float(box.lo.z + next() * (box.hi.z - box.lo.z))});
    VulkanContext context(validated());
    GpuRenderer renderer(context);
    for (StructureKind kind : archive.structures()) {
        GpuScene::Config config;
        config.periodic_turns = turns;
        const SampledField field = sample_field(archive, archive.field("pressure"), resolve_field_spec(archive, "pressure"),
                                                0, Interpolation::kTrilinear);
        const GpuScene scene = archive.grid(kind)
                                   ? GpuScene::upload(context, archive.mesh(), field.values(), *archive.grid(kind), config)
                                   : GpuScene::upload(context, archive.mesh(), field.values(), *archive.bvh(kind), config);
        const std::vector<GpuLocateResult> gpu = renderer.locate(scene, points);
        std::size_t found = 0, differ = 0, retried = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            LocateCounters c;
            const PeriodicCell cpu = archive.grid(kind)
                                         ? locate_periodic(*archive.grid(kind), archive.mesh(), turns, {}, points[i], {}, c)
                                         : locate_periodic(*archive.bvh(kind), archive.mesh(), turns, {}, points[i], {}, c);
            if (gpu[i].cell != cpu.cell || (cpu.cell != kNoCell && gpu[i].copy != cpu.copy) ||
                gpu[i].cells_tested != c.cells_tested || gpu[i].fold_retries != c.fold_retries)
                ++differ;
            found += cpu.cell != kNoCell ? 1 : 0;
            retried += c.fold_retries != 0 ? 1 : 0;
        }
        INFO(structure_name(kind) << ": " << found << " of " << points.size() << " found, " << retried << " retried");
        CHECK(differ == 0);
        CHECK(found > points.size() / 4);
        CHECK(retried > 0);
    }
}
