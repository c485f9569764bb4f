#include "format/archive/archive_writer.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "format/archive/archive_codec.h"
#include "format/common/atomic_file.h"
#include "format/archive/checksum.h"

namespace cylacc {
namespace {

using archive::kAlignment;

std::uint64_t align_up(std::uint64_t v) { return (v + kAlignment - 1) / kAlignment * kAlignment; }

std::array<double, 3> array_of(Vec3d v) { return {v.x, v.y, v.z}; }

struct VectorSink {
    std::vector<std::byte> bytes;
    void write(std::span<const std::byte> data) { bytes.insert(bytes.end(), data.begin(), data.end()); }
};

struct FileSink {
    AtomicFile& file;
    void write(std::span<const std::byte> data) { file.write(data); }
};

template <class Sink>
void write_zeros(Sink& sink, std::uint64_t count) {
    static const std::array<std::byte, kAlignment> zeros{};
    while (count > 0) {
        const std::uint64_t n = std::min<std::uint64_t>(count, zeros.size());
        sink.write(std::span(zeros).first(static_cast<std::size_t>(n)));
        count -= n;
    }
}

}  // namespace

std::size_t ArchiveWriter::add_kind(SectionKind kind, std::uint8_t type, std::size_t size, std::size_t count,
                                    std::span<const std::byte> bytes, SectionPlacement placement) {
    const auto info = find_section_kind(static_cast<std::uint32_t>(kind));
    if (!info) throw std::invalid_argument("ArchiveWriter::add: unregistered section kind");
    const std::string name(info->name);
    if (type != static_cast<std::uint8_t>(info->element_type) || size != info->stride)
        throw std::invalid_argument("ArchiveWriter::add: " + name + " holds " +
                                    archive::element_type_name(static_cast<std::uint8_t>(info->element_type)) +
                                    " elements of " + std::to_string(info->stride) + " bytes, given " +
                                    archive::element_type_name(type) + " of " + std::to_string(size));
    if (!info->per_field_frame && (placement.frame_id != 0 || placement.field_id != 0))
        throw std::invalid_argument("ArchiveWriter::add: " + name + " has no frame or field id");
    const bool cold = info->storage == SectionStorage::kCold ||
                      (info->storage == SectionStorage::kAny && placement.cold);
    SectionSpec spec;
    spec.kind = static_cast<std::uint32_t>(kind);
    spec.element_type = info->element_type;
    spec.stride = info->stride;
    spec.count = count;
    spec.codec = cold ? archive::Codec::kZstd : archive::Codec::kNone;
    spec.flags = static_cast<std::uint16_t>((info->required ? archive::kSectionRequired : 0) |
                                            (cold ? 0 : archive::kSectionGpuBindable));
    spec.frame_id = placement.frame_id;
    spec.field_id = placement.field_id;
    return add_raw(spec, bytes);
}

std::size_t ArchiveWriter::add_raw(const SectionSpec& spec, std::span<const std::byte> bytes) {
    if (spec.count * spec.stride != bytes.size())
        throw std::invalid_argument("ArchiveWriter::add_raw: count × stride is not the byte count");
    Pending pending{spec, bytes, {}};
    if (spec.codec == archive::Codec::kZstd) {
        pending.compressed = zstd_compress(bytes, config_.zstd_level);
        pending.stored = pending.compressed;  // a vector's buffer survives moving the vector
    }
    sections_.push_back(std::move(pending));
    return sections_.size() - 1;
}

std::vector<archive::SectionEntry> ArchiveWriter::entries() const {
    std::vector<archive::SectionEntry> table;
    std::uint64_t offset = align_up(archive::kTableOffset + std::uint64_t{archive::kEntrySize} * sections_.size());
    for (const Pending& p : sections_) {
        archive::SectionEntry e{};
        e.kind = p.spec.kind;
        e.flags = p.spec.flags;
        e.codec = static_cast<std::uint8_t>(p.spec.codec);
        e.element_type = static_cast<std::uint8_t>(p.spec.element_type);
        e.stride = p.spec.stride;
        e.frame_id = p.spec.frame_id;
        e.field_id = p.spec.field_id;
        e.count = p.spec.count;
        e.offset = offset;
        e.stored_size = p.stored.size();
        e.uncompressed_size = p.spec.count * p.spec.stride;
        e.checksum = checksum64(p.stored);
        table.push_back(e);
        offset = align_up(offset + e.stored_size);
    }
    return table;
}

template <class Sink>
void ArchiveWriter::emit(Sink& sink) const {
    const std::vector<archive::SectionEntry> table = entries();
    const auto table_bytes = std::as_bytes(std::span(table));
    const std::uint64_t table_end = archive::kTableOffset + table_bytes.size();

    archive::ArchiveHeader h{};
    h.magic = archive::kMagic;
    h.major = archive::kMajorVersion;
    h.minor = archive::kMinorVersion;
    h.section_entry_size = archive::kEntrySize;
    h.file_size = align_up(table.empty() ? table_end : table.back().offset + table.back().stored_size);
    h.section_table_offset = archive::kTableOffset;
    h.section_count = static_cast<std::uint32_t>(table.size());
    h.axis_origin = array_of(frame_.origin);
    h.axis_e1 = array_of(frame_.e1);
    h.axis_e2 = array_of(frame_.e2);
    h.axis_e3 = array_of(frame_.e3);
    h.table_checksum = checksum64(table_bytes);
    h.header_checksum = checksum64(std::as_bytes(std::span(&h, 1)).first(archive::kHeaderChecksumOffset));

    sink.write(std::as_bytes(std::span(&h, 1)));
    sink.write(table_bytes);
    std::uint64_t at = table_end;
    for (std::size_t i = 0; i < table.size(); ++i) {
        write_zeros(sink, table[i].offset - at);
        sink.write(sections_[i].stored);
        at = table[i].offset + table[i].stored_size;
    }
    write_zeros(sink, h.file_size - at);
}

std::vector<std::byte> ArchiveWriter::to_bytes() const {
    VectorSink sink;
    emit(sink);
    return std::move(sink.bytes);
}

void ArchiveWriter::write(const std::filesystem::path& path) const {
    AtomicFile file(path);
    FileSink sink{file};
    emit(sink);
    file.commit();
}

}  // namespace cylacc
