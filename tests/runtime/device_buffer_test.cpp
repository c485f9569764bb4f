// Pins runtime/vulkan/device_buffer.*: which upload path a section takes, and that the kernel reads the
// same bytes through its device address whichever path, chunking or size.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "format/common/mapped_file.h"
#include "gather_harness.h"

using namespace cylacc;
namespace fs = std::filesystem;

namespace {

// A file of `prefix_words` u32 words of one pattern followed by the test section, so the
// section starts `prefix_words * 4` bytes into the mapping.
struct PatternFile {
    fs::path path;
    std::vector<std::uint32_t> words;
    PatternFile(const std::string& name, std::size_t count) : words(test::pattern(count)) {
        path = fs::temp_directory_path() / ("cylacc_runtime_" + name + "_" + std::to_string(::getpid()));
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(words.data()), static_cast<std::streamsize>(words.size() * 4));
    }
    ~PatternFile() { fs::remove(path); }
};

std::span<const std::uint32_t> as_words(std::span<const std::byte> bytes) {
    return {reinterpret_cast<const std::uint32_t*>(bytes.data()), bytes.size() / 4};
}

void check_gather(VulkanContext& context, const DeviceBuffer& buffer, std::span<const std::uint32_t> reference,
                  std::uint32_t multiplier) {
    const std::uint32_t w = 40, h = 24, salt = 7;
    const test::GatherRun run = test::gpu_gather(context, buffer, w, h, multiplier, salt);
    CHECK(run.pixels == test::cpu_gather(reference, w, h, multiplier, salt));
}

}  // namespace

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: a page-aligned region of a mapped file is imported, zero-copy") {
    PatternFile file("aligned", 3 * 1024 + 100);  // 3 pages and a partial one
    MappedFile mapped(file.path);
    // Page 1 onwards: aligned start, unaligned end inside the mapping's last page.
    const std::span<const std::byte> section = mapped.bytes().subspan(4096);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "aligned", section, 4, {.enclosing = mapped.bytes()});
    INFO(buffer.stats().why_staged);
    REQUIRE(buffer.stats().path == UploadPath::kImported);
    CHECK(buffer.stats().bytes == section.size());
    check_gather(context, buffer, as_words(section), 13);

    // Zero-copy: the device reads the page cache itself, so a write to the file after the
    // upload is what the kernel sees (a staged copy would still hold the old words).
    std::vector<std::uint32_t> changed(as_words(section).begin(), as_words(section).end());
    for (std::uint32_t& v : changed) {
        v = ~v;
    }
    {
        const int fd = ::open(file.path.c_str(), O_WRONLY);
        REQUIRE(fd >= 0);
        REQUIRE(::pwrite(fd, changed.data(), changed.size() * 4, 4096) == static_cast<ssize_t>(changed.size() * 4));
        ::close(fd);
    }
    check_gather(context, buffer, changed, 13);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: an exactly aligned region is imported without an enclosing range") {
    PatternFile file("exact", 2 * 1024);
    MappedFile mapped(file.path);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "exact", mapped.bytes(), 4);
    INFO(buffer.stats().why_staged);
    CHECK(buffer.stats().path == UploadPath::kImported);
    check_gather(context, buffer, file.words, 5);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: an unaligned region is staged, and says why") {
    PatternFile file("unaligned", 3 * 1024);
    MappedFile mapped(file.path);
    const std::span<const std::byte> section = mapped.bytes().subspan(4, 4000);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "unaligned", section, 4);
    CHECK(buffer.stats().path == UploadPath::kStaged);
    CHECK(buffer.stats().why_staged.find("not aligned to 4096") != std::string::npos);
    check_gather(context, buffer, as_words(section), 3);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: an unaligned region inside an enclosing mapping is imported at an offset") {
    PatternFile file("offset", 3 * 1024);
    MappedFile mapped(file.path);
    const std::span<const std::byte> section = mapped.bytes().subspan(4 * 37, 4 * 2000);
    DeviceBuffer buffer = DeviceBuffer::upload(context, "offset", section, 4, {.enclosing = mapped.bytes()});
    INFO(buffer.stats().why_staged);
    CHECK(buffer.stats().path == UploadPath::kImported);
    check_gather(context, buffer, as_words(section), 11);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: import can be refused, and the staged copy reads the same") {
    PatternFile file("forced", 4 * 1024);
    MappedFile mapped(file.path);
    // Slots smaller than the section, so the ring wraps several times.
    DeviceBuffer::UploadConfig config;
    config.import = ImportPolicy::kNever;
    config.staging_slot_bytes = 4096;
    DeviceBuffer buffer = DeviceBuffer::upload(context, "forced", mapped.bytes(), 4, config);
    CHECK(buffer.stats().path == UploadPath::kStaged);
    CHECK(buffer.stats().why_staged == "import not allowed");
    check_gather(context, buffer, file.words, 17);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: a section split into chunks reads the same, imported or staged") {
    // 12-byte elements, as positions are: chunk boundaries cannot fall inside an element only if
    // chunks hold whole elements.
    PatternFile file("split", 3 * 8192);
    MappedFile mapped(file.path);
    for (bool allow_import : {true, false}) {
        DYNAMIC_SECTION((allow_import ? "imported" : "staged")) {
            const ImportPolicy policy = allow_import ? ImportPolicy::kAuto : ImportPolicy::kNever;
            DeviceBuffer buffer = DeviceBuffer::upload(
                context, "split", mapped.bytes(), 12,
                {.import = policy, .enclosing = mapped.bytes(), .staging_slot_bytes = 5000,
                 .max_chunk_bytes = 16384});
            CHECK(buffer.stats().path == (allow_import ? UploadPath::kImported : UploadPath::kStaged));
            // 12 * 2^k <= 16384 and a multiple of 4096: k = 10, chunks of 12288 bytes.
            CHECK(buffer.chunks().shift == 10);
            CHECK(buffer.chunks().chunk_count == 8);
            CHECK(buffer.binding().element[1] == 10);
            // The shader reads u32 at element addresses: the first word of each 12-byte element.
            std::vector<std::uint32_t> firsts;
            for (std::size_t e = 0; e < file.words.size() / 3; ++e) {
                firsts.push_back(file.words[3 * e]);
            }
            check_gather(context, buffer, firsts, 101);
        }
    }
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: a section larger than maxStorageBufferRange is read through its address") {
    const std::size_t range = context.limits().maxStorageBufferRange;
    // Just past the limit (130 MiB on lavapipe's 128 MiB), so no descriptor could bind it whole.
    const std::size_t bytes = (range + (2u << 20)) / 4096 * 4096;
    const std::size_t count = bytes / 4;
    std::unique_ptr<std::uint32_t, decltype(&std::free)> host(
        static_cast<std::uint32_t*>(std::aligned_alloc(4096, bytes)), &std::free);
    REQUIRE(host);
    for (std::size_t i = 0; i < count; ++i) {
        host.get()[i] = static_cast<std::uint32_t>(i * 2654435761u) | 1u;
    }
    const std::span<const std::uint32_t> words(host.get(), count);

    DeviceBuffer imported = DeviceBuffer::upload(context, "large imported", test::bytes_of(words), 4);
    DeviceBuffer::UploadConfig no_import;
    no_import.import = ImportPolicy::kNever;
    DeviceBuffer staged = DeviceBuffer::upload(context, "large staged", test::bytes_of(words), 4, no_import);
    REQUIRE(imported.stats().path == UploadPath::kImported);
    REQUIRE(staged.stats().path == UploadPath::kStaged);
    for (const DeviceBuffer* b : {&imported, &staged}) {
        std::cout << "upload " << b->name() << ": " << b->stats().bytes << " bytes, "
                  << upload_path_name(b->stats().path) << ", " << b->stats().seconds * 1e3 << " ms, "
                  << b->stats().bytes_per_second() / double(1 << 30) << " GiB/s on " << context.info().summary()
                  << "\n";
    }
    // A multiplier that strides across the whole section, so pixels read beyond 128 MiB.
    const std::uint32_t w = 64, h = 32, multiplier = static_cast<std::uint32_t>(count / (w * h)) + 1;
    const std::vector<std::uint32_t> expected = test::cpu_gather(words, w, h, multiplier, 3);
    std::size_t beyond = 0;
    for (std::uint32_t p = 0; p < w * h; ++p) {
        beyond += (std::size_t{(p * multiplier + 3) % static_cast<std::uint32_t>(count)} * 4 >= range) ? 1 : 0;
    }
    REQUIRE(beyond > 0);
    CHECK(test::gpu_gather(context, imported, w, h, multiplier, 3).pixels == expected);
    CHECK(test::gpu_gather(context, staged, w, h, multiplier, 3).pixels == expected);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE_METHOD(test::ValidatedContext, "device buffer: an empty section still has an address and no elements") {
    DeviceBuffer buffer = DeviceBuffer::upload(context, "empty", {}, 4);
    CHECK(buffer.size() == 0);
    CHECK(buffer.binding().address[1] == 0);
    CHECK(buffer.address() != 0);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}
