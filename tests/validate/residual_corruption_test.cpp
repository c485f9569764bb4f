// Damage to a two-float archive's position_residuals section (format/geometry/cell_mesh.h): a
// residual count that differs from the positions', a NaN, an infinity, a residual of one whole
// float32 spacing, and residuals beside periodic_turns. Each is refused by the reader with one
// line and reported by the validator with K065, so the double predicate never reads a corner
// beyond the section or away from its float32 position; the untouched archive passes every pass.
// And damage to its double_cells section (the cells located in double, --positions auto): a
// word count that is not the cells', a bit past the last cell, a cell located in float with a
// nonzero residual at a corner, and the set without residuals, each K066.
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
#include "tests/bounds/wall_sector.h"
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

// The records of `file`'s section of kind `kind`, writable in place (the sections are stored raw).
template <class T>
std::span<T> records_of(std::vector<std::byte>& file, SectionKind kind) {
    const Archive a = Archive::from_bytes(file, "archive");
    const auto i = a.find(kind);
    REQUIRE(i);
    const archive::SectionEntry& e = a.sections()[*i];
    return {reinterpret_cast<T*>(file.data() + e.offset), e.count};
}

struct Sections {
    std::span<const Vec3f> positions;
    std::span<Vec3f> residuals;
};

Sections sections_of(std::vector<std::byte>& file) {
    return {records_of<const Vec3f>(file, SectionKind::kPositions), records_of<Vec3f>(file, SectionKind::kPositionResiduals)};
}

// The reader refuses `file` with one line carrying `code` and `says`; the validator reports
// `code`, its message carrying `says` too, and fails the archive.
void check_refused(const std::vector<std::byte>& file, const std::string& says, const std::string& code = "K065") {
    INFO(code << " " << says);
    try {
        (void)SceneArchive::from_bytes(file, "damaged");
        FAIL("the reader opened the damaged archive");
    } catch (const std::exception& e) {
        const std::string line = e.what();
        INFO("the reader says: " << line);
        CHECK(line.find(code) != std::string::npos);
        CHECK(line.find(says) != std::string::npos);
        CHECK(line.find('\n') == std::string::npos);
    }
    const auto path = test_dir() / "damaged-residuals.cylacc";
    write_bytes(path, file);
    const ValidateResult result = validate_scene_archive(path);
    CHECK_FALSE(result.ok());
    REQUIRE(result.report.has(code));
    for (const Finding& f : result.report.findings())
        if (f.code == code) CHECK(f.message.find(says) != std::string::npos);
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

// The entry of `file`'s section of kind `kind` claims `count` records: fewer (the rest zeroed
// into padding) or more (the padding's zeros taken as records).
std::vector<std::byte> with_record_count(std::vector<std::byte> file, SectionKind kind, std::uint64_t count) {
    const auto r = Archive::from_bytes(file, "archive").find(kind);
    REQUIRE(r);
    archive::SectionEntry e = entry_of(file, *r);
    const std::uint64_t bytes = count * e.stride;
    REQUIRE(bytes <= (e.stored_size + archive::kAlignment - 1) / archive::kAlignment * archive::kAlignment);
    if (bytes < e.stored_size)
        std::fill(file.begin() + std::ptrdiff_t(e.offset + bytes), file.begin() + std::ptrdiff_t(e.offset + e.stored_size),
                  std::byte{0});
    e.count = count;
    e.uncompressed_size = e.stored_size = bytes;
    set_entry(file, *r, e);
    reseal(file);
    return file;
}
std::vector<std::byte> with_residual_count(std::uint64_t count) {
    return with_record_count(two_float(), SectionKind::kPositionResiduals, count);
}

// `file` written again, every section copied but those of kind `dropped`, then `add` given the
// writer: a writer's file, whatever its records.
std::vector<std::byte> rewritten(const std::vector<std::byte>& file, SectionKind dropped,
                                 const std::function<void(ArchiveWriter&)>& add = {}) {
    const Archive a = Archive::from_bytes(file, "archive");
    ArchiveWriter w(a.frame());
    std::vector<std::vector<std::byte>> decoded;
    for (std::size_t i = 0; i < a.sections().size(); ++i) decoded.push_back(a.load(i));
    for (std::size_t i = 0; i < a.sections().size(); ++i) {
        const archive::SectionEntry& e = a.sections()[i];
        if (e.kind == std::uint32_t(dropped)) continue;
        w.add_raw({.kind = e.kind, .element_type = archive::ElementType(e.element_type), .stride = e.stride,
                   .count = e.count, .codec = archive::Codec(e.codec), .flags = e.flags, .frame_id = e.frame_id,
                   .field_id = e.field_id},
                  decoded[i]);
    }
    if (add) add(w);
    return w.to_bytes();
}

// `file` with `residuals` as its position_residuals section.
std::vector<std::byte> with_residuals(const std::vector<std::byte>& file, std::span<const Vec3f> residuals) {
    return rewritten(file, SectionKind::kPositionResiduals,
                     [&](ArchiveWriter& w) { w.add(SectionKind::kPositionResiduals, residuals); });
}

// The wall sector of tests/bounds/wall_sector.h (first layers of 1e-7 m) less its last five cells,
// so that they do not fill the set's last word, baked as --positions auto chooses: two-float
// positions, and double_cells naming the cells float32 loses and their neighbours.
std::filesystem::path auto_wall_path() {
    HexMesh wall = test::wall_sector_mesh(1e-7);
    wall.hexes.resize(wall.hexes.size() - 5);
    BakeConfig config;
    config.structures = {StructureKind::cyl_bvh};
    return baked("auto-wall", config, wall);
}
const std::vector<std::byte>& auto_wall() {
    static const std::vector<std::byte> bytes = read_bytes(auto_wall_path());
    return bytes;
}

// The writable views of an archive's mesh and its set of cells in double.
struct DoubleCells {
    std::span<const Hex> hexes;
    std::span<Vec3f> residuals;
    std::span<std::uint32_t> words;
    bool has(std::size_t c) const { return cell_bit(words, c); }
};

DoubleCells double_cells_of(std::vector<std::byte>& file) {
    return {records_of<const Hex>(file, SectionKind::kHexes), records_of<Vec3f>(file, SectionKind::kPositionResiduals),
            records_of<std::uint32_t>(file, SectionKind::kDoubleCells)};
}

// The validator's every pass, exact bounds and oracles included, finds no error in `path`.
void check_passes_every_pass(const std::filesystem::path& path) {
    ValidateConfig config;
    config.exact = true;
    config.oracle_points = 20000;
    const ValidateResult result = validate_scene_archive(path, config);
    INFO(result.to_text());
    CHECK(result.report.count(Severity::kError) == 0);
    CHECK(result.ok());
}

}  // namespace

TEST_CASE("an untouched two-float archive passes every pass, exact and oracle included") {
    std::vector<std::byte> file = two_float();
    const Sections s = sections_of(file);
    REQUIRE(s.residuals.size() == s.positions.size());
    CHECK(std::any_of(s.residuals.begin(), s.residuals.end(), [](Vec3f lo) { return !(lo == Vec3f{}); }));
    const SceneArchive scene = SceneArchive::from_bytes(file, "pristine");
    CHECK(scene.mesh().two_float());
    check_passes_every_pass(two_float_path());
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

TEST_CASE("an untouched archive with double_cells passes every pass, and its float cells have zero residuals") {
    std::vector<std::byte> file = auto_wall();
    const DoubleCells d = double_cells_of(file);
    const std::size_t cells = d.hexes.size();
    REQUIRE(cells % 32 != 0);
    REQUIRE(d.words.size() == (cells + 31) / 32);
    std::size_t in_double = 0, float_corners_with_residuals = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        in_double += d.has(c);
        if (!d.has(c))
            for (std::uint32_t v : d.hexes[c]) float_corners_with_residuals += !(d.residuals[v] == Vec3f{});
    }
    CHECK(in_double > 0);
    CHECK(in_double < cells);
    CHECK(float_corners_with_residuals == 0);
    const SceneArchive scene = SceneArchive::from_bytes(file, "pristine");
    CHECK(scene.mesh().double_cells.size() == d.words.size());
    check_passes_every_pass(auto_wall_path());
}

TEST_CASE("a double_cells section of the wrong word count is K066") {
    std::vector<std::byte> file = auto_wall();
    const std::size_t words = double_cells_of(file).words.size(), cells = double_cells_of(file).hexes.size();
    const auto says = [&](std::size_t count) {
        return std::to_string(count) + " words for " + std::to_string(cells) + " cells, which need " +
               std::to_string(words);
    };
    for (const std::size_t count : {words - 1, words + 1})
        check_refused(with_record_count(auto_wall(), SectionKind::kDoubleCells, count), says(count), "K066");
    const auto empty = [](ArchiveWriter& w) { w.add(SectionKind::kDoubleCells, std::span<const std::uint32_t>{}); };
    check_refused(rewritten(auto_wall(), SectionKind::kDoubleCells, empty), says(0), "K066");
}

TEST_CASE("a double_cells bit past the last cell is K066") {
    std::vector<std::byte> file = auto_wall();
    const DoubleCells d = double_cells_of(file);
    d.words.back() |= 1u << 31;
    reseal(file);
    check_refused(file, "bits set past the last cell, " + std::to_string(d.hexes.size() - 1), "K066");
}

TEST_CASE("a cell located in float with a nonzero residual at a corner is K066, naming the cell and the vertex") {
    {  // A cell taken out of the set: its corners keep their residuals.
        std::vector<std::byte> file = auto_wall();
        const DoubleCells d = double_cells_of(file);
        std::size_t cell = 0;
        std::uint32_t vertex = 0;
        const auto has_residual = [&](std::uint32_t v) { return !(d.residuals[v] == Vec3f{}); };
        while (cell < d.hexes.size() && !(d.has(cell) && std::any_of(d.hexes[cell].begin(), d.hexes[cell].end(), has_residual)))
            ++cell;
        REQUIRE(cell < d.hexes.size());
        vertex = *std::find_if(d.hexes[cell].begin(), d.hexes[cell].end(), has_residual);
        d.words[cell / 32] &= ~(1u << (cell % 32));
        reseal(file);
        check_refused(file, "cell " + std::to_string(cell) + " is located in float but its vertex " +
                                std::to_string(vertex) + " has a nonzero residual", "K066");
    }
    {  // A float cell's corner given a residual, well formed by itself (a quarter spacing, K065 passes).
        std::vector<std::byte> file = auto_wall();
        const DoubleCells d = double_cells_of(file);
        const Sections s = sections_of(file);
        std::size_t cell = 0;
        while (cell < d.hexes.size() && d.has(cell)) ++cell;
        REQUIRE(cell < d.hexes.size());
        const std::uint32_t vertex = d.hexes[cell][0];
        d.residuals[vertex].x = spacing(s.positions[vertex].x) / 4;
        reseal(file);
        check_refused(file, "cell " + std::to_string(cell) + " is located in float but its vertex " +
                                std::to_string(vertex) + " has a nonzero residual", "K066");
    }
}

TEST_CASE("double_cells without position_residuals is K066") {
    check_refused(rewritten(auto_wall(), SectionKind::kPositionResiduals), "double cells without position residuals",
                  "K066");
}
