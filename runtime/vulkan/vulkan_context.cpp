// The context's instance, lifetime, memory types and submissions; choosing the physical device
// and creating the logical device are in vulkan_device.cpp.
#include "runtime/vulkan/vulkan_context.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <sstream>
#include <utility>

#include "runtime/vulkan/vulkan_error.h"

namespace cylacc {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

}  // namespace

std::string DeviceInfo::summary() const {
    return name + " [" + type + "], driver " + driver_name + " " + driver_info + ", Vulkan " + api_version;
}

// ---------------------------------------------------------------------------------------------
// PendingWork

PendingWork::PendingWork(PendingWork&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      commands_(std::exchange(other.commands_, VK_NULL_HANDLE)),
      fence_(std::exchange(other.fence_, VK_NULL_HANDLE)),
      what_(std::move(other.what_)) {}

PendingWork& PendingWork::operator=(PendingWork&& other) noexcept {
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        commands_ = std::exchange(other.commands_, VK_NULL_HANDLE);
        fence_ = std::exchange(other.fence_, VK_NULL_HANDLE);
        what_ = std::move(other.what_);
    }
    return *this;
}

PendingWork::~PendingWork() { release(); }

void PendingWork::wait() {
    if (fence_ == VK_NULL_HANDLE) {
        return;
    }
    VkResult r = vkWaitForFences(context_->device(), 1, &fence_, VK_TRUE, context_->wait_timeout_ns());
    if (r == VK_TIMEOUT) {
        // The device still owns the command buffer; leaking it is the only safe choice.
        fence_ = VK_NULL_HANDLE;
        commands_ = VK_NULL_HANDLE;
        throw VulkanError("vkWaitForFences", what_ + ", device did not finish in time", r);
    }
    vk_check(r, "vkWaitForFences", [&] { return what_; });
    release();
}

void PendingWork::release() noexcept {
    if (fence_ != VK_NULL_HANDLE) {
        // A destructor cannot throw: wait as long as it takes, as the work reads our resources.
        vkWaitForFences(context_->device(), 1, &fence_, VK_TRUE, UINT64_MAX);
        vkDestroyFence(context_->device(), fence_, nullptr);
        fence_ = VK_NULL_HANDLE;
    }
    if (commands_ != VK_NULL_HANDLE) {
        vkFreeCommandBuffers(context_->device(), context_->command_pool_, 1, &commands_);
        commands_ = VK_NULL_HANDLE;
    }
}

// ---------------------------------------------------------------------------------------------
// VulkanContext

VulkanContext::VulkanContext(const Config& config) : wait_timeout_ns_(config.wait_timeout_ns) {
    try {
        create_instance(config);
        choose_device(config);
        create_device(config);
    } catch (...) {
        destroy();
        throw;
    }
}

VulkanContext::~VulkanContext() { destroy(); }

void VulkanContext::destroy() noexcept {
    if (device_ != VK_NULL_HANDLE) {
        vkDeviceWaitIdle(device_);
        if (command_pool_ != VK_NULL_HANDLE) {
            vkDestroyCommandPool(device_, command_pool_, nullptr);
            command_pool_ = VK_NULL_HANDLE;
        }
        vkDestroyDevice(device_, nullptr);
        device_ = VK_NULL_HANDLE;
    }
    if (messenger_ != VK_NULL_HANDLE) {
        auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        destroy_messenger(instance_, messenger_, nullptr);
        messenger_ = VK_NULL_HANDLE;
    }
    if (instance_ != VK_NULL_HANDLE) {
        vkDestroyInstance(instance_, nullptr);
        instance_ = VK_NULL_HANDLE;
    }
}

VKAPI_ATTR VkBool32 VKAPI_CALL VulkanContext::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                         VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                                         const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                         void* self) {
    auto* context = static_cast<VulkanContext*>(self);
    ValidationMessage m{severity, data->pMessageIdName ? data->pMessageIdName : "",
                        data->pMessage ? data->pMessage : ""};
    std::lock_guard lock(context->messages_mutex_);
    context->messages_.push_back(std::move(m));
    return VK_FALSE;  // the call proceeds; the spec reserves VK_TRUE for layer testing
}

void VulkanContext::create_instance(const Config& config) {
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    bool validation_features = false;
    if (config.validation) {
        std::uint32_t count = 0;
        vk_check(vkEnumerateInstanceLayerProperties(&count, nullptr), "vkEnumerateInstanceLayerProperties");
        std::vector<VkLayerProperties> available(count);
        vk_check(vkEnumerateInstanceLayerProperties(&count, available.data()), "vkEnumerateInstanceLayerProperties");
        bool found = std::any_of(available.begin(), available.begin() + count,
                                 [](const VkLayerProperties& l) { return std::strcmp(l.layerName, kValidationLayer) == 0; });
        if (!found) {
            throw VulkanError("vkEnumerateInstanceLayerProperties",
                              std::string(kValidationLayer) +
                                  " not installed (Debian: vulkan-validationlayers; scripts/setup.sh installs it)",
                              VK_ERROR_LAYER_NOT_PRESENT);
        }
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        vk_check(vkEnumerateInstanceExtensionProperties(kValidationLayer, &count, nullptr),
                 "vkEnumerateInstanceExtensionProperties", [] { return std::string(kValidationLayer); });
        std::vector<VkExtensionProperties> layer_extensions(count);
        vk_check(vkEnumerateInstanceExtensionProperties(kValidationLayer, &count, layer_extensions.data()),
                 "vkEnumerateInstanceExtensionProperties", [] { return std::string(kValidationLayer); });
        layer_extensions.resize(count);
        validation_features =
            std::any_of(layer_extensions.begin(), layer_extensions.end(), [](const VkExtensionProperties& e) {
                return std::strcmp(e.extensionName, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME) == 0;
            });
        if (validation_features) {
            extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        }
    }

    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "cylacc";
    app.pEngineName = "cylacc";
    app.apiVersion = VK_API_VERSION_1_3;  // the highest cylacc uses; 1.2 devices still enumerate

    // Chained into instance creation too, so messages from vkCreateInstance and
    // vkDestroyInstance are counted.
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
    messenger_info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    messenger_info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = &VulkanContext::on_message;
    messenger_info.pUserData = this;

    // Synchronization validation checks the barriers (compute_kernel.cpp, device_buffer.cpp).
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{};
    features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messenger_info;

    VkInstanceCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    if (config.validation) {
        info.pNext = validation_features ? static_cast<const void*>(&features) : static_cast<const void*>(&messenger_info);
    }
    VkResult r = vkCreateInstance(&info, nullptr, &instance_);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER) {
        throw VulkanError("vkCreateInstance",
                          "no Vulkan driver found; install one (Debian: mesa-vulkan-drivers provides lavapipe, "
                          "which scripts/setup.sh installs) or set VK_ICD_FILENAMES",
                          r);
    }
    vk_check(r, "vkCreateInstance");

    if (config.validation) {
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (create_messenger == nullptr) {
            throw VulkanError("vkGetInstanceProcAddr", "vkCreateDebugUtilsMessengerEXT", VK_ERROR_EXTENSION_NOT_PRESENT);
        }
        messenger_info.pNext = nullptr;
        vk_check(create_messenger(instance_, &messenger_info, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }
}

std::uint32_t VulkanContext::find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                                              VkMemoryPropertyFlags preferred, const std::string& what) const {
    std::optional<std::uint32_t> fallback;
    for (std::uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i) {
        if ((type_bits & (1u << i)) == 0) {
            continue;
        }
        const VkMemoryPropertyFlags flags = memory_properties_.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) {
            continue;
        }
        if ((flags & preferred) == preferred) {
            return i;
        }
        if (!fallback) {
            fallback = i;
        }
    }
    if (!fallback) {
        std::ostringstream s;
        s << what << ", no memory type among bits 0x" << std::hex << type_bits << " with flags 0x" << required;
        throw VulkanError("vkGetPhysicalDeviceMemoryProperties", s.str(), VK_ERROR_FEATURE_NOT_PRESENT);
    }
    return *fallback;
}

PendingWork VulkanContext::submit(const std::string& what, const std::function<void(VkCommandBuffer)>& record) {
    PendingWork work;
    work.context_ = this;
    work.what_ = what;

    VkCommandBufferAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    alloc.commandPool = command_pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    vk_check(vkAllocateCommandBuffers(device_, &alloc, &work.commands_), "vkAllocateCommandBuffers",
             [&] { return what; });

    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(work.commands_, &begin), "vkBeginCommandBuffer", [&] { return what; });
    record(work.commands_);
    vk_check(vkEndCommandBuffer(work.commands_), "vkEndCommandBuffer", [&] { return what; });

    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    vk_check(vkCreateFence(device_, &fence, nullptr, &work.fence_), "vkCreateFence", [&] { return what; });

    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &work.commands_;
    VkResult r = vkQueueSubmit(queue_, 1, &submit, work.fence_);
    if (r != VK_SUCCESS) {
        // Nothing was submitted: the fence will never signal, so release() must not wait on it.
        vkDestroyFence(device_, work.fence_, nullptr);
        work.fence_ = VK_NULL_HANDLE;
        vk_check(r, "vkQueueSubmit", [&] { return what; });
    }
    return work;
}

std::vector<ValidationMessage> VulkanContext::validation_messages() const {
    std::lock_guard lock(messages_mutex_);
    return messages_;
}

std::size_t VulkanContext::validation_message_count() const {
    std::lock_guard lock(messages_mutex_);
    return messages_.size();
}

std::string VulkanContext::validation_report() const {
    std::lock_guard lock(messages_mutex_);
    std::string s;
    for (const ValidationMessage& m : messages_) {
        s += (m.severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error " : "warning ") + m.id_name + ": " +
             m.text + "\n";
    }
    return s;
}

}  // namespace cylacc
