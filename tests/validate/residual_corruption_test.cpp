// Damage to a two-float archive's position_residuals section (format/geometry/cell_mesh.h): a
// residual count that differs from the positions', a NaN, an infinity, a residual of one whole
// float32 spacing, and residuals beside periodic_turns. Each is refused by the reader with one
// line and reported by the validator with K065, so the double predicate never reads a corner
// beyond the section or away from its float32 position; the untouched archive passes every pass.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "format/archive/archive_reader.h"
#include "format/archive/archive_writer.h"
#include "format/archive/scene_archive.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/validate/archive_validator.h"
#include "tests/bake/bake_test_support.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

// The small inlet part baked with two-float positions (asked for: float32 resolves it), cyl-bvh.
std::filesystem::path two_float_path() {
    BakeConfig config;
    config.positions = PositionStorage::kTwoFloat;
    config.structures = {StructureKind::cyl_bvh};
    return baked("two-float-inlet", config);
}
const std::vector<std::byte>& two_float() {
    static const std::vector<std::byte> bytes = read_bytes(two_float_path());
    return bytes;
}

struct Sections {
    std::span<const Vec3f> positions;
    std::span<Vec3f> residuals;
    std::size_t residual_index = 0;
};

Sections sections_of(std::vector<std::byte>& file) {
    const Archive a = Archive::from_bytes(file, "two-float");
    const auto p = a.find(SectionKind::kPositions);
    const auto r = a.find(SectionKind::kPositionResiduals);
    REQUIRE(p);
    REQUIRE(r);
    const archive::SectionEntry& pe = a.sections()[*p];
    const archive::SectionEntry& re = a.sections()[*r];
    return {{reinterpret_cast<const Vec3f*>(file.data() + pe.offset), pe.count},
            {reinterpret_cast<Vec3f*>(file.data() + re.offset), re.count},
            *r};
}

// The reader refuses `file` with one line carrying K065 and `says`; the validator reports K065,
// its message carrying `says` too, and fails the archive.
void check_refused(const std::vector<std::byte>& file, const std::string& says) {
    INFO(says);
    try {
        (void)SceneArchive::from_bytes(file, "damaged");
        FAIL("the reader opened the damaged archive");
    } catch (const std::exception& e) {
        const std::string line = e.what();
        INFO("the reader says: " << line);
        CHECK(line.find("K065") != std::string::npos);
        CHECK(line.find(says) != std::string::npos);
        CHECK(line.find('\n') == std::string::npos);
    }
    const auto path = test_dir() / "damaged-residuals.cylacc";
    write_bytes(path, file);
    const ValidateResult result = validate_scene_archive(path);
    CHECK_FALSE(result.ok());
    REQUIRE(result.report.has("K065"));
    for (const Finding& f : result.report.findings())
        if (f.code == "K065") CHECK(f.message.find(says) != std::string::npos);
}

// Damages one residual of vertex `v` (coordinate k), reseals and checks.
void check_damage(std::size_t v, int k, const std::function<float(float hi)>& residual, const std::string& says) {
    std::vector<std::byte> file = two_float();
    const Sections s = sections_of(file);
    REQUIRE(v < s.residuals.size());
    s.residuals[v][k] = residual(s.positions[v][k]);
    reseal(file);
    check_refused(file, says);
}

// The float32 spacing at |hi|: what separates hi from the next float away from zero.
float spacing(float hi) {
    const float h = std::fabs(hi);
    return std::nextafter(h, std::numeric_limits<float>::infinity()) - h;
}

// The residual section's entry claims `count` records: fewer (the rest zeroed into padding) or
// more (the padding's zeros taken as records).
std::vector<std::byte> with_residual_count(std::uint64_t count) {
    std::vector<std::byte> file = two_float();
    const std::size_t r = sections_of(file).residual_index;
    archive::SectionEntry e = entry_of(file, r);
    const std::uint64_t bytes = count * sizeof(Vec3f);
    REQUIRE(bytes <= (e.stored_size + archive::kAlignment - 1) / archive::kAlignment * archive::kAlignment);
    if (bytes < e.stored_size)
        std::fill(file.begin() + std::ptrdiff_t(e.offset + bytes), file.begin() + std::ptrdiff_t(e.offset + e.stored_size),
                  std::byte{0});
    e.count = count;
    e.uncompressed_size = e.stored_size = bytes;
    set_entry(file, r, e);
    reseal(file);
    return file;
}

// `file` written again, every section copied but its position_residuals, and `residuals` added
// as that section: a writer's file, whatever its records.
std::vector<std::byte> with_residuals(const std::vector<std::byte>& file, std::span<const Vec3f> residuals) {
    const Archive a = Archive::from_bytes(file, "archive");
    ArchiveWriter w(a.frame());
    std::vector<std::vector<std::byte>> decoded;
    for (std::size_t i = 0; i < a.sections().size(); ++i) decoded.push_back(a.load(i));
    for (std::size_t i = 0; i < a.sections().size(); ++i) {
        const archive::SectionEntry& e = a.sections()[i];
        if (e.kind == std::uint32_t(SectionKind::kPositionResiduals)) continue;
        w.add_raw({.kind = e.kind, .element_type = archive::ElementType(e.element_type), .stride = e.stride,
                   .count = e.count, .codec = archive::Codec(e.codec), .flags = e.flags, .frame_id = e.frame_id,
                   .field_id = e.field_id},
                  decoded[i]);
    }
    w.add(SectionKind::kPositionResiduals, residuals);
    return w.to_bytes();
}

}  // namespace

TEST_CASE("an untouched two-float archive passes every pass, exact and oracle included") {
    std::vector<std::byte> file = two_float();
    const Sections s = sections_of(file);
    REQUIRE(s.residuals.size() == s.positions.size());
    CHECK(std::any_of(s.residuals.begin(), s.residuals.end(), [](Vec3f lo) { return !(lo == Vec3f{}); }));
    const SceneArchive scene = SceneArchive::from_bytes(file, "pristine");
    CHECK(scene.mesh().two_float());
    ValidateConfig config;
    config.exact = true;
    config.oracle_points = 20000;
    const ValidateResult result = validate_scene_archive(two_float_path(), config);
    INFO(result.to_text());
    CHECK(result.report.count(Severity::kError) == 0);
    CHECK(result.ok());
}

TEST_CASE("a position_residuals section of the wrong count is K065") {
    std::vector<std::byte> file = two_float();
    const std::uint64_t vertices = sections_of(file).positions.size();
    check_refused(with_residual_count(vertices - 1), std::to_string(vertices - 1) + " residuals for " +
                                                         std::to_string(vertices) + " positions");
    check_refused(with_residual_count(vertices + 1), std::to_string(vertices + 1) + " residuals for " +
                                                         std::to_string(vertices) + " positions");
    check_refused(with_residuals(two_float(), {}), "0 residuals for " + std::to_string(vertices) + " positions");
}

TEST_CASE("a residual that is not finite is K065, naming the vertex") {
    check_damage(17, 1, [](float) { return std::numeric_limits<float>::quiet_NaN(); }, "vertex 17 has residual");
    check_damage(40, 2, [](float) { return std::numeric_limits<float>::infinity(); }, "vertex 40 has residual inf");
    check_damage(41, 0, [](float) { return -std::numeric_limits<float>::infinity(); }, "vertex 41 has residual -inf");
}

TEST_CASE("a residual of one float32 spacing is K065 while half a spacing is accepted") {
    check_damage(23, 0, [](float hi) { return spacing(hi); }, "vertex 23 has residual");
    // The message gives the residual and the bound with every digit a float needs.
    check_damage(23, 0, [](float) { return std::ldexp(1.0f, -29); }, "vertex 23 has residual 1.86264515e-09 on coordinate 0, beyond");
    check_damage(23, 2, [](float hi) { return -spacing(hi); }, "vertex 23 has residual");
    // The float just above half a spacing, the smallest residual the bound refuses.
    check_damage(5, 1, [](float hi) { return std::nextafter(spacing(hi) / 2, 1.0f); }, "vertex 5 has residual");
    // Half a spacing still rounds to hi: the reader accepts it (the geometry has changed, which
    // the validator's recomputed bounds may notice, but the residual is well formed).
    std::vector<std::byte> file = two_float();
    const Sections s = sections_of(file);
    s.residuals[23][0] = spacing(s.positions[23][0]) / 2;
    reseal(file);
    CHECK_NOTHROW(SceneArchive::from_bytes(file, "half a spacing"));
}

TEST_CASE("position_residuals beside periodic_turns is K065") {
    // A periodic sector, every section copied, with residuals of zero added: each is well formed
    // alone, but a fold turns points in float32.
    const HexMesh mixer = read_mesh(std::string(CYLACC_SOURCE_DIR) + "/tests/mesh/data/openfoam_mixer.vtu");
    BakeConfig config;
    config.periodic = 4;
    config.structures = {StructureKind::cyl_bvh};
    const std::vector<std::byte> folded = read_bytes(baked("periodic-mixer-for-residuals", config, mixer));
    CHECK_NOTHROW(SceneArchive::from_bytes(folded, "pristine"));
    const Archive a = Archive::from_bytes(folded, "folded");
    const std::vector<Vec3f> zeros(a.sections()[*a.find(SectionKind::kPositions)].count, Vec3f{});
    check_refused(with_residuals(folded, zeros), "two-float positions in a periodic archive");
}
