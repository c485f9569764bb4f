#include "runtime/vulkan_context.h"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cstring>
#include <sstream>
#include <utility>

#include "runtime/vulkan_error.h"

namespace cylacc {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
// Buffer device address and the Vulkan 1.2 feature structs are core from 1.2 on.
constexpr std::uint32_t kMinApiVersion = VK_API_VERSION_1_2;

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

std::string type_name(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "cpu";
        default:
            return "other";
    }
}

// Higher is preferred when no device is named.
int type_rank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return 1;
        default:
            return 0;
    }
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool has_extension(const std::vector<VkExtensionProperties>& extensions, const char* name) {
    return std::any_of(extensions.begin(), extensions.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::vector<VkExtensionProperties> device_extensions(VkPhysicalDevice device) {
    std::uint32_t count = 0;
    vk_check(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr), "vkEnumerateDeviceExtensionProperties");
    std::vector<VkExtensionProperties> extensions(count);
    vk_check(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()),
             "vkEnumerateDeviceExtensionProperties");
    extensions.resize(count);
    return extensions;
}

std::optional<std::uint32_t> compute_queue_family(VkPhysicalDevice device) {
    std::uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    // Prefer a compute family without graphics: on discrete GPUs it is the async compute queue,
    // which desktop compositors do not share.
    std::optional<std::uint32_t> any;
    for (std::uint32_t i = 0; i < count; ++i) {
        if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) == 0) {
            continue;
        }
        if ((families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) == 0 && families[i].timestampValidBits > 0) {
            return i;
        }
        if (!any) {
            any = i;
        }
    }
    return any;
}

struct Candidate {
    VkPhysicalDevice device = VK_NULL_HANDLE;
    std::uint32_t index = 0;
    VkPhysicalDeviceProperties properties{};
    std::string unsuitable;  // why it cannot be used; empty when it can
};

Candidate inspect(VkPhysicalDevice device, std::uint32_t index) {
    Candidate c{device, index, {}, {}};
    vkGetPhysicalDeviceProperties(device, &c.properties);
    if (c.properties.apiVersion < kMinApiVersion) {
        c.unsuitable = "Vulkan " + version_string(c.properties.apiVersion) + " < 1.2";
        return c;
    }
    if (!compute_queue_family(device)) {
        c.unsuitable = "no compute queue";
        return c;
    }
    VkPhysicalDeviceVulkan12Features f12{};
    f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    VkPhysicalDeviceFeatures2 f{};
    f.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    f.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(device, &f);
    if (!f12.bufferDeviceAddress) {
        c.unsuitable = "no bufferDeviceAddress";
    } else if (!f.features.shaderInt64) {
        c.unsuitable = "no shaderInt64";
    }
    return c;
}

std::string describe(const Candidate& c) {
    std::string s = "[" + std::to_string(c.index) + "] " + c.properties.deviceName + " (" +
                    type_name(c.properties.deviceType) + ")";
    if (!c.unsuitable.empty()) {
        s += ": unsuitable, " + c.unsuitable;
    }
    return s;
}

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
        validation_features = has_extension(layer_extensions, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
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

void VulkanContext::choose_device(const Config& config) {
    std::uint32_t count = 0;
    vk_check(vkEnumeratePhysicalDevices(instance_, &count, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devices(count);
    vk_check(vkEnumeratePhysicalDevices(instance_, &count, devices.data()), "vkEnumeratePhysicalDevices");
    devices.resize(count);
    if (devices.empty()) {
        throw VulkanError("vkEnumeratePhysicalDevices",
                          "no Vulkan device; install a driver (Debian: mesa-vulkan-drivers provides lavapipe)",
                          VK_ERROR_INITIALIZATION_FAILED);
    }
    std::vector<Candidate> candidates;
    for (std::uint32_t i = 0; i < devices.size(); ++i) {
        candidates.push_back(inspect(devices[i], i));
    }
    auto list = [&] {
        std::string s;
        for (const Candidate& c : candidates) {
            s += (s.empty() ? "" : "; ") + describe(c);
        }
        return s;
    };

    const Candidate* chosen = nullptr;
    if (config.device_index) {
        if (*config.device_index >= candidates.size()) {
            throw VulkanError("vkEnumeratePhysicalDevices",
                              "device index " + std::to_string(*config.device_index) + " out of range: " + list(),
                              VK_ERROR_INITIALIZATION_FAILED);
        }
        chosen = &candidates[*config.device_index];
    } else if (!config.device_name.empty()) {
        for (const Candidate& c : candidates) {
            if (lower(c.properties.deviceName).find(lower(config.device_name)) != std::string::npos) {
                chosen = &c;
                break;
            }
        }
        if (chosen == nullptr) {
            throw VulkanError("vkEnumeratePhysicalDevices", "no device named like '" + config.device_name + "': " + list(),
                              VK_ERROR_INITIALIZATION_FAILED);
        }
    } else {
        for (const Candidate& c : candidates) {
            if (c.unsuitable.empty() &&
                (chosen == nullptr || type_rank(c.properties.deviceType) > type_rank(chosen->properties.deviceType))) {
                chosen = &c;
            }
        }
        if (chosen == nullptr) {
            throw VulkanError("vkEnumeratePhysicalDevices", "no suitable device: " + list(), VK_ERROR_FEATURE_NOT_PRESENT);
        }
    }
    if (!chosen->unsuitable.empty()) {
        throw VulkanError("vkEnumeratePhysicalDevices", describe(*chosen), VK_ERROR_FEATURE_NOT_PRESENT);
    }
    physical_device_ = chosen->device;
    properties_ = chosen->properties;
}

void VulkanContext::create_device(const Config& config) {
    queue_family_ = *compute_queue_family(physical_device_);
    {
        std::uint32_t count = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &count, nullptr);
        std::vector<VkQueueFamilyProperties> families(count);
        vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &count, families.data());
        timestamp_valid_bits_ = families[queue_family_].timestampValidBits;
    }
    vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);

    // Properties: driver strings, allocation limits, host-import alignment.
    VkPhysicalDeviceExternalMemoryHostPropertiesEXT host_props{};
    host_props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT;
    VkPhysicalDeviceMaintenance4Properties m4{};
    m4.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_PROPERTIES;
    VkPhysicalDeviceMaintenance3Properties m3{};
    m3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
    VkPhysicalDeviceDriverProperties driver{};
    driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
    VkPhysicalDeviceProperties2 props2{};
    props2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
    props2.pNext = &driver;
    driver.pNext = &m3;
    const bool vulkan13 = properties_.apiVersion >= VK_API_VERSION_1_3;
    if (vulkan13) {
        m3.pNext = &m4;
    }

    const std::vector<VkExtensionProperties> extensions = device_extensions(physical_device_);
    const bool host_import =
        config.external_memory_host && has_extension(extensions, VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
    if (host_import) {
        host_props.pNext = m3.pNext;
        m3.pNext = &host_props;
    }
    vkGetPhysicalDeviceProperties2(physical_device_, &props2);
    max_allocation_bytes_ = m3.maxMemoryAllocationSize;
    if (vulkan13) {
        max_allocation_bytes_ = std::min(max_allocation_bytes_, m4.maxBufferSize);
    }
    info_.name = properties_.deviceName;
    info_.type = type_name(properties_.deviceType);
    info_.driver_name = driver.driverName;
    info_.driver_info = driver.driverInfo;
    info_.api_version = version_string(properties_.apiVersion);
    info_.vendor_id = properties_.vendorID;
    info_.device_id = properties_.deviceID;

    // Features: the ones the kernels need, plus what is there of the optional ones.
    VkPhysicalDeviceVulkan11Features have11{};
    have11.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES;
    VkPhysicalDeviceVulkan12Features have12{};
    have12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    have12.pNext = &have11;
    VkPhysicalDeviceFeatures2 have{};
    have.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    have.pNext = &have12;
    vkGetPhysicalDeviceFeatures2(physical_device_, &have);

    VkPhysicalDeviceVulkan11Features want11{};
    want11.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES;
    want11.storageBuffer16BitAccess = have11.storageBuffer16BitAccess;
    storage_16bit_ = have11.storageBuffer16BitAccess == VK_TRUE;
    VkPhysicalDeviceVulkan12Features want12{};
    want12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    want12.pNext = &want11;
    want12.bufferDeviceAddress = VK_TRUE;
    want12.hostQueryReset = have12.hostQueryReset;
    want12.shaderInt8 = have12.shaderInt8;
    want12.storageBuffer8BitAccess = have12.storageBuffer8BitAccess;
    want12.scalarBlockLayout = have12.scalarBlockLayout;
    VkPhysicalDeviceFeatures2 want{};
    want.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    want.pNext = &want12;
    want.features.shaderInt64 = VK_TRUE;
    want.features.shaderInt16 = have.features.shaderInt16;
    want.features.shaderFloat64 = have.features.shaderFloat64;

    std::vector<const char*> enabled;
    if (host_import) {
        enabled.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
    }

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{};
    queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    VkDeviceCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    info.pNext = &want;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue_info;
    info.enabledExtensionCount = static_cast<std::uint32_t>(enabled.size());
    info.ppEnabledExtensionNames = enabled.data();
    vk_check(vkCreateDevice(physical_device_, &info, nullptr, &device_), "vkCreateDevice",
             [&] { return info_.name; });
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    if (host_import) {
        get_memory_host_pointer_properties = reinterpret_cast<PFN_vkGetMemoryHostPointerPropertiesEXT>(
            vkGetDeviceProcAddr(device_, "vkGetMemoryHostPointerPropertiesEXT"));
        // The extension only promises import for some buffer uses: ask for ours.
        VkPhysicalDeviceExternalBufferInfo query{};
        query.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_BUFFER_INFO;
        query.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
        query.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
        VkExternalBufferProperties result{};
        result.sType = VK_STRUCTURE_TYPE_EXTERNAL_BUFFER_PROPERTIES;
        vkGetPhysicalDeviceExternalBufferProperties(physical_device_, &query, &result);
        const bool importable = (result.externalMemoryProperties.externalMemoryFeatures &
                                 VK_EXTERNAL_MEMORY_FEATURE_IMPORTABLE_BIT) != 0;
        if (importable && get_memory_host_pointer_properties != nullptr) {
            host_import_alignment_ = host_props.minImportedHostPointerAlignment;
        }
    }

    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool.queueFamilyIndex = queue_family_;
    vk_check(vkCreateCommandPool(device_, &pool, nullptr, &command_pool_), "vkCreateCommandPool");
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
