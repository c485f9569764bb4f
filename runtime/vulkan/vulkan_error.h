#pragma once
// A failed Vulkan call, named: every call whose VkResult can fail goes through vk_check, so
// the message says which call failed, on what, and with which result, e.g.
//   vkAllocateMemory(positions, 402653184 bytes): VK_ERROR_OUT_OF_DEVICE_MEMORY
// A device that cannot be used at all (no ICD, no suitable device) is also a VulkanError,
// with VK_ERROR_INITIALIZATION_FAILED or the loader's result.
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <vulkan/vulkan.h>

namespace cylacc {

class VulkanError : public std::runtime_error {
public:
    VulkanError(std::string call, const std::string& detail, VkResult result);
    const std::string& call() const { return call_; }
    VkResult result() const { return result_; }

private:
    std::string call_;
    VkResult result_;
};

// "VK_ERROR_OUT_OF_DEVICE_MEMORY"; the decimal value for a code this table does not know.
std::string vk_result_name(VkResult result);

// Throws VulkanError(call, "", result) unless result is VK_SUCCESS.
inline void vk_check(VkResult result, const char* call) {
    if (result != VK_SUCCESS) {
        throw VulkanError(call, "", result);
    }
}

// As above; `detail()` (what the call was acting on) is only evaluated on failure, so hot paths
// build no strings.
template <class Detail>
void vk_check(VkResult result, const char* call, Detail&& detail) {
    if (result != VK_SUCCESS) {
        throw VulkanError(call, std::forward<Detail>(detail)(), result);
    }
}

}  // namespace cylacc
