#include "DeviceArrivals.h"

#include <algorithm>

namespace cw::tracking::detail {

void DeviceArrivals::notifyArrived() {
    {
        const std::lock_guard lock(m_mutex);
        m_arrivalPending = true;
    }
    m_arrived.notify_all();
}

void DeviceArrivals::notifyLeft(UsbLocation where) {
    const std::lock_guard lock(m_mutex);
    if (m_departed.size() == kMaxDepartures) m_departed.erase(m_departed.begin());
    m_departed.push_back(where);
}

bool DeviceArrivals::waitForArrivalUntil(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(m_mutex);
    if (!m_arrived.wait_until(lock, deadline, [this] { return m_arrivalPending; })) return false;
    m_arrivalPending = false;
    return true;
}

bool DeviceArrivals::takeDeparture(UsbLocation where) {
    const std::lock_guard lock(m_mutex);
    const auto found = std::find(m_departed.begin(), m_departed.end(), where);
    if (found == m_departed.end()) return false;
    m_departed.erase(found);
    return true;
}

void DeviceArrivals::discardDepartures() {
    const std::lock_guard lock(m_mutex);
    m_departed.clear();
}

}  // namespace cw::tracking::detail
