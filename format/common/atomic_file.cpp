#include "format/common/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "format/common/error.h"

namespace cylacc {
namespace {

// Distinguishes temporaries of one process that target the same path from several threads.
std::atomic<unsigned long> g_temp_counter{0};

// Large writes dominate (mesh arrays); a bigger stdio buffer halves the syscalls.
constexpr std::size_t kBufferSize = std::size_t{1} << 20;

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    temp_ = target_;
    temp_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_temp_counter.fetch_add(1));
    file_ = std::fopen(temp_.c_str(), "wbx");
    if (file_ == nullptr)
        throw InputError(target_.string(), "cannot create the temporary file " + temp_.string() + ": " +
                                               std::strerror(errno));
    std::setvbuf(file_, nullptr, _IOFBF, kBufferSize);
}

AtomicFile::~AtomicFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (!committed_) {
        std::error_code ignored;
        std::filesystem::remove(temp_, ignored);
    }
}

void AtomicFile::fail(const char* what) {
    const std::string reason = std::strerror(errno);
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
    throw InputError(target_.string(), std::string(what) + " " + temp_.string() + " failed: " + reason);
}

void AtomicFile::write(const void* data, std::size_t size) {
    if (file_ == nullptr) throw InputError(target_.string(), "write after commit or after a failed write");
    if (size != 0 && std::fwrite(data, 1, size, file_) != size) fail("writing");
}

void AtomicFile::commit() {
    if (file_ == nullptr) throw InputError(target_.string(), "commit after commit or after a failed write");
    if (std::fflush(file_) != 0) fail("flushing");
    // Without the sync a crash after the rename could leave the target name on an empty file.
    if (::fsync(::fileno(file_)) != 0) fail("syncing");
    if (std::fclose(file_) != 0) {
        file_ = nullptr;
        fail("closing");
    }
    file_ = nullptr;
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec)
        throw InputError(target_.string(), "renaming " + temp_.string() + " onto it failed: " + ec.message());
    committed_ = true;
}

}  // namespace cylacc
