#pragma once
// A whole file mapped read-only. The mapping is private to the process and never written; if
// another process truncates the file while it is mapped, reading past the new end raises SIGBUS,
// which cylacc does not try to survive (archives are written by rename, never in place).
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace cylacc {

class MappedFile {
public:
    MappedFile() = default;
    // Throws InputError(path, ...) naming the failing call.
    explicit MappedFile(const std::filesystem::path& path);
    MappedFile(MappedFile&& other) noexcept;
    MappedFile& operator=(MappedFile&& other) noexcept;
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    ~MappedFile();

    // The file's bytes, its real size as fstat reported it when opened; page-aligned.
    std::span<const std::byte> bytes() const { return {data_, size_}; }
    // The same bytes as characters, for the text formats the importers parse in place.
    std::string_view text() const { return {reinterpret_cast<const char*>(data_), size_}; }
    std::size_t size() const { return size_; }
    const std::string& subject() const { return subject_; }  // the path, for error messages

private:
    void release() noexcept;
    std::string subject_;
    const std::byte* data_ = nullptr;
    std::size_t size_ = 0;
};

}  // namespace cylacc
