#include "format/archive/archive_reader.h"

#include <utility>

#include "format/common/error.h"

namespace cylacc {

Archive Archive::open(const std::filesystem::path& path, const ArchiveLimits& limits) {
    Archive archive;
    archive.file_ = MappedFile(path);
    archive.bytes_ = archive.file_.bytes();
    archive.subject_ = path.string();
    return make(std::move(archive), limits);
}

Archive Archive::from_bytes(std::span<const std::byte> bytes, std::string subject, const ArchiveLimits& limits) {
    Archive archive;
    archive.bytes_ = bytes;
    archive.subject_ = std::move(subject);
    return make(std::move(archive), limits);
}

Archive Archive::make(Archive archive, const ArchiveLimits& limits) {
    archive.limits_ = limits;
    ValidationReport report(archive.subject_);
    auto layout = check_container(archive.bytes_, limits, report);
    if (!layout || !report.ok()) archive.fail(report);
    archive.layout_ = std::move(*layout);
    return archive;
}

void Archive::fail(const ValidationReport& report) const {
    const Finding* finding = report.first_error();
    throw InputError(subject_, finding != nullptr ? finding->code + " " + finding->message : "invalid archive");
}

AxisFrame Archive::frame() const {
    const auto& h = layout_.header;
    auto v = [](const std::array<double, 3>& a) { return Vec3d{a[0], a[1], a[2]}; };
    return {v(h.axis_origin), v(h.axis_e1), v(h.axis_e2), v(h.axis_e3)};
}

std::optional<std::size_t> Archive::find(SectionKind kind, std::uint32_t frame_id, std::uint32_t field_id) const {
    for (std::size_t i = 0; i < layout_.entries.size(); ++i) {
        const auto& e = layout_.entries[i];
        if (e.kind == static_cast<std::uint32_t>(kind) && e.frame_id == frame_id && e.field_id == field_id) return i;
    }
    return std::nullopt;
}

const archive::SectionEntry& Archive::entry(std::size_t index) const {
    if (index >= layout_.entries.size())
        throw InputError(subject_, "section " + std::to_string(index) + " does not exist (the archive has " +
                                       std::to_string(layout_.entries.size()) + ")");
    return layout_.entries[index];
}

std::span<const std::byte> Archive::stored_bytes(std::size_t index) const {
    const auto& e = entry(index);
    return bytes_.subspan(e.offset, e.stored_size);  // in range: the container pass checked it
}

void Archive::verify_section(std::size_t index) const {
    entry(index);
    ValidationReport report(subject_);
    check_section(bytes_, layout_, index, limits_, report);
    if (!report.ok()) fail(report);
}

void Archive::verify() const {
    ValidationReport report(subject_);
    check_table_padding(bytes_, layout_, report);
    for (std::size_t i = 0; i < layout_.entries.size() && report.ok(); ++i)
        check_section(bytes_, layout_, i, limits_, report);
    if (!report.ok()) fail(report);
}

std::vector<std::byte> Archive::load(std::size_t index) const {
    const auto& e = entry(index);
    ValidationReport report(subject_);
    std::vector<std::byte> decoded;
    check_section(bytes_, layout_, index, limits_, report, &decoded);
    if (!report.ok()) fail(report);
    if (e.codec == static_cast<std::uint8_t>(archive::Codec::kNone)) {
        const auto stored = stored_bytes(index);
        decoded.assign(stored.begin(), stored.end());
    }
    return decoded;
}

void Archive::check_view(std::size_t index, std::uint8_t type, std::size_t size, std::size_t align,
                         bool in_place) const {
    const auto& e = entry(index);
    const std::string label = section_label(index, e.kind);
    if (e.element_type != type)
        throw InputError(subject_, label + ": element type is " + archive::element_type_name(e.element_type) +
                                       ", the view reads " + archive::element_type_name(type));
    if (e.stride != size)
        throw InputError(subject_, label + ": stride is " + std::to_string(e.stride) + " bytes, the view's element is " +
                                       std::to_string(size));
    if (in_place) {
        if (e.codec != static_cast<std::uint8_t>(archive::Codec::kNone))
            throw InputError(subject_, label + ": is zstd-compressed; load() it first");
        // The container pass established count × stride = stored size within the file.
        if (reinterpret_cast<std::uintptr_t>(bytes_.data() + e.offset) % align != 0)
            throw InputError(subject_, label + ": is not aligned to " + std::to_string(align) + " bytes in memory");
    }
}

void Archive::check_loaded(std::size_t index, std::span<const std::byte> loaded, std::size_t align) const {
    const auto& e = entry(index);
    if (loaded.size() != e.uncompressed_size)
        throw InputError(subject_, section_label(index, e.kind) + ": buffer holds " + std::to_string(loaded.size()) +
                                       " bytes, the section " + std::to_string(e.uncompressed_size));
    if (reinterpret_cast<std::uintptr_t>(loaded.data()) % align != 0)
        throw InputError(subject_, section_label(index, e.kind) + ": buffer is not aligned to " +
                                       std::to_string(align) + " bytes");
}

}  // namespace cylacc
