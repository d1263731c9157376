#pragma once
// A minimal parallel-for over independent work items, for the library's per-LOA, per-cell and
// per-mesh loops. No global pool: each call starts its threads and joins them, which costs microseconds next
// to work items of milliseconds, and keeps the library free of global mutable state.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cw::generalization {

/// Threads to use for `requested` (0: all hardware threads), at least 1.
inline unsigned resolveThreadCount(int requested) {
    if (requested > 0) return static_cast<unsigned>(requested);
    return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls work(item, worker) for item in [0, count) on up to `threads` workers; worker is in
/// [0, threads) so callers can keep per-worker scratch state. Items are handed out one at a time
/// (dynamic scheduling: cells differ a lot in cost). The first exception is rethrown after all joined.
template <typename Work>
void parallelFor(std::size_t count, unsigned threads, Work&& work) {
    const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), count));
    if (workers <= 1) {
        for (std::size_t item = 0; item < count; ++item) work(item, 0u);
        return;
    }
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failureMutex;
    auto run = [&](unsigned worker) {
        try {
            for (std::size_t item = next.fetch_add(1); item < count; item = next.fetch_add(1)) work(item, worker);
        } catch (...) {
            const std::lock_guard lock(failureMutex);
            if (!failure) failure = std::current_exception();
            next.store(count);  // stop handing out work
        }
    };
    {
        std::vector<std::jthread> pool;
        pool.reserve(workers - 1);
        for (unsigned worker = 1; worker < workers; ++worker) pool.emplace_back(run, worker);
        run(0);
    }
    if (failure) std::rethrow_exception(failure);
}

}  // namespace cw::generalization
