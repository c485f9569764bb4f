#pragma once
// A section on the device, reached by shaders through buffer device address
// (format/geometry/gpu_shared.h, SectionBinding; shaders/device_address.glsl), whatever its size.
//
// Upload from host bytes (typically a page-aligned section of a memory-mapped archive) takes one
// of two paths, and says which it took and how long it took:
//   imported  zero-copy: the host pages become device memory (VK_EXT_external_memory_host).
//             Needs the range rounded out to minImportedHostPointerAlignment to be readable
//             host memory; on lavapipe and other UMA devices this is the normal path.
//   staged    copied through a ring of two host-visible staging buffers into device-local
//             memory, the memcpy of one slot overlapping the device's copy from the other; the
//             path for discrete GPUs, unaligned ranges, or when import is refused or fails.
// A section larger than one allocation can hold is split into chunks (section_chunks.h) and the
// binding then points at a table of chunk addresses; shaders do not need to know.
//
// Imported memory aliases the host bytes: they must outlive the buffer and stay unchanged.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "format/geometry/gpu_shared.h"
#include "runtime/vulkan/section_chunks.h"

namespace cylacc {

class VulkanContext;

enum class UploadPath { kImported, kStaged, kOutput };
enum class ImportPolicy { kAuto, kPrefer, kNever };
const char* upload_path_name(UploadPath path);  // "imported", "staged", "output"

struct UploadStats {
    UploadPath path = UploadPath::kStaged;
    std::size_t bytes = 0;     // section bytes (not counting rounding or the chunk table)
    double seconds = 0;        // wall clock of the whole upload, including allocation
    std::size_t chunks = 1;    // allocations the section spans
    std::string why_staged;    // empty unless staged: the policy, "not aligned ...", a failed call
    double bytes_per_second() const { return seconds > 0 ? static_cast<double>(bytes) / seconds : 0; }
};

class DeviceBuffer {
public:
    struct UploadConfig {
        // kAuto imports where the device shares host memory (CPU and integrated devices, as
        // lavapipe) and stages on discrete GPUs, whose shaders would otherwise read every byte
        // over the bus; kPrefer imports wherever the device can; kNever always stages.
        ImportPolicy import = ImportPolicy::kAuto;
        // Readable host memory around the bytes (e.g. the whole mapped file); import may round
        // the range out to the import alignment as long as it stays inside this range's pages.
        // Empty: the bytes themselves, which must then be aligned in start and size.
        std::span<const std::byte> enclosing;
        // Each of the two staging slots; large enough that per-copy overhead is small, small
        // enough to stay resident in cache-friendly host memory.
        std::size_t staging_slot_bytes = 8u << 20;
        // Largest chunk; 0 = the device's limit (VulkanContext::max_allocation_bytes). Tests set
        // it low to exercise split sections on small data.
        std::size_t max_chunk_bytes = 0;
    };

    DeviceBuffer() = default;
    DeviceBuffer(DeviceBuffer&& other) noexcept;
    DeviceBuffer& operator=(DeviceBuffer&& other) noexcept;
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    ~DeviceBuffer();

    // A read-only section of `stride`-byte elements; `name` appears in every error and report.
    static DeviceBuffer upload(VulkanContext& context, std::string name, std::span<const std::byte> bytes,
                               std::uint32_t stride, const UploadConfig& config);
    static DeviceBuffer upload(VulkanContext& context, std::string name, std::span<const std::byte> bytes,
                               std::uint32_t stride) {
        return upload(context, std::move(name), bytes, stride, UploadConfig{});
    }
    // Host-visible memory that shaders write and the host reads back (results, images): one
    // chunk, zero-initialised.
    static DeviceBuffer output(VulkanContext& context, std::string name, std::size_t bytes);

    const std::string& name() const { return name_; }
    std::size_t size() const { return size_; }
    const UploadStats& stats() const { return stats_; }
    const SectionChunks& chunks() const { return plan_; }

    // What a shader needs to read it.
    gpu::SectionBinding binding() const;
    // The device address of the first byte; for an unsplit buffer the whole buffer follows.
    VkDeviceAddress address() const;
    // The device's writes, once the work that wrote them was waited for (output buffers only).
    std::span<const std::byte> host_bytes() const;
    std::span<std::byte> host_bytes_mutable();

private:
    struct Allocation {
        VkBuffer buffer = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkDeviceAddress address = 0;  // of the section's first byte in this chunk
        void* mapped = nullptr;
    };
    void release() noexcept;
    bool try_import(std::span<const std::byte> bytes, const UploadConfig& config);
    void stage(std::span<const std::byte> bytes, const UploadConfig& config);
    void make_chunk_table();
    Allocation allocate(VkDeviceSize bytes, VkBufferUsageFlags usage, VkMemoryPropertyFlags required,
                        VkMemoryPropertyFlags preferred, const std::string& what);

    VulkanContext* context_ = nullptr;
    std::string name_;
    std::size_t size_ = 0;
    std::uint32_t stride_ = 1;
    SectionChunks plan_;
    std::vector<Allocation> chunks_;
    Allocation table_;  // u64 chunk addresses, only when split
    UploadStats stats_;
};

}  // namespace cylacc
