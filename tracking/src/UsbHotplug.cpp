#include "UsbHotplug.h"

#include <algorithm>

#include <libusb.h>

namespace cw::tracking::detail {
namespace {

int LIBUSB_CALL onHotplug(libusb_context*, libusb_device* device, libusb_hotplug_event event, void* user) {
    libusb_device_descriptor descriptor{};
    // The descriptor is cached by libusb, so this works for a device that has just left too.
    if (libusb_get_device_descriptor(device, &descriptor) == LIBUSB_SUCCESS) {
        static_cast<UsbHotplugMonitor*>(user)->deliver(
            {descriptor.idVendor, descriptor.idProduct},
            {libusb_get_bus_number(device), libusb_get_device_address(device)},
            event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED);
    }
    return 0;  // stay registered
}

std::string libusbFailure(const char* call, int code) {
    return std::string(call) + " failed: " + libusb_error_name(code);
}

}  // namespace

UsbHotplugMonitor::UsbHotplugMonitor(std::vector<UsbId> ids, std::shared_ptr<DeviceArrivals> arrivals)
    : m_ids(std::move(ids)), m_arrivals(std::move(arrivals)) {
    libusb_context* context = nullptr;
    if (const int code = libusb_init(&context); code != LIBUSB_SUCCESS) {
        m_unavailableReason = libusbFailure("libusb_init", code);
        return;
    }
    m_context = context;
    if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
        m_unavailableReason = "libusb has no hot-plug support on this platform";
    } else if (registerCallbacks()) {
        m_thread = std::thread([this] { handleEvents(); });
        return;
    }
    libusb_exit(m_context);
    m_context = nullptr;
}

UsbHotplugMonitor::~UsbHotplugMonitor() {
    if (!m_context) return;
    deregisterCallbacks();
    m_stop.store(true);
    libusb_interrupt_event_handler(m_context);
    if (m_thread.joinable()) m_thread.join();
    libusb_exit(m_context);
}

bool UsbHotplugMonitor::registerCallbacks() {
    // One registration per vendor (libusb matches one vendor id, or any); the product ids are
    // checked in deliver(), so a Logitech keyboard plugged in wakes nobody.
    std::vector<int> vendors;
    for (const UsbId id : m_ids)
        if (std::find(vendors.begin(), vendors.end(), id.vendorId) == vendors.end()) vendors.push_back(id.vendorId);
    if (vendors.empty()) vendors.push_back(LIBUSB_HOTPLUG_MATCH_ANY);
    for (const int vendor : vendors) {
        libusb_hotplug_callback_handle handle = 0;
        const int code = libusb_hotplug_register_callback(
            m_context,
            static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
            static_cast<libusb_hotplug_flag>(0), vendor, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, onHotplug,
            this, &handle);
        if (code != LIBUSB_SUCCESS) {
            m_unavailableReason = libusbFailure("libusb_hotplug_register_callback", code);
            deregisterCallbacks();
            return false;
        }
        m_callbacks.push_back(handle);
    }
    return true;
}

void UsbHotplugMonitor::deregisterCallbacks() noexcept {
    for (const int handle : m_callbacks) libusb_hotplug_deregister_callback(m_context, handle);
    m_callbacks.clear();
}

void UsbHotplugMonitor::handleEvents() noexcept {
    // The timeout only bounds a missed interrupt; the destructor's libusb_interrupt_event_handler
    // ends the wait at once.
    while (!m_stop.load()) {
        timeval timeout{0, 500'000};
        libusb_handle_events_timeout_completed(m_context, &timeout, nullptr);
    }
}

void UsbHotplugMonitor::deliver(UsbId id, UsbLocation where, bool arrived) noexcept {
    const bool known = m_ids.empty() || std::any_of(m_ids.begin(), m_ids.end(), [&](UsbId known) {
                           return known.vendorId == id.vendorId && known.productId == id.productId;
                       });
    if (!known) return;
    try {
        if (arrived) m_arrivals->notifyArrived();
        else m_arrivals->notifyLeft(where);
    } catch (...) {
        // Out of memory while keeping a departure: the hidraw read error still reports it.
    }
}

}  // namespace cw::tracking::detail
