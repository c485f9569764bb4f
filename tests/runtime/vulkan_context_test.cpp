// Pins runtime/vulkan/vulkan_context.* and runtime/vulkan/vulkan_error.*.
#include <cstdlib>
#include <iostream>
#include <string>

#include "gather_harness.h"
#include "runtime/vulkan/vulkan_error.h"

using namespace cylacc;

TEST_CASE_METHOD(test::ValidatedContext, "vulkan context: the default device is lavapipe, described, with validation silent") {
    const DeviceInfo& info = context.info();
    std::cout << "device: " << info.summary() << "\n";
    CHECK(!info.name.empty());
    CHECK(!info.driver_name.empty());
    CHECK(!info.driver_info.empty());
    CHECK(context.properties().apiVersion >= VK_API_VERSION_1_2);
    CHECK(info.api_version == std::to_string(VK_API_VERSION_MAJOR(context.properties().apiVersion)) + "." +
                                  std::to_string(VK_API_VERSION_MINOR(context.properties().apiVersion)) + "." +
                                  std::to_string(VK_API_VERSION_PATCH(context.properties().apiVersion)));
    // Here (and in CI) the only driver is lavapipe, a CPU device with host import and
    // timestamps (docs/DESIGN.md §5.1).
    CHECK(info.type == "cpu");
    CHECK(info.name.find("llvmpipe") != std::string::npos);
    CHECK(context.host_import_supported());
    CHECK(context.host_import_alignment() == 4096);
    CHECK(context.timestamp_valid_bits() > 0);
    CHECK(context.timestamp_period_ns() > 0);
    CHECK(context.max_allocation_bytes() >= context.limits().maxStorageBufferRange);
    CYLACC_REQUIRE_VALIDATION_SILENT(context);
}

TEST_CASE("vulkan context: the messenger collects what the validation layer reports") {
    // Without this, "validation silent" in every other case could hold vacuously.
    VulkanContext context(test::validated());
    REQUIRE(context.validation_message_count() == 0);
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.size = 0;  // invalid: VUID-VkBufferCreateInfo-size-00912
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    if (vkCreateBuffer(context.device(), &info, nullptr, &buffer) == VK_SUCCESS) {
        vkDestroyBuffer(context.device(), buffer, nullptr);
    }
    REQUIRE(context.validation_message_count() >= 1);
    const std::vector<ValidationMessage> messages = context.validation_messages();
    CHECK(messages[0].id_name.find("VkBufferCreateInfo-size") != std::string::npos);
    CHECK(messages[0].severity == VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT);
    CHECK(context.validation_report().find("VkBufferCreateInfo-size") != std::string::npos);
}

TEST_CASE("vulkan context: a device is chosen by name substring, case-insensitive, or by index") {
    VulkanContext::Config by_name = test::validated();
    by_name.device_name = "LLVMPIPE";
    VulkanContext named(by_name);
    CHECK(named.info().name.find("llvmpipe") != std::string::npos);

    VulkanContext::Config by_index = test::validated();
    by_index.device_index = 0;
    VulkanContext first(by_index);
    CHECK(!first.info().name.empty());
    CYLACC_REQUIRE_VALIDATION_SILENT(named);
    CYLACC_REQUIRE_VALIDATION_SILENT(first);
}

TEST_CASE("vulkan context: an unknown device name or index fails naming the devices there are") {
    VulkanContext::Config by_name;
    by_name.device_name = "no such gpu";
    try {
        VulkanContext context(by_name);
        FAIL("a device matched 'no such gpu'");
    } catch (const VulkanError& e) {
        const std::string what = e.what();
        CHECK(e.call() == "vkEnumeratePhysicalDevices");
        CHECK(what.find("no such gpu") != std::string::npos);
        CHECK(what.find("llvmpipe") != std::string::npos);  // the list of what is there
    }
    VulkanContext::Config by_index;
    by_index.device_index = 99;
    CHECK_THROWS_WITH(VulkanContext(by_index), Catch::Contains("device index 99 out of range"));
}

TEST_CASE("vulkan context: no Vulkan driver at all is a clear error, not a skip") {
    // The loader reads VK_ICD_FILENAMES when an instance is created.
    const char* saved = std::getenv("VK_ICD_FILENAMES");
    const std::string saved_value = saved ? saved : "";
    setenv("VK_ICD_FILENAMES", "/nonexistent/cylacc_no_icd.json", 1);
    std::string message;
    try {
        VulkanContext context;
    } catch (const VulkanError& e) {
        message = e.what();
    }
    if (saved) {
        setenv("VK_ICD_FILENAMES", saved_value.c_str(), 1);
    } else {
        unsetenv("VK_ICD_FILENAMES");
    }
    INFO(message);
    CHECK(message.find("vkCreateInstance") != std::string::npos);
    CHECK(message.find("mesa-vulkan-drivers") != std::string::npos);
}

TEST_CASE("vulkan error: a failed call names the call, its subject and the VkResult") {
    VulkanContext context;  // no validation: the oversized request is the point of the test
    const std::size_t huge = std::size_t{1} << 44;  // 16 TiB, more than any heap here
    try {
        DeviceBuffer b = DeviceBuffer::output(context, "positions", huge);
        FAIL("a 16 TiB allocation succeeded");
    } catch (const VulkanError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK((e.call() == "vkAllocateMemory" || e.call() == "vkCreateBuffer"));
        CHECK(what.rfind(e.call() + "(positions, ", 0) == 0);
        CHECK(what.find(std::to_string(huge) + " bytes") != std::string::npos);
        CHECK(what.find("): VK_ERROR_OUT_OF_") != std::string::npos);
        CHECK(e.result() != VK_SUCCESS);
    }
}

TEST_CASE("vulkan error: result names for known codes and a number for unknown ones") {
    CHECK(vk_result_name(VK_ERROR_OUT_OF_DEVICE_MEMORY) == "VK_ERROR_OUT_OF_DEVICE_MEMORY");
    CHECK(vk_result_name(VK_ERROR_DEVICE_LOST) == "VK_ERROR_DEVICE_LOST");
    CHECK(vk_result_name(static_cast<VkResult>(-123456)) == "VkResult -123456");
    CHECK_THROWS_WITH(vk_check(VK_ERROR_DEVICE_LOST, "vkQueueSubmit", [] { return std::string("tile 3"); }),
                      "vkQueueSubmit(tile 3): VK_ERROR_DEVICE_LOST");
    CHECK_NOTHROW(vk_check(VK_SUCCESS, "vkQueueSubmit"));
}
