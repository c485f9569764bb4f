// archive_fuzz_seeds DIR: a seed corpus for archive_fuzz, real archives from the format tests'
// samples: the full sample, an empty archive, one with an unknown optional kind, and the sample
// with two-float positions (position_residuals, each a quarter of the float32 spacing at its
// position, so that mutations land on both sides of K065's half-spacing bound), and that sample
// with residuals at the first cell's corners only and double_cells naming the cells around them
// (K066: mutations flip bits in and out of the set).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "format/archive/archive_writer.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;

namespace {

struct Seed {
    std::string name;
    std::vector<std::byte> bytes;
};

std::vector<Vec3f> quarter_spacing_residuals(std::span<const Vec3f> positions) {
    std::vector<Vec3f> out;
    for (const Vec3f& p : positions) {
        Vec3f lo;
        for (int k = 0; k < 3; ++k) {
            const float h = std::fabs(p[k]);
            lo[k] = (std::nextafter(h, std::numeric_limits<float>::infinity()) - h) / 4;
        }
        out.push_back(lo);
    }
    return out;
}

std::vector<Seed> seeds() {
    const test::SampleData data;
    const std::vector<Vec3f> residuals = quarter_spacing_residuals(data.positions);
    ArchiveWriter two_float = data.writer();
    two_float.add(SectionKind::kPositionResiduals, std::span(residuals));
    // Residuals at the first cell's corners alone; in double, the cells that touch them.
    std::vector<Vec3f> first_cell_residuals(residuals.size(), Vec3f{});
    for (std::uint32_t v : data.hexes.front()) first_cell_residuals[v] = residuals[v];
    std::vector<std::uint32_t> in_double((data.hexes.size() + 31) / 32, 0u);
    for (std::size_t c = 0; c < data.hexes.size(); ++c)
        for (std::uint32_t v : data.hexes[c])
            if (!(first_cell_residuals[v] == Vec3f{})) in_double[c / 32] |= 1u << (c % 32);
    ArchiveWriter mixed = data.writer();
    mixed.add(SectionKind::kPositionResiduals, std::span<const Vec3f>(first_cell_residuals));
    mixed.add(SectionKind::kDoubleCells, std::span<const std::uint32_t>(in_double));
    ArchiveWriter odd(AxisFrame{});
    odd.add(SectionKind::kHexes, std::span(data.hexes));
    SectionSpec spec;
    spec.kind = 0x7001;
    spec.count = data.metadata.size();
    spec.codec = archive::Codec::kZstd;
    odd.add_raw(spec, std::as_bytes(std::span(data.metadata)));
    return {{"sample.cylacc", data.bytes()},
            {"empty.cylacc", ArchiveWriter(AxisFrame{}).to_bytes()},
            {"unknown_optional.cylacc", odd.to_bytes()},
            {"two_float.cylacc", two_float.to_bytes()},
            {"double_cells.cylacc", mixed.to_bytes()}};
}

void save(const std::vector<std::byte>& bytes, const std::filesystem::path& path) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: archive_fuzz_seeds DIR\n");
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    try {
        std::filesystem::create_directories(dir);
        for (const Seed& seed : seeds()) save(seed.bytes, dir / seed.name);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "archive_fuzz_seeds: %s\n", e.what());
        return 1;
    }
    return 0;
}
