#pragma once
// The Vulkan context every device test runs on: validation on, and every case also asserts it
// stayed silent. A machine without any Vulkan driver fails here with the context's message (it
// names vkCreateInstance or vkEnumeratePhysicalDevices and the package to install), never skips.
#include <catch2/catch.hpp>

#include "runtime/vulkan/vulkan_context.h"

namespace cylacc::test {

inline VulkanContext::Config validated() {
    VulkanContext::Config c;
    c.validation = true;
    // A hang in a test is a failure within two minutes, not a stalled suite.
    c.wait_timeout_ns = 120'000'000'000ull;
    return c;
}

// The validated context as a fixture, for TEST_CASE_METHOD.
struct ValidatedContext {
    VulkanContext context{validated()};
};

#define CYLACC_REQUIRE_VALIDATION_SILENT(context)             \
    do {                                                      \
        INFO((context).validation_report());                  \
        REQUIRE((context).validation_message_count() == 0);   \
    } while (false)

}  // namespace cylacc::test
