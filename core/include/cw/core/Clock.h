#pragma once
/// \file
/// The time base of everything that decides by time (tracker sample stamps, target filter timeouts,
/// replay pacing, reopen intervals), injected so that tests drive time instead of sleeping on it.
///
///     const cw::Clock& clock = cw::steadyClock();     // production: std::chrono::steady_clock
///     cw::ManualClock simulated;                       // tests: time moves only when told
///     simulated.advance(0.25);                         // wakes everyone waiting on it
///
/// Times are seconds as double (about 0.1 us resolution over a year of uptime), as the samples and
/// filters already count them.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace cw {

class Clock {
public:
    virtual ~Clock() = default;
    /// Seconds on this clock; never decreases. Any thread.
    virtual double now_s() const noexcept = 0;
    /// Blocks until now_s() >= deadline_s, but never longer than `atMost` of real time (so that a
    /// thread waiting on a simulated clock still sees a stop request). Any thread.
    virtual void waitUntil(double deadline_s, std::chrono::nanoseconds atMost) const = 0;
};

/// std::chrono::steady_clock. Stateless, so one shared instance is no global mutable state.
const Clock& steadyClock() noexcept;

/// A clock that moves only when told (tests, offline playback). Thread-safe: waiters on other
/// threads wake when it is advanced past their deadline.
class ManualClock final : public Clock {
public:
    explicit ManualClock(double start_s = 1000.0) noexcept : m_now_s(start_s) {}

    double now_s() const noexcept override { return m_now_s.load(std::memory_order_acquire); }
    void waitUntil(double deadline_s, std::chrono::nanoseconds atMost) const override;

    /// Moves time on by `seconds` (>= 0) and wakes every waiter.
    void advance(double seconds);
    /// Sets the time to `t_s` (not before now_s()) and wakes every waiter.
    void set(double t_s);

private:
    std::atomic<double> m_now_s;
    mutable std::mutex m_mutex;
    mutable std::condition_variable m_moved;
};

}  // namespace cw
