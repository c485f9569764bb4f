#pragma once
// A whole input file mapped read-only. The importers parse straight out of the mapping, so a
// binary array costs one pass over its bytes and a lazily read time-series frame touches only
// the pages of the arrays it needs. Every offset taken from the file is checked against size().
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace cylacc {

class MappedFile {
public:
    // Throws InputError(path, ...) if the file cannot be opened or mapped.
    explicit MappedFile(const std::filesystem::path& path);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    const char* data() const { return data_; }
    std::size_t size() const { return size_; }
    std::string_view view() const { return {data_, size_}; }
    const std::string& subject() const { return subject_; }  // the path, for error messages

private:
    std::string subject_;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
};

}  // namespace cylacc
