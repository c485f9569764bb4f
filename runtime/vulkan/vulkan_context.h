#pragma once
// Instance, physical device, logical device and the one compute queue cylacc uses; everything a
// GPU operation (device_buffer.h, compute_kernel.h) needs and nothing of the algorithm. With
// `validation`, the Khronos validation layer and a debug-utils messenger are on, and every
// warning and error it reports is kept, so a test can assert that validation stayed silent.
//
// Single-threaded: one thread records and submits. Objects made from a context (buffers,
// kernels) must be destroyed before it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace cylacc {

struct ValidationMessage {
    VkDebugUtilsMessageSeverityFlagBitsEXT severity;
    std::string id_name;  // e.g. "VUID-vkCmdDispatch-None-02699"
    std::string text;
};

// What a report prints next to every figure (docs/DESIGN.md §5.8).
struct DeviceInfo {
    std::string name;         // "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string type;         // "discrete", "integrated", "virtual", "cpu", "other"
    std::string driver_name;  // "llvmpipe"
    std::string driver_info;  // "Mesa 22.3.6 (LLVM 15.0.6)"
    std::string api_version;  // "1.3.230"
    std::uint32_t vendor_id = 0;
    std::uint32_t device_id = 0;

    std::string summary() const;  // one line: name, driver, API version
};

class VulkanContext;

// One submission in flight: a command buffer and the fence that says it finished. Waits in its
// destructor, so work never outlives the resources it reads. Move-only (declaring the moves
// deletes the copies).
class PendingWork {
public:
    PendingWork() = default;
    PendingWork(PendingWork&& other) noexcept;
    PendingWork& operator=(PendingWork&& other) noexcept;
    ~PendingWork();

    void wait();  // blocks until the device finished; idempotent
    bool pending() const { return fence_ != VK_NULL_HANDLE; }

private:
    friend class VulkanContext;
    void release() noexcept;
    VulkanContext* context_ = nullptr;
    VkCommandBuffer commands_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    std::string what_;  // names the work in a timeout or device-lost error
};

class VulkanContext {
public:
    struct Config {
        // Khronos validation layer (VK_LAYER_KHRONOS_validation, Debian vulkan-validationlayers)
        // with synchronization validation, and a messenger collecting warnings and errors.
        // Throws if the layer is not installed rather than running unchecked.
        bool validation = false;
        // Which device: an index into vkEnumeratePhysicalDevices order (set by tests; no tool
        // option sets it), or else the first whose name contains `device_name` (case-insensitive;
        // cylacc-render's --gpu NAME), or else the best suitable one: discrete > integrated >
        // virtual > CPU.
        std::optional<std::uint32_t> device_index;
        std::string device_name;
        // Enable VK_EXT_external_memory_host when the device has it (zero-copy import).
        bool external_memory_host = true;
        // Enable shaderFloat64 when the device has it: the two-float ray caster tests cells in
        // double (shaders/raycast.comp). false: run as a device without it would (tests).
        bool float64 = true;
        // How long one wait for the device may take before it counts as hung.
        std::uint64_t wait_timeout_ns = 600'000'000'000ull;
    };

    VulkanContext() : VulkanContext(Config{}) {}
    explicit VulkanContext(const Config& config);
    VulkanContext(const VulkanContext&) = delete;
    VulkanContext& operator=(const VulkanContext&) = delete;
    ~VulkanContext();

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_device_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queue_family() const { return queue_family_; }

    const DeviceInfo& info() const { return info_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
    const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_properties_; }
    // Largest single VkBuffer/VkDeviceMemory: min(maxMemoryAllocationSize, maxBufferSize).
    VkDeviceSize max_allocation_bytes() const { return max_allocation_bytes_; }

    // Zero-copy import of host memory (VK_EXT_external_memory_host) is enabled, for storage
    // buffers with device addresses; 0 alignment when it is not.
    bool host_import_supported() const { return host_import_alignment_ != 0; }
    VkDeviceSize host_import_alignment() const { return host_import_alignment_; }

    // Timestamps on the compute queue: nanoseconds per tick and valid bits (0: no timestamps).
    double timestamp_period_ns() const { return properties_.limits.timestampPeriod; }
    std::uint32_t timestamp_valid_bits() const { return timestamp_valid_bits_; }
    bool has_storage_16bit() const { return storage_16bit_; }
    // shaderFloat64 is enabled: archives with two-float positions can be rendered here.
    bool has_float64() const { return float64_; }

    // A memory type among `type_bits` with all of `required` flags, preferring one with all of
    // `preferred`; throws VulkanError naming `what` when none fits.
    std::uint32_t find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                                   VkMemoryPropertyFlags preferred, const std::string& what) const;

    // Records `record` into a fresh primary command buffer and submits it; `what` names the work
    // in errors.
    PendingWork submit(const std::string& what, const std::function<void(VkCommandBuffer)>& record);
    void submit_and_wait(const std::string& what, const std::function<void(VkCommandBuffer)>& record) {
        submit(what, record).wait();
    }

    // Validation messages so far (warnings and errors); empty without validation.
    std::vector<ValidationMessage> validation_messages() const;
    std::size_t validation_message_count() const;
    // All messages, one per line, for a test failure.
    std::string validation_report() const;

    std::uint64_t wait_timeout_ns() const { return wait_timeout_ns_; }

    // Extension entry points (null when the extension is off).
    PFN_vkGetMemoryHostPointerPropertiesEXT get_memory_host_pointer_properties = nullptr;

private:
    friend class PendingWork;
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT types,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* self);
    void create_instance(const Config& config);
    // In vulkan_device.cpp.
    void choose_device(const Config& config);
    void create_device(const Config& config);
    void create_logical_device(bool host_import, bool float64);
    void destroy() noexcept;

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    VkCommandPool command_pool_ = VK_NULL_HANDLE;
    std::uint32_t queue_family_ = 0;
    std::uint32_t timestamp_valid_bits_ = 0;
    bool storage_16bit_ = false;
    bool float64_ = false;
    VkDeviceSize host_import_alignment_ = 0;
    VkDeviceSize max_allocation_bytes_ = 0;
    std::uint64_t wait_timeout_ns_ = 0;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_properties_{};
    DeviceInfo info_;

    mutable std::mutex messages_mutex_;  // the layer may call back from its own threads
    std::vector<ValidationMessage> messages_;
};

}  // namespace cylacc
