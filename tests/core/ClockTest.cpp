#include <cw/core/Clock.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace cw {
namespace {

using namespace std::chrono_literals;

TEST(ManualClock, MovesOnlyWhenTold) {
    ManualClock clock(5.0);
    EXPECT_EQ(clock.now_s(), 5.0);
    clock.advance(0.25);
    EXPECT_EQ(clock.now_s(), 5.25);
    clock.set(7.0);
    EXPECT_EQ(clock.now_s(), 7.0);
    clock.advance(0.0);
    EXPECT_EQ(clock.now_s(), 7.0);
}

TEST(ManualClock, WaitUntilReturnsAtOnceForAPastDeadline) {
    ManualClock clock(10.0);
    clock.waitUntil(9.0, 1h);  // would hang the test if it waited
    clock.waitUntil(10.0, 1h);
    SUCCEED();
}

TEST(ManualClock, WaitUntilGivesUpAfterItsRealLimitWhenTimeStandsStill) {
    ManualClock clock(10.0);
    clock.waitUntil(11.0, 1ms);  // returns after about a millisecond of real time
    EXPECT_EQ(clock.now_s(), 10.0);
}

TEST(ManualClock, AdvancingWakesAWaiterOnAnotherThread) {
    ManualClock clock(0.0);
    std::atomic<bool> woke{false};
    std::thread waiter([&] {
        clock.waitUntil(2.0, 1h);  // only the advance below can end this wait
        woke = true;
    });
    clock.advance(1.0);
    EXPECT_FALSE(woke.load()) << "woken before its deadline";
    clock.advance(1.5);
    waiter.join();
    EXPECT_TRUE(woke.load());
}

TEST(SteadyClock, NeverGoesBackAndWaitsAtMostItsLimit) {
    const Clock& clock = steadyClock();
    const double before_s = clock.now_s();
    clock.waitUntil(before_s + 3600.0, 1ms);  // the real limit wins
    const double after_s = clock.now_s();
    EXPECT_GE(after_s, before_s);
    EXPECT_LT(after_s - before_s, 3600.0);
    EXPECT_EQ(&steadyClock(), &clock) << "one stateless instance";
}

}  // namespace
}  // namespace cw
