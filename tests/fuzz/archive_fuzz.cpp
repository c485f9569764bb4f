// libFuzzer target over the archive reader, the container validator and the content reader
// (SceneArchive, which the renderer trusts after it opens). Each input is taken as a whole
// .cylacc file. Beyond "no crash, no sanitizer report, no unbounded allocation" it
// checks one property: Archive::from_bytes accepts an input exactly when the container pass
// finds no error, and a section the reader loads has exactly its declared size. An archive the
// content reader opens is then located through, coherently, as a render would.
//
// Random mutations almost never keep the checksums right, so each input is also checked after
// recomputing them (tests/format/archive_samples.h, reseal): that copy reaches the checks behind
// the checksums, as a deliberate forger's file would.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "format/archive/archive_reader.h"
#include "format/archive/archive_validate.h"
#include "format/common/error.h"
#include "format/geometry/locate.h"
#include "format/archive/scene_archive.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;

namespace {

// What the renderer does with an archive it opened: coherent location through every stored
// structure, from hints across whatever cell_neighbours the file holds. A few points (corners
// of the first cells, chained as a ray chains its samples) keep each execution fast.
void walk_every_structure(const SceneArchive& scene) {
    const CellMeshView mesh = scene.mesh();
    const std::span<const std::uint32_t> neighbours = scene.cell_neighbours();
    for (StructureKind kind : scene.structures()) {
        LocateCounters counters;
        std::uint32_t hint = 0;
        for (std::size_t c = 0; c < mesh.hexes.size() && c < 8; ++c) {
            const Vec3f p = mesh.positions[mesh.hexes[c][c % 8]];
            if (const auto g = scene.grid(kind)) hint = locate_hinted(*g, mesh, neighbours, p, hint, counters);
            if (const auto b = scene.bvh(kind)) hint = locate_hinted(*b, mesh, neighbours, p, hint, counters);
        }
    }
}

void check_one(std::span<const std::byte> bytes) {
    // A low cap keeps each execution fast; the cap logic itself is what is being fuzzed.
    ArchiveLimits limits;
    limits.max_uncompressed_bytes = std::uint64_t{16} << 20;
    limits.max_sections = 4096;

    ValidationReport container("fuzz");
    const bool container_ok = check_container(bytes, limits, container).has_value() && container.ok();
    const ValidationReport full = validate_archive_bytes(bytes, "fuzz", limits);
    (void)full.to_json().dump();
    (void)full.to_text();

    bool opened = false;
    try {
        const Archive archive = Archive::from_bytes(bytes, "fuzz", limits);
        opened = true;
        for (std::size_t i = 0; i < archive.sections().size(); ++i) {
            try {
                const auto loaded = archive.load(i);
                if (loaded.size() != archive.sections()[i].uncompressed_size) std::abort();
                if (archive.sections()[i].element_type == static_cast<std::uint8_t>(archive::ElementType::kU8) &&
                    archive.sections()[i].stride == 1 &&
                    archive.sections()[i].codec == static_cast<std::uint8_t>(archive::Codec::kNone))
                    (void)archive.view<std::uint8_t>(i);
            } catch (const InputError&) {
            }
        }
    } catch (const InputError&) {
    }
    if (opened != container_ok) std::abort();
    if (opened) {
        // The content checks must refuse, never crash on, whatever the container let through.
        SceneArchiveOptions options;
        options.limits = limits;
        try {
            const SceneArchive scene = SceneArchive::from_bytes(bytes, "fuzz", options);
            walk_every_structure(scene);
        } catch (const InputError&) {
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    check_one(bytes);
    if (size >= archive::kHeaderSize) {
        std::vector<std::byte> resealed(bytes.begin(), bytes.end());
        test::reseal(resealed);
        check_one(resealed);
    }
    return 0;
}
