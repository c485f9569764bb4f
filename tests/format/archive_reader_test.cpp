// Pins format/archive/archive_reader.*: typed views check what they promise, and open touches only the
// header and the table.
#include <catch2/catch.hpp>

#include "format/archive/archive_reader.h"
#include "format/common/error.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;
using cylacc::test::SampleData;

TEST_CASE("view refuses a wrong element type or stride") {
    const auto file = SampleData().bytes();
    const Archive archive = Archive::from_bytes(file, "sample");
    const auto pos = *archive.find(SectionKind::kPositions);
    CHECK(archive.view<Vec3f>(pos).size() == 12);
    CHECK_THROWS_WITH(archive.view<float>(pos), Catch::Contains("stride is 12 bytes, the view's element is 4"));
    using U32x3 = std::array<std::uint32_t, 3>;
    CHECK_THROWS_WITH(archive.view<U32x3>(pos), Catch::Contains("element type is f32"));
    CHECK_THROWS_WITH(archive.view<Vec3f>(99), Catch::Contains("section 99 does not exist"));
}

TEST_CASE("view of a loaded buffer checks its size") {
    const auto file = SampleData().bytes();
    const Archive archive = Archive::from_bytes(file, "sample");
    const auto cold = *archive.find(SectionKind::kFieldValues, 2, 0);
    auto loaded = archive.load(cold);
    loaded.pop_back();
    CHECK_THROWS_WITH(archive.view<float>(cold, loaded), Catch::Contains("buffer holds"));
}

TEST_CASE("open does not read section payloads, verify_section does") {
    auto file = SampleData().bytes();
    const auto e = test::entry_of(file, 1);  // hexes
    file[e.offset + 5] ^= std::byte{0x40};
    const Archive archive = Archive::from_bytes(file, "damaged");  // header and table are intact
    CHECK_NOTHROW(archive.verify_section(0));
    CHECK_THROWS_WITH(archive.verify_section(1), Catch::Contains("S003") && Catch::Contains("section 1 (hexes)"));
    CHECK_THROWS_WITH(archive.load(1), Catch::Contains("S003"));
    CHECK_THROWS_AS(archive.verify(), InputError);
}

TEST_CASE("open names the path and the problem") {
    CHECK_THROWS_WITH(Archive::open("/nonexistent/x.cylacc"), Catch::StartsWith("/nonexistent/x.cylacc: cannot open"));
    const auto dir = std::filesystem::temp_directory_path();
    CHECK_THROWS_WITH(Archive::open(dir), Catch::Contains("not a regular file"));
}
