#include "runtime/vulkan/vulkan_error.h"

namespace cylacc {

VulkanError::VulkanError(std::string call, const std::string& detail, VkResult result)
    : std::runtime_error(call + "(" + detail + "): " + vk_result_name(result)),
      call_(std::move(call)),
      result_(result) {}

std::string vk_result_name(VkResult result) {
    switch (result) {
#define CYLACC_VK_RESULT(name) \
    case name:                 \
        return #name;
        CYLACC_VK_RESULT(VK_SUCCESS)
        CYLACC_VK_RESULT(VK_NOT_READY)
        CYLACC_VK_RESULT(VK_TIMEOUT)
        CYLACC_VK_RESULT(VK_EVENT_SET)
        CYLACC_VK_RESULT(VK_EVENT_RESET)
        CYLACC_VK_RESULT(VK_INCOMPLETE)
        CYLACC_VK_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        CYLACC_VK_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        CYLACC_VK_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        CYLACC_VK_RESULT(VK_ERROR_DEVICE_LOST)
        CYLACC_VK_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        CYLACC_VK_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        CYLACC_VK_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        CYLACC_VK_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        CYLACC_VK_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        CYLACC_VK_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        CYLACC_VK_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        CYLACC_VK_RESULT(VK_ERROR_FRAGMENTED_POOL)
        CYLACC_VK_RESULT(VK_ERROR_UNKNOWN)
        CYLACC_VK_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
        CYLACC_VK_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        CYLACC_VK_RESULT(VK_ERROR_FRAGMENTATION)
        CYLACC_VK_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        CYLACC_VK_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
        CYLACC_VK_RESULT(VK_ERROR_VALIDATION_FAILED_EXT)
        CYLACC_VK_RESULT(VK_ERROR_INVALID_SHADER_NV)
        CYLACC_VK_RESULT(VK_ERROR_NOT_PERMITTED_KHR)
#undef CYLACC_VK_RESULT
        default:
            return "VkResult " + std::to_string(static_cast<int>(result));
    }
}

}  // namespace cylacc
