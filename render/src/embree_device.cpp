#include "isokit/render/embree_device.hpp"

#include "embree_library.hpp"

#include <mutex>

#include "isokit/error.hpp"

namespace isokit::render {

// Embree reports errors through a callback, possibly from its worker threads: keep the first
// message until check() turns it into an exception on the caller's thread.
struct Device::Impl {
    RTCDevice device = nullptr;
    mutable std::mutex mutex;
    mutable std::string message;
};

static const char* error_name(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE:
            return "no error";
        case RTC_ERROR_UNKNOWN:
            return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION:
            return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "unsupported CPU";
        case RTC_ERROR_CANCELLED:
            return "cancelled";
    }
    return "error";
}

static void on_error(void* user, RTCError code, const char* text) {
    auto* impl = static_cast<Device::Impl*>(user);
    std::lock_guard lock(impl->mutex);
    if (impl->message.empty()) impl->message = std::string(error_name(code)) + (text ? std::string(": ") + text : "");
}

Device::Device() : impl_(std::make_unique<Impl>()) {
    impl_->device = embree_library().rtcNewDevice("verbose=0");
    if (!impl_->device)
        throw Error(std::string("embree: cannot create a device: ") +
                    error_name(embree_library().rtcGetDeviceError(nullptr)));
    embree_library().rtcSetDeviceErrorFunction(impl_->device, on_error, impl_.get());
}

Device::~Device() {
    if (impl_ && impl_->device) embree_library().rtcReleaseDevice(impl_->device);
}

Device::Device(Device&&) noexcept = default;
Device& Device::operator=(Device&& other) noexcept {
    if (this != &other) {
        if (impl_ && impl_->device) embree_library().rtcReleaseDevice(impl_->device);
        impl_ = std::move(other.impl_);
    }
    return *this;
}

RTCDeviceTy* Device::handle() const { return impl_->device; }

void Device::check(const std::string& what) const {
    std::string message;
    {
        std::lock_guard lock(impl_->mutex);
        message.swap(impl_->message);
    }
    if (!message.empty()) throw Error("embree: " + what + ": " + message);
}

std::string embree_version() { return RTC_VERSION_STRING; }

}  // namespace isokit::render
