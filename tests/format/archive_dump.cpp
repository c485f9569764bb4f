// archive_dump DIR: writes sample archives into DIR and, beside each, what the C++ reader and
// validator make of it: the header, table and report (NAME.cylacc.json) and every record of
// every section (NAME.cylacc.records.json). tests/format/ksy_parse_test.py parses the same
// files with the parser generated from schemas/cylacc.ksy and compares the two.
// archive_dump --locate: the C++ locator's answers, for tests/format/spec_reader_test.py.
#include <zlib.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "format/archive/archive_reader.h"
#include "format/archive/archive_validate.h"
#include "format/archive/archive_writer.h"
#include "tests/format/archive_dump.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;

namespace {

nlohmann::json dump(const std::filesystem::path& path) {
    const Archive archive = Archive::open(path);
    const auto& h = archive.header();
    auto bytes = [](const auto& a) { return std::vector<int>(a.begin(), a.end()); };
    const nlohmann::json header = {
        {"magic", bytes(h.magic)}, {"major", h.major}, {"minor", h.minor}, {"section_entry_size", h.section_entry_size},
        {"required_features", h.required_features}, {"optional_features", h.optional_features},
        {"file_size", h.file_size}, {"section_table_offset", h.section_table_offset}, {"section_count", h.section_count},
        {"reserved0", h.reserved0}, {"axis_origin", h.axis_origin}, {"axis_e1", h.axis_e1}, {"axis_e2", h.axis_e2},
        {"axis_e3", h.axis_e3}, {"table_checksum", h.table_checksum}, {"reserved1", bytes(h.reserved1)},
        {"header_checksum", h.header_checksum}};
    nlohmann::json sections = nlohmann::json::array();
    for (std::size_t i = 0; i < archive.sections().size(); ++i) {
        const auto& e = archive.sections()[i];
        const auto body = archive.stored_bytes(i);
        // crc32 (zlib) is an independent digest Python computes from its own parse of the body.
        const auto crc = crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()));
        sections.push_back({{"kind", e.kind}, {"flags", e.flags}, {"codec", e.codec}, {"element_type", e.element_type},
                            {"stride", e.stride}, {"frame_id", e.frame_id}, {"field_id", e.field_id},
                            {"reserved0", e.reserved0}, {"count", e.count}, {"offset", e.offset},
                            {"stored_size", e.stored_size}, {"uncompressed_size", e.uncompressed_size},
                            {"checksum", e.checksum}, {"reserved1", bytes(e.reserved1)}, {"body_crc32", crc}});
    }
    return {{"header", header}, {"sections", sections}, {"report", validate_archive(path).to_json()}};
}

void write_dumps(const std::filesystem::path& path) {
    std::ofstream(path.string() + ".json") << dump(path).dump(1) << "\n";
    std::ofstream(path.string() + ".records.json") << test::archive_records(path).dump() << "\n";
}

void write_with_dump(const ArchiveWriter& writer, const std::filesystem::path& path) {
    writer.write(path);
    write_dumps(path);
}

}  // namespace

// archive_dump DIR [ARCHIVE...]: writes the sample archives into DIR, and the JSON dumps beside
// each of them and of every further ARCHIVE given (real baked archives, dumped in place).
// archive_dump --locate ARCHIVE POINTS OUT.json: locates the f32 triples of POINTS.
int main(int argc, char** argv) {
    const bool locate = argc == 5 && std::string(argv[1]) == "--locate";
    if (argc < 2 || (!locate && argv[1][0] == '-')) {
        std::fprintf(stderr, "usage: archive_dump DIR [ARCHIVE...] | archive_dump --locate ARCHIVE POINTS OUT.json\n");
        return 2;
    }
    try {
        if (locate) {
            std::ofstream(argv[4]) << test::locate_points(argv[2], argv[3]).dump() << "\n";
            return 0;
        }
        const std::filesystem::path dir = argv[1];
        std::filesystem::create_directories(dir);
        const test::SampleData data;
        write_with_dump(data.writer(), dir / "sample.cylacc");
        write_with_dump(ArchiveWriter(AxisFrame{}), dir / "empty.cylacc");

        // A tilted frame and a section of a kind this build does not know (optional: accepted).
        AxisFrame tilted;
        make_axis_frame({1e6, -3e5, 12.5}, {0.3, -0.4, 0.866}, tilted);
        ArchiveWriter odd(tilted);
        odd.add(SectionKind::kPositions, std::span(data.positions));
        const std::vector<std::uint64_t> future = {1, 2, 3, 0xFFFFFFFFFFFFFFFFull};
        SectionSpec spec;
        spec.kind = 0x7001;
        spec.element_type = archive::ElementType::kU64;
        spec.stride = 8;
        spec.count = future.size();
        spec.codec = archive::Codec::kZstd;
        spec.frame_id = 3;
        spec.field_id = 9;
        odd.add_raw(spec, std::as_bytes(std::span(future)));
        write_with_dump(odd, dir / "unknown_optional.cylacc");
        for (int i = 2; i < argc; ++i) write_dumps(argv[i]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "archive_dump: %s\n", e.what());
        return 1;
    }
    return 0;
}
