#pragma once
// One Embree device per oracle, with its errors collected so that a failed build surfaces as an
// exception naming what was being done, instead of a message on stderr and a scene that misses.
#include <embree3/rtcore.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace cylacc {

class EmbreeDevice {
public:
    EmbreeDevice() {
        device_ = rtcNewDevice("verbose=0");
        if (!device_) throw std::runtime_error("Embree: cannot create a device");
        rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
    }
    ~EmbreeDevice() {
        if (device_) rtcReleaseDevice(device_);
    }
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;

    RTCDevice get() const { return device_; }

    // Throws std::runtime_error if Embree reported an error since the last check.
    void check(const std::string& during) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (message_.empty()) return;
        const std::string text = "Embree failed while " + during + ": " + message_;
        message_.clear();
        throw std::runtime_error(text);
    }

private:
    static void on_error(void* self, RTCError code, const char* text) {
        auto& d = *static_cast<EmbreeDevice*>(self);
        std::lock_guard<std::mutex> lock(d.mutex_);
        if (d.message_.empty()) d.message_ = "error " + std::to_string(static_cast<int>(code)) + (text ? std::string(" ") + text : std::string());
    }

    RTCDevice device_ = nullptr;
    std::mutex mutex_;
    std::string message_;
};

}  // namespace cylacc
