#include "runtime/vulkan/device_buffer.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>
#include <utility>

#include "format/common/error.h"
#include "runtime/vulkan/vulkan_context.h"
#include "runtime/vulkan/vulkan_error.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;

constexpr VkBufferUsageFlags kSectionUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
// Vulkan has no empty buffers; an empty section still gets a valid address.
constexpr VkDeviceSize kMinBufferBytes = 16;
// Chunk sizes are multiples of this even for staged sections, so that a section splits the same
// way whichever path it takes (4096 is lavapipe's import alignment and the common page size).
constexpr std::size_t kChunkAlignment = 4096;

std::uintptr_t align_down(std::uintptr_t v, std::uintptr_t a) { return v / a * a; }
std::uintptr_t align_up(std::uintptr_t v, std::uintptr_t a) { return (v + a - 1) / a * a; }

std::string bytes_detail(const std::string& name, VkDeviceSize bytes) {
    return name + ", " + std::to_string(bytes) + " bytes";
}

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Every buffer has a device address: the shaders reach sections through them. `next` chains
// an external-memory description; `suffix` (", imported") follows the size in errors.
void create_buffer(VkDevice device, VkDeviceSize size, VkBufferUsageFlags usage, const void* next,
                   const std::string& what, const char* suffix, VkBuffer& buffer) {
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.pNext = next;
    info.size = size;
    info.usage = usage | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    vk_check(vkCreateBuffer(device, &info, nullptr, &buffer), "vkCreateBuffer",
             [&] { return bytes_detail(what, size) + suffix; });
}

// `size` bytes of memory type `type` that can back a device address, bound to `buffer`; `next`
// chains an import. `memory` is set before binding, so a caller's clean-up frees it on failure.
void allocate_bound_memory(VkDevice device, VkBuffer buffer, VkDeviceSize size, std::uint32_t type,
                           const void* next, const std::string& what, const char* suffix, VkDeviceMemory& memory) {
    VkMemoryAllocateFlagsInfo flags{};
    flags.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO;
    flags.pNext = next;
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    alloc.pNext = &flags;
    alloc.allocationSize = size;
    alloc.memoryTypeIndex = type;
    vk_check(vkAllocateMemory(device, &alloc, nullptr, &memory), "vkAllocateMemory",
             [&] { return bytes_detail(what, size) + suffix; });
    vk_check(vkBindBufferMemory(device, buffer, memory, 0), "vkBindBufferMemory", [&] { return what + suffix; });
}

VkDeviceAddress buffer_address(VkDevice device, VkBuffer buffer) {
    VkBufferDeviceAddressInfo address{};
    address.sType = VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO;
    address.buffer = buffer;
    return vkGetBufferDeviceAddress(device, &address);
}

}  // namespace

const char* upload_path_name(UploadPath path) {
    switch (path) {
        case UploadPath::kImported:
            return "imported";
        case UploadPath::kStaged:
            return "staged";
        case UploadPath::kOutput:
            return "output";
    }
    return "?";
}

DeviceBuffer::DeviceBuffer(DeviceBuffer&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      name_(std::move(other.name_)),
      size_(other.size_),
      stride_(other.stride_),
      plan_(other.plan_),
      chunks_(std::move(other.chunks_)),
      table_(std::exchange(other.table_, Allocation{})),
      stats_(std::move(other.stats_)) {
    other.chunks_.clear();
}

DeviceBuffer& DeviceBuffer::operator=(DeviceBuffer&& other) noexcept {
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        name_ = std::move(other.name_);
        size_ = other.size_;
        stride_ = other.stride_;
        plan_ = other.plan_;
        chunks_ = std::move(other.chunks_);
        other.chunks_.clear();
        table_ = std::exchange(other.table_, Allocation{});
        stats_ = std::move(other.stats_);
    }
    return *this;
}

DeviceBuffer::~DeviceBuffer() { release(); }

void DeviceBuffer::release() noexcept {
    if (context_ == nullptr) {
        return;
    }
    VkDevice device = context_->device();
    auto free = [&](Allocation& a) {
        if (a.mapped != nullptr) {
            vkUnmapMemory(device, a.memory);
        }
        if (a.buffer != VK_NULL_HANDLE) {
            vkDestroyBuffer(device, a.buffer, nullptr);
        }
        if (a.memory != VK_NULL_HANDLE) {
            vkFreeMemory(device, a.memory, nullptr);
        }
        a = Allocation{};
    };
    for (Allocation& a : chunks_) {
        free(a);
    }
    chunks_.clear();
    free(table_);
}

DeviceBuffer::Allocation DeviceBuffer::allocate(VkDeviceSize bytes, VkBufferUsageFlags usage,
                                                VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                                                const std::string& what) {
    VkDevice device = context_->device();
    bytes = std::max(bytes, kMinBufferBytes);
    Allocation a;
    try {
        create_buffer(device, bytes, usage, nullptr, what, "", a.buffer);
        VkMemoryRequirements req{};
        vkGetBufferMemoryRequirements(device, a.buffer, &req);
        const std::uint32_t type = context_->find_memory_type(req.memoryTypeBits, required, preferred, what);
        allocate_bound_memory(device, a.buffer, req.size, type, nullptr, what, "", a.memory);
        if ((required & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) != 0) {
            vk_check(vkMapMemory(device, a.memory, 0, VK_WHOLE_SIZE, 0, &a.mapped), "vkMapMemory",
                     [&] { return bytes_detail(what, req.size); });
        }
        a.address = buffer_address(device, a.buffer);
    } catch (...) {
        if (a.mapped != nullptr) {
            vkUnmapMemory(device, a.memory);
        }
        vkDestroyBuffer(device, a.buffer, nullptr);
        vkFreeMemory(device, a.memory, nullptr);
        throw;
    }
    return a;
}

DeviceBuffer DeviceBuffer::upload(VulkanContext& context, std::string name, std::span<const std::byte> bytes,
                                  std::uint32_t stride, const UploadConfig& config) {
    const auto start = Clock::now();
    DeviceBuffer b;
    b.context_ = &context;
    b.name_ = std::move(name);
    b.size_ = bytes.size();
    b.stride_ = stride;
    const std::size_t max_chunk =
        config.max_chunk_bytes != 0 ? config.max_chunk_bytes : static_cast<std::size_t>(context.max_allocation_bytes());
    b.plan_ = plan_section_chunks(b.name_, bytes.size(), stride, max_chunk, kChunkAlignment);
    b.stats_.bytes = bytes.size();
    b.stats_.chunks = b.plan_.chunk_count;

    const bool shares_host_memory = context.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ||
                                    context.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU;
    if (config.import == ImportPolicy::kNever) {
        b.stats_.why_staged = "import not allowed";
    } else if (config.import == ImportPolicy::kAuto && !shares_host_memory) {
        b.stats_.why_staged = "discrete device: device-local copy is faster to read";
    } else if (!context.host_import_supported()) {
        b.stats_.why_staged = "device has no usable VK_EXT_external_memory_host";
    }
    if (b.stats_.why_staged.empty() && b.try_import(bytes, config)) {
        b.stats_.path = UploadPath::kImported;
    } else {
        b.stage(bytes, config);
        b.stats_.path = UploadPath::kStaged;
    }
    if (b.plan_.split()) {
        b.make_chunk_table();
    }
    b.stats_.seconds = seconds_since(start);
    return b;
}

bool DeviceBuffer::try_import(std::span<const std::byte> bytes, const UploadConfig& config) {
    const auto align = static_cast<std::uintptr_t>(context_->host_import_alignment());
    if (bytes.empty()) {
        stats_.why_staged = "empty";
        return false;
    }
    // What the caller vouches is readable: the enclosing range's whole pages, or exactly the bytes.
    std::uintptr_t readable_begin = reinterpret_cast<std::uintptr_t>(bytes.data());
    std::uintptr_t readable_end = readable_begin + bytes.size();
    if (!config.enclosing.empty()) {
        const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
        const auto enc = reinterpret_cast<std::uintptr_t>(config.enclosing.data());
        assert(enc <= readable_begin && readable_end <= enc + config.enclosing.size());
        readable_begin = align_down(enc, page);
        readable_end = align_up(enc + config.enclosing.size(), page);
    }
    struct Range {
        std::uintptr_t begin, end, delta;
    };
    std::vector<Range> ranges;
    for (std::size_t c = 0; c < plan_.chunk_count; ++c) {
        const auto p = reinterpret_cast<std::uintptr_t>(bytes.data()) + plan_.chunk_offset(c);
        Range r{align_down(p, align), align_up(p + plan_.chunk_size(c, bytes.size()), align), 0};
        r.delta = p - r.begin;
        if (r.begin < readable_begin || r.end > readable_end) {
            stats_.why_staged = "not aligned to " + std::to_string(align) + " bytes within readable memory";
            return false;
        }
        ranges.push_back(r);
    }

    VkDevice device = context_->device();
    try {
        for (std::size_t c = 0; c < ranges.size(); ++c) {
            const Range& r = ranges[c];
            const VkDeviceSize size = r.end - r.begin;
            const std::string what = name_ + (ranges.size() > 1 ? " chunk " + std::to_string(c) : "");
            // The import API takes a non-const pointer; these pages are only ever read (the
            // buffers are bound read-only in every shader), and a read-only mapping is fine.
            void* host = reinterpret_cast<void*>(r.begin);

            VkMemoryHostPointerPropertiesEXT host_props{};
            host_props.sType = VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT;
            vk_check(context_->get_memory_host_pointer_properties(
                         device, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT, host, &host_props),
                     "vkGetMemoryHostPointerPropertiesEXT", [&] { return bytes_detail(what, size); });

            Allocation& slot = chunks_.emplace_back();
            VkExternalMemoryBufferCreateInfo external{};
            external.sType = VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO;
            external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
            create_buffer(device, size, kSectionUsage, &external, what, ", imported", slot.buffer);
            VkMemoryRequirements req{};
            vkGetBufferMemoryRequirements(device, slot.buffer, &req);
            const std::uint32_t types = req.memoryTypeBits & host_props.memoryTypeBits;
            if (req.size > size || types == 0) {
                throw VulkanError("vkGetBufferMemoryRequirements",
                                  what + ", imported range cannot back the buffer", VK_ERROR_INVALID_EXTERNAL_HANDLE);
            }
            VkImportMemoryHostPointerInfoEXT import{};
            import.sType = VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT;
            import.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
            import.pHostPointer = host;
            const std::uint32_t type =
                context_->find_memory_type(types, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, what + ", imported");
            allocate_bound_memory(device, slot.buffer, size, type, &import, what, ", imported", slot.memory);
            slot.address = buffer_address(device, slot.buffer) + r.delta;
        }
    } catch (const VulkanError& e) {
        // A driver may refuse some host pages (e.g. a file mapping on a discrete GPU); copying
        // always works, so fall back and say why.
        release();
        stats_.why_staged = e.what();
        return false;
    }
    return true;
}

void DeviceBuffer::stage(std::span<const std::byte> bytes, const UploadConfig& config) {
    for (std::size_t c = 0; c < plan_.chunk_count; ++c) {
        const std::string what = name_ + (plan_.split() ? " chunk " + std::to_string(c) : "");
        chunks_.push_back(allocate(plan_.chunk_size(c, bytes.size()), kSectionUsage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, what));
    }
    if (bytes.empty()) {
        return;
    }
    const std::size_t slot_bytes = std::min(std::max<std::size_t>(config.staging_slot_bytes, 4096), bytes.size());
    std::array<Allocation, 2> slots;
    std::array<PendingWork, 2> pending;
    VkDevice device = context_->device();
    auto free_slots = [&] {
        for (Allocation& s : slots) {
            if (s.mapped != nullptr) {
                vkUnmapMemory(device, s.memory);
            }
            vkDestroyBuffer(device, s.buffer, nullptr);
            vkFreeMemory(device, s.memory, nullptr);
        }
    };
    try {
        for (Allocation& s : slots) {
            s = allocate(slot_bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                         VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, 0,
                         name_ + " staging");
        }
        std::size_t piece = 0;
        for (std::size_t c = 0; c < plan_.chunk_count; ++c) {
            const std::size_t chunk_begin = plan_.chunk_offset(c);
            const std::size_t chunk_size = plan_.chunk_size(c, bytes.size());
            for (std::size_t off = 0; off < chunk_size; off += slot_bytes, ++piece) {
                const std::size_t n = std::min(slot_bytes, chunk_size - off);
                const std::size_t s = piece % 2;
                // The fence wait orders the slot's previous transfer read before this memcpy.
                pending[s].wait();
                std::memcpy(slots[s].mapped, bytes.data() + chunk_begin + off, n);
                VkBuffer src = slots[s].buffer;
                VkBuffer dst = chunks_[c].buffer;
                // vkQueueSubmit makes the host writes to coherent memory above visible to the copy.
                pending[s] = context_->submit(name_ + " staged copy", [&](VkCommandBuffer cmd) {
                    VkBufferCopy region{0, off, n};
                    vkCmdCopyBuffer(cmd, src, dst, 1, &region);
                    // Orders this copy's transfer write before every later compute-shader read of
                    // the section; a pipeline barrier's second scope reaches later submissions.
                    VkMemoryBarrier barrier{};
                    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
                    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
                    barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
                    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0,
                                         1, &barrier, 0, nullptr, 0, nullptr);
                });
            }
        }
        pending[0].wait();
        pending[1].wait();
    } catch (...) {
        pending[0] = PendingWork{};
        pending[1] = PendingWork{};
        free_slots();
        throw;
    }
    free_slots();
}

void DeviceBuffer::make_chunk_table() {
    std::vector<std::uint64_t> addresses;
    for (const Allocation& a : chunks_) {
        addresses.push_back(a.address);
    }
    const std::size_t bytes = addresses.size() * sizeof(std::uint64_t);
    // A few bytes read by every lookup: host-visible device-local (BAR) memory where there is
    // some, else host memory, written directly; vkQueueSubmit makes the write visible.
    table_ = allocate(bytes, kSectionUsage, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                      VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, name_ + " chunk table");
    std::memcpy(table_.mapped, addresses.data(), bytes);
}

DeviceBuffer DeviceBuffer::output(VulkanContext& context, std::string name, std::size_t bytes) {
    const auto start = Clock::now();
    DeviceBuffer b;
    b.context_ = &context;
    b.name_ = std::move(name);
    b.size_ = bytes;
    // One allocation, addressed by byte: results are written through address(), not chunked.
    b.plan_.shift = gpu::kSectionUnsplit;
    b.plan_.chunk_bytes = bytes;
    b.plan_.chunk_count = 1;
    b.plan_.element_count = bytes;
    // Host-cached memory makes the host's read-back fast; coherent spares the invalidate.
    b.chunks_.push_back(b.allocate(bytes, kSectionUsage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                   VK_MEMORY_PROPERTY_HOST_CACHED_BIT, b.name_));
    std::memset(b.chunks_[0].mapped, 0, bytes);
    b.stats_.path = UploadPath::kOutput;
    b.stats_.bytes = bytes;
    b.stats_.seconds = seconds_since(start);
    return b;
}

gpu::SectionBinding DeviceBuffer::binding() const {
    assert(context_ != nullptr);
    gpu::SectionBinding s{};
    s.address = {plan_.split() ? table_.address : chunks_.at(0).address, plan_.element_count};
    s.element = {stride_, plan_.shift, 0, 0};
    return s;
}

VkDeviceAddress DeviceBuffer::address() const {
    assert(!plan_.split());
    return chunks_.at(0).address;
}

std::span<const std::byte> DeviceBuffer::host_bytes() const {
    assert(stats_.path == UploadPath::kOutput);
    return {static_cast<const std::byte*>(chunks_.at(0).mapped), size_};
}

std::span<std::byte> DeviceBuffer::host_bytes_mutable() {
    assert(stats_.path == UploadPath::kOutput);
    return {static_cast<std::byte*>(chunks_.at(0).mapped), size_};
}

}  // namespace cylacc
