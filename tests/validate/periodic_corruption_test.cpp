// Damage to a periodic archive's periodic_turns section (format/geometry/periodic_fold.h): a turn off
// by one ulp, a reach out of range or too short for the stored sector, a reserved word set. Each
// is refused by the reader and reported by the validator with K064, so no fold ever turns a
// sample by a wrong angle or stops short of the sector.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "format/archive/archive_reader.h"
#include "format/archive/scene_archive.h"
#include "preprocess/mesh/mesh_reader.h"
#include "preprocess/validate/archive_validator.h"
#include "tests/bake/bake_test_support.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

// `mesh` baked folded (`periodic` N, or kPeriodicAuto for the one it declares), cyl-bvh only.
std::vector<std::byte> folded(const std::string& name, const HexMesh& mesh, std::uint32_t periodic) {
    BakeConfig config;
    config.periodic = periodic;
    config.structures = {StructureKind::cyl_bvh};
    return read_bytes(baked(name, config, mesh));
}

// Damages the periodic_turns section of `pristine`, reseals it, and checks reader and validator.
void check_damage(const std::vector<std::byte>& pristine, const std::function<void(std::span<PeriodicTurn>)>& damage,
                  const std::string& says) {
    std::vector<std::byte> file = pristine;
    const Archive a = Archive::from_bytes(file, "folded");
    const auto s = a.find(SectionKind::kPeriodicTurns);
    REQUIRE(s);
    damage({reinterpret_cast<PeriodicTurn*>(file.data() + a.sections()[*s].offset), a.sections()[*s].count});
    reseal(file);
    INFO(says);
    CHECK_THROWS_WITH(SceneArchive::from_bytes(file, "damaged"), Catch::Contains("K064") && Catch::Contains(says));
    const auto path = test_dir() / "damaged-periodic.cylacc";
    write_bytes(path, file);
    const ValidateResult result = validate_scene_archive(path);
    CHECK(result.report.has("K064"));
    CHECK_FALSE(result.report.ok());
}

}  // namespace

TEST_CASE("a damaged periodic_turns section is refused by the reader and the validator: K064") {
    const HexMesh mixer = read_mesh(std::string(CYLACC_SOURCE_DIR) + "/tests/mesh/data/openfoam_mixer.vtu");
    const std::vector<std::byte> mixer4 = folded("periodic-mixer", mixer, 4);
    CHECK_NOTHROW(SceneArchive::from_bytes(mixer4, "pristine"));
    check_damage(mixer4, [](auto t) { t[1].cos_turn = std::nextafter(t[1].cos_turn, 1.0f); }, "copy 1 turns by");
    check_damage(mixer4, [](auto t) { t[2].sin_turn = 0.5f - t[2].sin_turn; }, "copy 2 turns by");
    check_damage(mixer4, [](auto t) { for (PeriodicTurn& x : t) x.reach = 0; }, "reach 0");
    check_damage(mixer4, [](auto t) { for (PeriodicTurn& x : t) x.reach = 99; }, "reach 99");
    check_damage(mixer4, [](auto t) { t[3].reserved = 1; }, "copy 3 turns by");
    // The rotor passage spans 3.75 periods and needs reach 2: with 1 the fold would miss its ends.
    const std::vector<std::byte> passage = folded("periodic-passage", small_part("synthetic:rotor-passage:0.003"),
                                                  kPeriodicAuto);
    check_damage(passage, [](auto t) { for (PeriodicTurn& x : t) x.reach = 1; }, "beyond the fold's reach");
}

TEST_CASE("a periodic_turns section of one copy is K064") {
    const HexMesh mixer = read_mesh(std::string(CYLACC_SOURCE_DIR) + "/tests/mesh/data/openfoam_mixer.vtu");
    std::vector<std::byte> file = folded("periodic-mixer", mixer, 4);
    const Archive a = Archive::from_bytes(file, "folded");
    const auto s = a.find(SectionKind::kPeriodicTurns);
    REQUIRE(s);
    // The entry claims one record (the others zeroed into padding): one copy is no periodicity.
    archive::SectionEntry e = entry_of(file, *s);
    std::fill(file.begin() + std::ptrdiff_t(e.offset + sizeof(PeriodicTurn)),
              file.begin() + std::ptrdiff_t(e.offset + e.stored_size), std::byte{0});
    e.count = 1;
    e.uncompressed_size = e.stored_size = sizeof(PeriodicTurn);
    set_entry(file, *s, e);
    reseal(file);
    CHECK_THROWS_WITH(SceneArchive::from_bytes(file, "damaged"), Catch::Contains("K064") && Catch::Contains("1 copies"));
}
