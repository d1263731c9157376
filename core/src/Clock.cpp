#include <cw/core/Clock.h>

#include <algorithm>
#include <thread>

#include <cw/core/Contract.h>

namespace cw {
namespace {

class SteadyClock final : public Clock {
public:
    double now_s() const noexcept override {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    }
    void waitUntil(double deadline_s, std::chrono::nanoseconds atMost) const override {
        const double wait_s = std::min(deadline_s - now_s(), std::chrono::duration<double>(atMost).count());
        if (wait_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    }
};

}  // namespace

const Clock& steadyClock() noexcept {
    static const SteadyClock clock;
    return clock;
}

void ManualClock::waitUntil(double deadline_s, std::chrono::nanoseconds atMost) const {
    std::unique_lock lock(m_mutex);
    m_moved.wait_for(lock, atMost, [&] { return now_s() >= deadline_s; });
}

void ManualClock::advance(double seconds) {
    CW_ASSERT(seconds >= 0.0, "cw::ManualClock::advance(): time never goes back");
    {
        const std::lock_guard lock(m_mutex);
        m_now_s.store(m_now_s.load(std::memory_order_relaxed) + seconds, std::memory_order_release);
    }
    m_moved.notify_all();
}

void ManualClock::set(double t_s) {
    {
        const std::lock_guard lock(m_mutex);
        CW_ASSERT(t_s >= m_now_s.load(std::memory_order_relaxed), "cw::ManualClock::set(): time never goes back");
        m_now_s.store(t_s, std::memory_order_release);
    }
    m_moved.notify_all();
}

}  // namespace cw
