#pragma once
// Writing a file so that readers see either the old file or the complete new one, never a
// half-written one: the bytes go to a temporary file beside the target (same directory, hence
// the same file system, so the final rename is atomic) and only commit() renames it into place.
// An AtomicFile destroyed without commit() (an exception unwound past it) removes the temporary.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <span>

namespace cylacc {

class AtomicFile {
public:
    // Opens `<target>.tmp-<pid>-<n>` for binary writing; throws InputError(target, ...) if it cannot.
    explicit AtomicFile(std::filesystem::path target);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Appends bytes; throws InputError(target, ...) on a write error (disk full, say).
    void write(const void* data, std::size_t size);
    void write(std::span<const std::byte> bytes) { write(bytes.data(), bytes.size()); }

    // Flushes, syncs and renames the temporary onto the target. Nothing may be written after.
    void commit();

    const std::filesystem::path& target() const { return target_; }
    const std::filesystem::path& temp_path() const { return temp_; }
    bool committed() const { return committed_; }

private:
    [[noreturn]] void fail(const char* what);

    std::filesystem::path target_;
    std::filesystem::path temp_;
    std::FILE* file_ = nullptr;
    bool committed_ = false;
};

}  // namespace cylacc
