#pragma once
// The Embree 3 device: one per process or per command is enough; scenes are built on it.
#include <memory>
#include <string>

struct RTCDeviceTy;

namespace isokit::render {

class Device {
public:
    // Creates the Embree device; throws Error with Embree's message if it cannot.
    Device();
    ~Device();
    Device(Device&&) noexcept;
    Device& operator=(Device&&) noexcept;
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    RTCDeviceTy* handle() const;
    // Throws Error "embree: <what>: <Embree's message>" if Embree reported an error since the
    // last check (Embree reports through a callback rather than return codes).
    void check(const std::string& what) const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

// Embree's version string ("3.13.5").
std::string embree_version();

}  // namespace isokit::render
