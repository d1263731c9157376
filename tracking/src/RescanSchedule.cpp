#include "RescanSchedule.h"

#include <algorithm>
#include <thread>

namespace cw::tracking::detail {

RescanSchedule::Clock::time_point RescanSchedule::nextScan() const noexcept {
    if (m_scanRequested) return Clock::time_point::min();
    const Clock::time_point regular =
        m_lastScan + (m_lastScan < m_settleUntil ? m_timing.settleStep : m_timing.rescanInterval);
    return std::min(regular, m_scanAfterLoss);
}

bool RescanSchedule::scanDue(Clock::time_point now) const noexcept { return !hotplug() || now >= nextScan(); }

void RescanSchedule::scanned(bool found, Clock::time_point now) noexcept {
    // A fruitless scan right after an arrival opens the settle window; later fruitless scans in it
    // do not extend it, so a device that never gets a usable node costs settleWindow, once.
    if (!found && m_arrivalTaken) m_settleUntil = now + m_timing.settleWindow;
    if (found) m_settleUntil = {};
    m_scanRequested = false;
    m_arrivalTaken = false;
    m_lastScan = now;
    m_scanAfterLoss = Clock::time_point::max();
}

void RescanSchedule::lost(Clock::time_point now) noexcept {
    m_scanAfterLoss = now + m_timing.afterLoss;
}

bool RescanSchedule::waitUntilScanDue(std::chrono::milliseconds timeout) {
    const Clock::time_point deadline = Clock::now() + timeout;
    if (!m_arrivals) {
        std::this_thread::sleep_until(deadline);
        return false;
    }
    const Clock::time_point due = nextScan();
    if (Clock::now() >= due) return true;
    if (m_arrivals->waitForArrivalUntil(std::min(deadline, due))) {
        m_scanRequested = true;
        m_arrivalTaken = true;
        return true;
    }
    return due <= deadline;
}

}  // namespace cw::tracking::detail
