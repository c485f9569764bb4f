// Pins format/archive/archive_validate.* (and the reader that runs it) against hostile input: a
// corruption corpus made here from real archives. Every damaged file must be reported with its
// specific code and refused by the reader; nothing may crash or allocate from an unchecked value.
#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <random>

#include <zstd.h>

#include "format/archive/archive_codec.h"
#include "format/archive/archive_reader.h"
#include "format/archive/archive_validate.h"
#include "format/common/error.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;
using namespace cylacc::test;
using archive::ArchiveHeader;
using archive::SectionEntry;

namespace {

const std::vector<std::byte>& sample() {
    static const std::vector<std::byte> bytes = SampleData().bytes();
    return bytes;
}

// Section indices in SampleData::writer().
constexpr std::size_t kPositions = 0, kHexes = 1, kAabbs = 2, kMeta = 3, kField0 = 4, kField1 = 5, kColdField = 6, kBake = 7;

// Opens and fully verifies; returns the InputError message or "" if the reader accepted.
std::string reader_verdict(const std::vector<std::byte>& file, const ArchiveLimits& limits = {}) {
    try {
        const Archive archive = Archive::from_bytes(file, "corrupt.cylacc", limits);
        archive.verify();
        for (std::size_t i = 0; i < archive.sections().size(); ++i) archive.load(i);
        return {};
    } catch (const InputError& e) {
        return e.what();
    }
}

// The validator reports `code` (and the archive is invalid), and the reader refuses the file
// with the validator's first error.
void expect_refused(const std::vector<std::byte>& file, std::string_view code, const ArchiveLimits& limits = {}) {
    const ValidationReport report = validate_archive_bytes(file, "corrupt.cylacc", limits);
    INFO("expected " << code << "; report:\n" << report.to_text());
    CHECK(report.has(code));
    CHECK_FALSE(report.ok());
    const std::string verdict = reader_verdict(file, limits);
    INFO("reader: " << verdict);
    REQUIRE_FALSE(verdict.empty());
    CHECK(verdict.find(report.first_error()->code) != std::string::npos);
    CHECK(verdict.rfind("corrupt.cylacc: ", 0) == 0);
}

void expect_accepted(const std::vector<std::byte>& file, std::string_view note) {
    const ValidationReport report = validate_archive_bytes(file, "odd.cylacc");
    INFO(report.to_text());
    CHECK(report.ok());
    CHECK(report.has(note));
    CHECK(reader_verdict(file).empty());
}

template <class Edit>
std::vector<std::byte> with_header(Edit edit, Reseal reseal_what = Reseal::kAll) {
    auto file = sample();
    auto h = header_of(file);
    edit(h);
    poke(file, 0, h);
    reseal(file, reseal_what);
    return file;
}

template <class Edit>
std::vector<std::byte> with_entry(std::size_t index, Edit edit, Reseal reseal_what = Reseal::kAll) {
    auto file = sample();
    auto e = entry_of(file, index);
    edit(e);
    set_entry(file, index, e);
    reseal(file, reseal_what);
    return file;
}

// A sample whose cold section (bake_metadata, u8) stores `frame` as given, declared as
// `declared` uncompressed bytes.
std::vector<std::byte> with_zstd_payload(const std::vector<std::byte>& frame, std::uint64_t declared) {
    const SampleData data;
    ArchiveWriter w(AxisFrame{});
    w.add(SectionKind::kPositions, std::span(data.positions));
    SectionSpec spec;
    spec.kind = static_cast<std::uint32_t>(SectionKind::kBakeMetadata);
    spec.count = frame.size();
    w.add_raw(spec, frame);
    auto file = w.to_bytes();
    auto e = entry_of(file, 1);
    e.codec = static_cast<std::uint8_t>(archive::Codec::kZstd);
    e.count = declared;
    e.uncompressed_size = declared;
    set_entry(file, 1, e);
    reseal(file);
    return file;
}

// Rewrites the frame content size field of a single zstd frame (RFC 8878, 3.1.1.1), leaving the
// compressed blocks as they are: a frame that lies about its size.
void patch_content_size(std::vector<std::byte>& frame, std::uint64_t size) {
    const auto fhd = static_cast<unsigned>(frame.at(4));
    const unsigned fcs_flag = fhd >> 6, single = (fhd >> 5) & 1, dict_flag = fhd & 3;
    const std::size_t dict_size = dict_flag == 0 ? 0 : dict_flag == 1 ? 1 : dict_flag == 2 ? 2 : 4;
    const std::size_t fcs_size = fcs_flag == 0 ? single : fcs_flag == 1 ? 2 : fcs_flag == 2 ? 4 : 8;
    const std::size_t at = 5 + (single ? 0 : 1) + dict_size;
    const std::uint64_t stored = fcs_size == 2 ? size - 256 : size;
    REQUIRE(fcs_size >= 2);
    REQUIRE((fcs_size == 8 || stored < (std::uint64_t{1} << (8 * fcs_size))));
    std::memcpy(frame.data() + at, &stored, fcs_size);
}

}  // namespace

TEST_CASE("the sample archive is valid in every pass") {
    const ValidationReport report = validate_archive_bytes(sample(), "sample.cylacc");
    INFO(report.to_text());
    CHECK(report.ok());
    CHECK(report.findings().empty());
    CHECK(report.passes() == std::vector<std::string>{"container", "sections"});
}

TEST_CASE("damaged magic is refused: C001") {
    auto file = sample();
    file[0] = std::byte{0x09};  // high bit stripped
    expect_refused(file, "C001");
    CHECK(validate_archive_bytes(file, "x").findings().at(0).message.find("7-bit") != std::string::npos);
    // CR LF turned into LF by a text-mode copy: everything after moves down one byte.
    auto text = sample();
    text.erase(text.begin() + 4);
    expect_refused(text, "C001");
    CHECK(validate_archive_bytes(text, "x").findings().at(0).message.find("line-ending") != std::string::npos);
    expect_refused(std::vector<std::byte>(sample().begin(), sample().begin() + 7), "C006");
}

TEST_CASE("unsupported major version is refused before anything else: C002") {
    const auto file = with_header([](ArchiveHeader& h) { h.major = 2; }, Reseal::kHeader);
    expect_refused(file, "C002");
    CHECK(validate_archive_bytes(file, "x").findings().size() == 1);
}

TEST_CASE("every header field mutated is refused with its code") {
    struct Case {
        const char* what;
        std::function<void(ArchiveHeader&)> edit;
        const char* code;
    };
    const std::uint64_t size = sample().size();
    const std::vector<Case> cases = {
        {"unknown required feature", [](ArchiveHeader& h) { h.required_features = 1u << 5; }, "C003"},
        {"reserved0", [](ArchiveHeader& h) { h.reserved0 = 1; }, "C004"},
        {"reserved1", [](ArchiveHeader& h) { h.reserved1[40] = 1; }, "C004"},
        {"file size too large", [&](ArchiveHeader& h) { h.file_size = size + 4096; }, "C010"},
        {"file size too small", [&](ArchiveHeader& h) { h.file_size = size - 1; }, "C010"},
        {"table offset", [](ArchiveHeader& h) { h.section_table_offset = 512; }, "C020"},
        {"table offset huge", [](ArchiveHeader& h) { h.section_table_offset = ~std::uint64_t{0}; }, "C020"},
        {"entry size short", [](ArchiveHeader& h) { h.section_entry_size = 64; }, "C021"},
        {"entry size odd", [](ArchiveHeader& h) { h.section_entry_size = 97; }, "C021"},
        {"section count huge", [](ArchiveHeader& h) { h.section_count = 0xFFFFFFFFu; }, "C022"},
        {"section count past the file", [](ArchiveHeader& h) { h.section_count = 60000; }, "C023"},
        {"section count into padding", [](ArchiveHeader& h) { h.section_count = 9; }, "S005"},
        {"axis origin NaN", [](ArchiveHeader& h) { h.axis_origin[1] = std::nan(""); }, "C030"},
        {"axis e1 not unit", [](ArchiveHeader& h) { h.axis_e1 = {0, 2, 0}; }, "C030"},
        {"axis left-handed", [](ArchiveHeader& h) { h.axis_e3 = {0, 0, -1}; }, "C030"},
        {"axis not orthogonal", [](ArchiveHeader& h) { h.axis_e2 = {0, 1, 0}; }, "C030"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        expect_refused(with_header(c.edit), c.code);
        // Without the forger's reseal the header checksum catches it first.
        auto raw = sample();
        auto h = header_of(raw);
        c.edit(h);
        poke(raw, 0, h);
        expect_refused(raw, "C005");
    }
}

TEST_CASE("header and table checksum mismatches are refused: C005, C024") {
    auto header = sample();
    header[archive::kHeaderChecksumOffset] ^= std::byte{1};
    expect_refused(header, "C005");
    auto file = sample();
    file[archive::kTableOffset + 8] ^= std::byte{1};  // a stride byte; table checksum not recomputed
    reseal(file, Reseal::kHeader);
    expect_refused(file, "C024");
}

TEST_CASE("every table entry field mutated is refused with its code") {
    struct Case {
        const char* what;
        std::size_t index;
        std::function<void(SectionEntry&)> edit;
        const char* code;
    };
    const std::vector<Case> cases = {
        {"unknown required kind", kAabbs, [](SectionEntry& e) { e.kind = 0x7777; }, "S001"},
        {"unknown codec", kMeta, [](SectionEntry& e) { e.codec = 5; }, "S004"},
        {"unknown element type", kHexes, [](SectionEntry& e) { e.element_type = 9; }, "S005"},
        {"zero stride", kHexes, [](SectionEntry& e) { e.stride = 0; }, "S005"},
        {"stride not a multiple", kHexes, [](SectionEntry& e) { e.stride = 30; }, "S005"},
        {"count too large", kPositions, [](SectionEntry& e) { e.count += 1; }, "S006"},
        {"count × stride overflows", kPositions, [](SectionEntry& e) { e.count = ~std::uint64_t{0} / 4; }, "S006"},
        {"stored ≠ uncompressed", kPositions, [](SectionEntry& e) { e.stored_size += 4; }, "S006"},
        {"uncompressed size", kMeta, [](SectionEntry& e) { e.uncompressed_size += 1; }, "S006"},
        {"reserved0", kHexes, [](SectionEntry& e) { e.reserved0 = 3; }, "S011"},
        {"reserved1", kHexes, [](SectionEntry& e) { e.reserved1[31] = 1; }, "S011"},
        {"unknown flag", kHexes, [](SectionEntry& e) { e.flags |= 1u << 7; }, "S012"},
        {"GPU kind compressed", kPositions, [](SectionEntry& e) { e.codec = 1; }, "S013"},
        {"GPU kind not bindable", kHexes, [](SectionEntry& e) { e.flags &= ~archive::kSectionGpuBindable; }, "S013"},
        {"cold kind bindable", kMeta, [](SectionEntry& e) { e.flags |= archive::kSectionGpuBindable; }, "S013"},
        {"compressed field bindable", kColdField, [](SectionEntry& e) { e.flags |= archive::kSectionGpuBindable; }, "S013"},
        {"element type of the kind", kPositions, [](SectionEntry& e) { e.element_type = 2; }, "S014"},
        {"stride of the kind", kHexes, [](SectionEntry& e) { e.stride = 16; e.count *= 2; }, "S014"},
        {"duplicate field frame", kField1, [](SectionEntry& e) { e.frame_id = 0; }, "S015"},
        {"frame id on positions", kPositions, [](SectionEntry& e) { e.frame_id = 1; }, "S019"},
        {"field id on hexes", kHexes, [](SectionEntry& e) { e.field_id = 1; }, "S019"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        expect_refused(with_entry(c.index, c.edit), c.code);
        expect_refused(with_entry(c.index, c.edit, Reseal::kHeader), "C024");
    }
}

TEST_CASE("truncation at every section boundary and a few bytes off is refused") {
    const auto& full = sample();
    std::vector<std::uint64_t> cuts = {0, 1, 100, 255, 256, 300, 256 + 8 * 96 - 1};
    for (std::size_t i = 0; i < 8; ++i) {
        const auto e = entry_of(full, i);
        for (std::int64_t d : {-7, -1, 0, 1, 7}) {
            cuts.push_back(e.offset + static_cast<std::uint64_t>(d));
            cuts.push_back(e.offset + e.stored_size + static_cast<std::uint64_t>(d));
        }
    }
    for (std::uint64_t cut : cuts) {
        if (cut >= full.size()) continue;
        INFO("truncated to " << cut << " bytes");
        const std::vector<std::byte> file(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
        expect_refused(file, cut < 8 ? "C006" : cut < 256 ? "C006" : "C010");
    }
}

TEST_CASE("overlapping and out-of-file sections are refused: S007, S009, S010") {
    const std::uint64_t size = sample().size();
    const auto hexes = entry_of(sample(), kHexes);
    expect_refused(with_entry(kAabbs, [&](SectionEntry& e) { e.offset = hexes.offset; }), "S009");
    expect_refused(with_entry(kPositions, [](SectionEntry& e) { e.offset = 0; }), "S009");  // over the header
    expect_refused(with_entry(kAabbs, [&](SectionEntry& e) { e.offset += 4096; }), "S010");
    expect_refused(with_entry(kBake, [&](SectionEntry& e) { e.offset = size + 4096; }), "S007");
    expect_refused(with_entry(kMeta, [](SectionEntry& e) { e.stored_size = ~std::uint64_t{0} - 10; }), "S007");
    expect_refused(with_entry(kMeta, [](SectionEntry& e) { e.offset = ~std::uint64_t{0} - 4095; }), "S007");
    const auto report = validate_archive_bytes(
        with_entry(kAabbs, [&](SectionEntry& e) { e.stored_size = size; e.uncompressed_size = size; }), "x");
    const auto s007 = std::find_if(report.findings().begin(), report.findings().end(),
                                   [](const Finding& f) { return f.code == "S007"; });
    REQUIRE(s007 != report.findings().end());
    CHECK(s007->message == "section 2 (cell_aabbs): stored size " + std::to_string(size) +
                               " exceeds the file (ends at " + std::to_string(entry_of(sample(), kAabbs).offset + size) + " of " +
                               std::to_string(size) + " bytes)");
    CHECK(s007->section == std::uint64_t{kAabbs});
}

TEST_CASE("misaligned section offsets are refused: S008") {
    expect_refused(with_entry(kHexes, [](SectionEntry& e) { e.offset += 8; }), "S008");
    expect_refused(with_entry(kPositions, [](SectionEntry& e) { e.offset -= 4; }), "S008");
}

TEST_CASE("payload and padding damage is refused by the sections pass: S003, S018, C013") {
    for (std::size_t i : {kPositions, kHexes, kMeta, kColdField, kBake}) {
        INFO("section " << i);
        auto file = sample();
        const auto e = entry_of(file, i);
        file[e.offset + e.stored_size / 2] ^= std::byte{0x10};
        expect_refused(file, "S003");
        auto padded = sample();
        padded[e.offset + e.stored_size] = std::byte{1};
        expect_refused(padded, "S018");
    }
    auto file = sample();
    file[256 + 8 * 96 + 10] = std::byte{0xff};
    expect_refused(file, "C013");
}

TEST_CASE("bytes after the last section are refused: C012") {
    auto file = sample();
    file.resize(file.size() + 4096);
    auto h = header_of(file);
    h.file_size = file.size();
    poke(file, 0, h);
    reseal(file);
    expect_refused(file, "C012");
}

TEST_CASE("zstd section declared huge is refused before any allocation: S016") {
    const auto file = with_entry(kColdField, [](SectionEntry& e) {
        e.count = std::uint64_t{1} << 40;
        e.uncompressed_size = e.count * 4;
    });
    expect_refused(file, "S016");
    // A smaller cap moves the line: the same, valid file is refused under a 64-byte cap.
    expect_refused(sample(), "S016", ArchiveLimits{.max_uncompressed_bytes = 64});
}

TEST_CASE("zstd bomb declared small that expands huge is refused: S017") {
    const std::vector<std::byte> zeros(std::size_t{32} << 20);
    auto bomb = zstd_compress(zeros, 1);
    INFO("32 MiB of zeros compress to " << bomb.size() << " bytes");
    REQUIRE(bomb.size() < 4096);
    // The frame records its true size: refused before decoding.
    const auto honest = with_zstd_payload(bomb, 4096);
    expect_refused(honest, "S017");
    CHECK(reader_verdict(honest).find("records 33554432 bytes, the table declares 4096") != std::string::npos);
    // The frame lies about its size: decoding stops at the declared 4096 bytes.
    patch_content_size(bomb, 4096);
    REQUIRE(ZSTD_getFrameContentSize(bomb.data(), bomb.size()) == 4096);
    const auto lying = with_zstd_payload(bomb, 4096);
    expect_refused(lying, "S017");
    CHECK(reader_verdict(lying).find("decompression failed") != std::string::npos);
}

TEST_CASE("zstd frames without a content size, truncated or followed by bytes are refused: S017") {
    const std::string text(5000, 'x');
    const auto bytes = std::as_bytes(std::span(text));
    ZSTD_CCtx* cctx = ZSTD_createCCtx();
    ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 0);
    std::vector<std::byte> frame(ZSTD_compressBound(bytes.size()));
    frame.resize(ZSTD_compress2(cctx, frame.data(), frame.size(), bytes.data(), bytes.size()));
    ZSTD_freeCCtx(cctx);
    REQUIRE(ZSTD_getFrameContentSize(frame.data(), frame.size()) == ZSTD_CONTENTSIZE_UNKNOWN);
    expect_refused(with_zstd_payload(frame, text.size()), "S017");

    auto good = zstd_compress(bytes, 3);
    auto cut = good;
    cut.pop_back();
    expect_refused(with_zstd_payload(cut, text.size()), "S017");
    auto two = good;
    two.insert(two.end(), good.begin(), good.end());
    expect_refused(with_zstd_payload(two, text.size()), "S017");
    CHECK(reader_verdict(with_zstd_payload(good, text.size())).empty());  // the control
}

TEST_CASE("unknown required section kinds are refused: S001") {
    const auto file = with_entry(kField0, [](SectionEntry& e) { e.kind = 0x4000; e.flags |= archive::kSectionRequired; });
    expect_refused(file, "S001");
}

TEST_CASE("unknown optional section kinds and feature bits are accepted") {
    const auto file = with_entry(kMeta, [](SectionEntry& e) { e.kind = 0x4001; e.flags = 0; });
    expect_accepted(file, "S002");
    const Archive archive = Archive::from_bytes(file, "odd");
    CHECK(archive.find(SectionKind::kPositions) == std::size_t{kPositions});
    CHECK_FALSE(archive.find(SectionKind::kMetadata));
    expect_accepted(with_header([](ArchiveHeader& h) { h.optional_features = 1u << 9; }), "C007");
}

TEST_CASE("a newer minor version is read, its reserved bytes ignored") {
    auto file = with_header([](ArchiveHeader& h) {
        h.minor = archive::kMinorVersion + 1;
        h.reserved1[0] = 7;  // gained a meaning in that minor version
    });
    expect_accepted(file, "C008");
    auto entries = with_entry(kHexes, [](SectionEntry& e) { e.reserved1[3] = 1; });
    auto h = header_of(entries);
    h.minor = archive::kMinorVersion + 1;
    poke(entries, 0, h);
    reseal(entries);
    expect_accepted(entries, "C008");
}

TEST_CASE("random damage never crashes and the reader agrees with the validator") {
    // Single-byte damage over the header, the table and the first bytes of every section, with
    // and without resealing: the reader must accept exactly the files the container pass accepts.
    std::mt19937_64 rng(20261213);
    const auto& base = sample();
    std::vector<std::uint64_t> hot;
    for (std::uint64_t b = 0; b < 256 + 8 * 96; ++b) hot.push_back(b);
    for (std::size_t i = 0; i < 8; ++i)
        for (std::uint64_t b = 0; b < 16; ++b) hot.push_back(entry_of(base, i).offset + b);
    int refused = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        auto file = base;
        const std::uint64_t at = hot[rng() % hot.size()];
        file[at] ^= std::byte(static_cast<unsigned char>(1 + rng() % 255));
        if (trial % 2 == 0) reseal(file);
        const auto report = validate_archive_bytes(file, "x");
        const bool accepted = reader_verdict(file).empty();
        INFO("byte " << at << "\n" << report.to_text());
        REQUIRE(accepted == report.ok());
        refused += accepted ? 0 : 1;
    }
    CHECK(refused > 1500);  // unresealed damage is always caught by a checksum
}
