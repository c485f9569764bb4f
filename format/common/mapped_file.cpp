#include "format/common/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "format/common/error.h"

namespace cylacc {
namespace {

std::string os_problem(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

MappedFile::MappedFile(const std::filesystem::path& path) : subject_(path.string()) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path.string(), os_problem("cannot open"));
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const std::string problem = os_problem("cannot stat");
        ::close(fd);
        throw InputError(path.string(), problem);
    }
    if (!S_ISREG(info.st_mode)) {
        ::close(fd);
        throw InputError(path.string(), "not a regular file");
    }
    size_ = static_cast<std::size_t>(info.st_size);
    if (size_ > 0) {
        void* address = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
        if (address == MAP_FAILED) {
            const std::string problem = os_problem("cannot map");
            ::close(fd);
            throw InputError(path.string(), problem);
        }
        data_ = static_cast<const std::byte*>(address);
    }
    ::close(fd);  // the mapping keeps the file alive
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : subject_(std::move(other.subject_)),
      data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
    if (this != &other) {
        release();
        subject_ = std::move(other.subject_);
        data_ = std::exchange(other.data_, nullptr);
        size_ = std::exchange(other.size_, 0);
    }
    return *this;
}

MappedFile::~MappedFile() { release(); }

void MappedFile::release() noexcept {
    if (data_ != nullptr) ::munmap(const_cast<std::byte*>(data_), size_);
    data_ = nullptr;
    size_ = 0;
}

}  // namespace cylacc
