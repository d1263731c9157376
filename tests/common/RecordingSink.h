#pragma once
// Test support: a SampleSink that keeps everything a device hands over, in order, so a driver can
// be polled directly (without a Tracker thread) and checked sample by sample.

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include <cw/tracking/TrackerDevice.h>

#include <gtest/gtest.h>

namespace cw::test {

class RecordingSink final : public tracking::SampleSink {
public:
    struct Published {
        std::string target;
        tracking::TrackerSample sample;
    };

    void publish(std::string_view target, const tracking::TrackerSample& sample) override {
        published.push_back({std::string(target), sample});
    }
    void countPacket() noexcept override { ++packets; }
    void countMalformed(std::string_view what) noexcept override {
        ++malformed;
        messages.emplace_back(what);
    }
    void countTruncated(std::string_view what) noexcept override {
        ++truncated;
        messages.emplace_back(what);
    }
    void countReordered() noexcept override { ++reordered; }
    const Clock& clock() const noexcept override { return *timeSource; }

    /// Inputs handled: parsed packets plus the ones skipped as malformed or truncated.
    int events() const { return packets + malformed + truncated; }
    int faults() const { return malformed + truncated + reordered; }
    /// The first sample of `target`, nullptr if none.
    const Published* find(std::string_view target) const {
        for (const Published& entry : published)
            if (entry.target == target) return &entry;
        return nullptr;
    }

    std::vector<Published> published;
    std::vector<std::string> messages;  ///< the malformed and truncated reasons, in order
    int packets = 0, malformed = 0, truncated = 0, reordered = 0;
    const Clock* timeSource = &steadyClock();  ///< a test may point it at a ManualClock
};

/// Polls `device` until `sink` has seen `events` inputs. The deadline only bounds a failing test
/// (loopback datagrams arrive in microseconds; a loaded machine may still take a while).
inline void pollFor(tracking::TrackerDevice& device, RecordingSink& sink, int events) {
    using namespace std::chrono_literals;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (sink.events() < events && std::chrono::steady_clock::now() < deadline)
        ASSERT_EQ(device.poll(20ms, sink), tracking::PollStatus::Ok);
    ASSERT_EQ(sink.events(), events);
}

}  // namespace cw::test
