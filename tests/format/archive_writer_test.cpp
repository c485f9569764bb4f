// Pins format/archive/archive_writer.*: the layout rules of schemas/ARCHIVE.md, checked on the bytes
// the writer produces (not through the reader), and the round trip through the reader.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>
#include <zstd.h>

#include "format/archive/archive_reader.h"
#include "format/archive/archive_writer.h"
#include "format/common/error.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;
using cylacc::test::SampleData;

namespace {

std::vector<std::byte> as_vector(std::span<const std::byte> s) { return {s.begin(), s.end()}; }

template <class T>
std::vector<std::byte> bytes_of(const std::vector<T>& v) { return as_vector(std::as_bytes(std::span(v))); }

}  // namespace

TEST_CASE("writer lays sections out on 4096-byte boundaries without holes") {
    const SampleData data;
    const auto file = data.bytes();
    const auto h = test::header_of(file);
    REQUIRE(std::memcmp(h.magic.data(), "\x89" "CYL\r\n\x1a\n", 8) == 0);
    CHECK(h.file_size == file.size());
    CHECK(file.size() % 4096 == 0);
    REQUIRE(h.section_count == 8);
    std::uint64_t previous_end = 256 + 8 * 96;
    for (std::size_t i = 0; i < h.section_count; ++i) {
        const auto e = test::entry_of(file, i);
        INFO("section " << i);
        CHECK(e.offset % 4096 == 0);
        CHECK(e.offset == (previous_end + 4095) / 4096 * 4096);
        for (std::uint64_t b = previous_end; b < e.offset; ++b) REQUIRE(file[b] == std::byte{0});
        previous_end = e.offset + e.stored_size;
    }
    CHECK(file.size() == (previous_end + 4095) / 4096 * 4096);
}

TEST_CASE("writer compresses cold sections into one zstd frame with its content size") {
    const SampleData data;
    const auto file = data.bytes();
    const auto e = test::entry_of(file, 3);  // metadata
    REQUIRE(e.kind == static_cast<std::uint32_t>(SectionKind::kMetadata));
    CHECK(e.codec == static_cast<std::uint8_t>(archive::Codec::kZstd));
    CHECK((e.flags & archive::kSectionGpuBindable) == 0);
    CHECK(e.uncompressed_size == data.metadata.size());
    CHECK(ZSTD_getFrameContentSize(file.data() + e.offset, e.stored_size) == data.metadata.size());
    CHECK(ZSTD_findFrameCompressedSize(file.data() + e.offset, e.stored_size) == e.stored_size);
    const auto gpu = test::entry_of(file, 0);  // positions
    CHECK(gpu.codec == static_cast<std::uint8_t>(archive::Codec::kNone));
    CHECK((gpu.flags & archive::kSectionGpuBindable) != 0);
    CHECK((gpu.flags & archive::kSectionRequired) != 0);
}

TEST_CASE("writer refuses elements that do not fit the kind") {
    ArchiveWriter w(AxisFrame{});
    const std::vector<std::uint32_t> wrong(6, 0u);
    CHECK_THROWS_AS(w.add(SectionKind::kPositions, std::span(wrong)), std::invalid_argument);
    const std::vector<float> values(4, 1.0f);
    CHECK_THROWS_AS(w.add(SectionKind::kPositions, std::span(values)), std::invalid_argument);
    CHECK_THROWS_AS(w.add(SectionKind::kHexes, std::span(values), {.frame_id = 1}), std::invalid_argument);
}

TEST_CASE("round trip gives back every section's bytes and metadata") {
    const SampleData data;
    const auto dir = std::filesystem::temp_directory_path() / ("cylacc-archive-rt-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto path = dir / "sample.cylacc";
    const ArchiveWriter writer = data.writer();
    writer.write(path);
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        CHECK(entry.path().filename() == "sample.cylacc");  // no temporary left behind

    const Archive archive = Archive::open(path);
    CHECK(archive.frame() == AxisFrame{{10.0, -2.0, 0.5}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}});
    REQUIRE(archive.sections().size() == 8);
    const auto expected = writer.entries();
    for (std::size_t i = 0; i < expected.size(); ++i) CHECK(archive.sections()[i] == expected[i]);
    archive.verify();

    const auto pos = archive.view<Vec3f>(*archive.find(SectionKind::kPositions));
    CHECK(std::vector<Vec3f>(pos.begin(), pos.end()) == data.positions);
    const auto hexes = archive.view<Hex>(*archive.find(SectionKind::kHexes));
    CHECK(std::vector<Hex>(hexes.begin(), hexes.end()) == data.hexes);
    const auto boxes = archive.view<AabbF>(*archive.find(SectionKind::kCellAabbs));
    CHECK(std::vector<AabbF>(boxes.begin(), boxes.end()) == data.aabbs);
    for (std::uint32_t f = 0; f < 3; ++f) {
        const auto index = archive.find(SectionKind::kFieldValues, f, 0);
        REQUIRE(index);
        CHECK(archive.load(*index) == bytes_of(data.pressure[f]));
    }
    const auto cold = *archive.find(SectionKind::kFieldValues, 2, 0);
    CHECK_THROWS_AS(archive.view<float>(cold), InputError);  // compressed: not viewable in place
    const auto loaded = archive.load(cold);
    const auto values = archive.view<float>(cold, loaded);
    CHECK(std::vector<float>(values.begin(), values.end()) == data.pressure[2]);
    const auto meta = archive.load(*archive.find(SectionKind::kMetadata));
    CHECK(std::string(reinterpret_cast<const char*>(meta.data()), meta.size()) == data.metadata);
    const auto bake = archive.load(*archive.find(SectionKind::kBakeMetadata));
    CHECK(std::string(reinterpret_cast<const char*>(bake.data()), bake.size()) == data.bake);

    // The file on disk is the writer's image, byte for byte.
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> disk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto image = writer.to_bytes();
    REQUIRE(disk.size() == image.size());
    CHECK(std::memcmp(disk.data(), image.data(), image.size()) == 0);
    std::filesystem::remove_all(dir);
}

TEST_CASE("an archive without sections is one page and valid") {
    const auto file = ArchiveWriter(AxisFrame{}).to_bytes();
    CHECK(file.size() == 4096);
    const Archive archive = Archive::from_bytes(file, "empty");
    CHECK(archive.sections().empty());
    archive.verify();
}
