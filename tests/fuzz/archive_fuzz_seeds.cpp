// archive_fuzz_seeds DIR: a seed corpus for archive_fuzz, real archives from the format tests'
// samples: the full sample, an empty archive, and one with an unknown optional kind.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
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

std::vector<Seed> seeds() {
    const test::SampleData data;
    ArchiveWriter odd(AxisFrame{});
    odd.add(SectionKind::kHexes, std::span(data.hexes));
    SectionSpec spec;
    spec.kind = 0x7001;
    spec.count = data.metadata.size();
    spec.codec = archive::Codec::kZstd;
    odd.add_raw(spec, std::as_bytes(std::span(data.metadata)));
    return {{"sample.cylacc", data.bytes()},
            {"empty.cylacc", ArchiveWriter(AxisFrame{}).to_bytes()},
            {"unknown_optional.cylacc", odd.to_bytes()}};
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
