#pragma once
// Real archives for the format tests, written by ArchiveWriter, and the tools to damage them:
// field mutations at known offsets and `reseal`, which recomputes every checksum after a
// mutation so that a test reaches the specific check behind the one that would fire first.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "format/archive/archive_layout.h"
#include "format/archive/archive_writer.h"
#include "format/geometry/cell_bounds.h"
#include "format/archive/checksum.h"
#include "format/geometry/hex.h"
#include "format/geometry/vec3.h"

namespace cylacc::test {

// The element data of a small archive: a 2×1×1 block of hexes and two fields over 3 frames.
struct SampleData {
    std::vector<Vec3f> positions;
    std::vector<Hex> hexes;
    std::vector<AabbF> aabbs;
    std::vector<float> pressure[3];
    std::string metadata = R"({"cells": 2, "vertices": 12, "axis": "0,0,0,0,0,1"})";
    std::string bake = R"({"tool_version": "0.1.0", "input": "synthetic", "parameters": {}})";

    SampleData() {
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 3; ++i)
                    positions.push_back({1.0f + float(i), float(j) - 0.5f, float(k)});
        auto v = [](int i, int j, int k) { return std::uint32_t(i + 3 * j + 6 * k); };
        for (int i = 0; i < 2; ++i) {
            hexes.push_back({v(i, 0, 0), v(i + 1, 0, 0), v(i + 1, 1, 0), v(i, 1, 0), v(i, 0, 1), v(i + 1, 0, 1),
                             v(i + 1, 1, 1), v(i, 1, 1)});
            aabbs.push_back({{1.0f + float(i), -0.5f, 0.0f}, {2.0f + float(i), 0.5f, 1.0f}});
        }
        for (int f = 0; f < 3; ++f)
            for (std::size_t p = 0; p < positions.size(); ++p) pressure[f].push_back(float(f) * 100.0f + float(p));
    }

    // positions, hexes, cell_aabbs, metadata (zstd), field_values × 3 (frame 2 cold), bake_metadata.
    ArchiveWriter writer() const {
        ArchiveWriter w(AxisFrame{{10.0, -2.0, 0.5}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}});
        w.add(SectionKind::kPositions, std::span(positions));
        w.add(SectionKind::kHexes, std::span(hexes));
        w.add(SectionKind::kCellAabbs, std::span(aabbs));
        w.add(SectionKind::kMetadata, std::span(metadata.data(), metadata.size()));
        for (std::uint32_t f = 0; f < 3; ++f)
            w.add(SectionKind::kFieldValues, std::span(pressure[f]), {.frame_id = f, .field_id = 0, .cold = f == 2});
        w.add(SectionKind::kBakeMetadata, std::span(bake.data(), bake.size()));
        return w;
    }
    std::vector<std::byte> bytes() const { return writer().to_bytes(); }
};

template <class T>
void poke(std::vector<std::byte>& file, std::uint64_t offset, T value) {
    std::memcpy(file.data() + offset, &value, sizeof value);
}
template <class T>
T peek(const std::vector<std::byte>& file, std::uint64_t offset) {
    T value;
    std::memcpy(&value, file.data() + offset, sizeof value);
    return value;
}

inline archive::ArchiveHeader header_of(const std::vector<std::byte>& file) {
    return peek<archive::ArchiveHeader>(file, 0);
}
inline std::uint64_t entry_at(std::size_t i) { return archive::kTableOffset + i * archive::kEntrySize; }
inline archive::SectionEntry entry_of(const std::vector<std::byte>& file, std::size_t i) {
    return peek<archive::SectionEntry>(file, entry_at(i));
}
inline void set_entry(std::vector<std::byte>& file, std::size_t i, const archive::SectionEntry& e) {
    poke(file, entry_at(i), e);
}

// What `reseal` recomputes: a forger who fixes every checksum, or only the outer ones, so that a
// test can aim at one checksum behind the others.
enum class Reseal { kAll, kTableAndHeader, kHeader };

// Recomputes the section checksums (for sections inside the file), the table checksum and the
// header checksum, as far as `what` says.
inline void reseal(std::vector<std::byte>& file, Reseal what = Reseal::kAll) {
    auto h = header_of(file);
    const std::span<const std::byte> all(file);
    const std::uint64_t entry_size = archive::kEntrySize;
    for (std::size_t i = 0; what == Reseal::kAll && i < h.section_count && entry_at(i) + entry_size <= file.size(); ++i) {
        auto e = entry_of(file, i);
        if (e.offset <= file.size() && e.stored_size <= file.size() - e.offset)
            e.checksum = checksum64(all.subspan(e.offset, e.stored_size));
        set_entry(file, i, e);
    }
    const std::uint64_t table = std::uint64_t{h.section_count} * entry_size;
    if (what != Reseal::kHeader && archive::kTableOffset + table <= file.size())
        h.table_checksum = checksum64(all.subspan(archive::kTableOffset, table));
    h.header_checksum = checksum64(std::as_bytes(std::span(&h, 1)).first(archive::kHeaderChecksumOffset));
    poke(file, 0, h);
}

}  // namespace cylacc::test
