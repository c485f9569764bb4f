// VulkanContext's device: which physical device it takes (Vulkan 1.2, a compute queue, buffer
// device addresses and 64-bit integers are required) and the logical device it creates, with
// what it takes when offered (host-memory import, 16-bit storage, timestamps).
#include <algorithm>
#include <cctype>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "runtime/vulkan/vulkan_context.h"
#include "runtime/vulkan/vulkan_error.h"

namespace cylacc {
namespace {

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

// The queue family's timestamp bits (0: no timestamps).
std::uint32_t timestamp_bits(VkPhysicalDevice device, std::uint32_t family) {
    std::uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    return families[family].timestampValidBits;
}

// What the device's properties tell cylacc: its description, the largest allocation and, with
// host import, the import alignment it asks for.
struct DeviceLimits {
    DeviceInfo info;
    VkDeviceSize max_allocation_bytes = 0;
    VkDeviceSize min_imported_host_pointer_alignment = 0;
};

DeviceLimits read_limits(VkPhysicalDevice device, const VkPhysicalDeviceProperties& properties, bool host_import) {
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
    const bool vulkan13 = properties.apiVersion >= VK_API_VERSION_1_3;
    if (vulkan13) {
        m3.pNext = &m4;
    }
    if (host_import) {
        host_props.pNext = m3.pNext;
        m3.pNext = &host_props;
    }
    vkGetPhysicalDeviceProperties2(device, &props2);

    DeviceLimits limits;
    limits.max_allocation_bytes = m3.maxMemoryAllocationSize;
    if (vulkan13) {
        limits.max_allocation_bytes = std::min(limits.max_allocation_bytes, m4.maxBufferSize);
    }
    limits.min_imported_host_pointer_alignment = host_import ? host_props.minImportedHostPointerAlignment : 0;
    DeviceInfo& info = limits.info;
    info.name = properties.deviceName;
    info.type = type_name(properties.deviceType);
    info.driver_name = driver.driverName;
    info.driver_info = driver.driverInfo;
    info.api_version = version_string(properties.apiVersion);
    info.vendor_id = properties.vendorID;
    info.device_id = properties.deviceID;
    return limits;
}

// Whether buffers for cylacc's use (storage, device address) can be backed by imported host
// memory: the extension only promises import for some buffer uses.
bool host_import_usable(VkPhysicalDevice device) {
    VkPhysicalDeviceExternalBufferInfo query{};
    query.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_BUFFER_INFO;
    query.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    query.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
    VkExternalBufferProperties result{};
    result.sType = VK_STRUCTURE_TYPE_EXTERNAL_BUFFER_PROPERTIES;
    vkGetPhysicalDeviceExternalBufferProperties(device, &query, &result);
    return (result.externalMemoryProperties.externalMemoryFeatures & VK_EXTERNAL_MEMORY_FEATURE_IMPORTABLE_BIT) != 0;
}

}  // namespace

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
    timestamp_valid_bits_ = timestamp_bits(physical_device_, queue_family_);
    vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);

    const bool host_import = config.external_memory_host &&
                             has_extension(device_extensions(physical_device_), VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
    const DeviceLimits limits = read_limits(physical_device_, properties_, host_import);
    max_allocation_bytes_ = limits.max_allocation_bytes;
    info_ = limits.info;

    create_logical_device(host_import, config.float64);
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    if (host_import) {
        get_memory_host_pointer_properties = reinterpret_cast<PFN_vkGetMemoryHostPointerPropertiesEXT>(
            vkGetDeviceProcAddr(device_, "vkGetMemoryHostPointerPropertiesEXT"));
        if (host_import_usable(physical_device_) && get_memory_host_pointer_properties != nullptr) {
            host_import_alignment_ = limits.min_imported_host_pointer_alignment;
        }
    }

    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool.queueFamilyIndex = queue_family_;
    vk_check(vkCreateCommandPool(device_, &pool, nullptr, &command_pool_), "vkCreateCommandPool");
}

// Features: the ones the kernels need, plus what is there of the optional ones.
void VulkanContext::create_logical_device(bool host_import, bool float64) {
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
    want.features.shaderFloat64 = float64 ? have.features.shaderFloat64 : VK_FALSE;
    float64_ = want.features.shaderFloat64 == VK_TRUE;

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
}

}  // namespace cylacc
