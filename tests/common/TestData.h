#pragma once
// Where the shared real test data lives, and how a test reacts when it is missing:
// skipped with the reason, except under CI (CI=true), where a missing file fails.

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include <gtest/gtest.h>
#include <unistd.h>

namespace cw::test {

/// CITYWALL_TEST_DATA if set, else ../shared/data beside the checkout.
inline std::filesystem::path testDataRoot() {
    if (const char* override = std::getenv("CITYWALL_TEST_DATA"); override && *override) return override;
    return CW_DEFAULT_TEST_DATA;
}

inline bool runningUnderCi() {
    const char* ci = std::getenv("CI");
    return ci && std::string_view(ci) == "true";
}

/// A fresh, empty directory for one test's outputs under the build tree (or the system temp dir).
inline std::filesystem::path scratchDirectory(std::string_view name) {
    const char* binary = std::getenv("CW_TEST_BINARY_DIR");
    std::filesystem::path root = binary ? std::filesystem::path(binary) / "test-scratch"
                                        : std::filesystem::temp_directory_path() / "citywall-test-scratch";
    // One folder per process: two runs of the suite at once (or ctest's parallel processes) never
    // share one. Folders of the same name left by processes that are gone are removed.
    const std::string prefix = std::string(name) + ".";
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(root, ignored)) {
        const std::string entryName = entry.path().filename().string();
        if (!entryName.starts_with(prefix)) continue;
        const int pid = std::atoi(entryName.c_str() + prefix.size());
        if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) std::filesystem::remove_all(entry.path(), ignored);
    }
    std::filesystem::path directory = root / (prefix + std::to_string(::getpid()));
    std::filesystem::remove_all(directory);
    std::filesystem::create_directories(directory);
    return directory;
}

}  // namespace cw::test

/// Resolves a path relative to the test data root into `var`; skips the test (fails under CI) when
/// the file is missing.
#define CW_REQUIRE_TEST_DATA(var, relative)                                                         \
    const std::filesystem::path var = ::cw::test::testDataRoot() / (relative);                     \
    if (!std::filesystem::exists(var)) {                                                            \
        if (::cw::test::runningUnderCi()) FAIL() << "missing test data under CI: " << var;          \
        GTEST_SKIP() << "test data not found: " << var << " (set CITYWALL_TEST_DATA)";              \
    }

/// GL needs an X display (./run test starts Xvfb); without one the test is skipped, under CI it fails.
#define CW_REQUIRE_DISPLAY()                                                                  \
    do {                                                                                      \
        const char* display_ = std::getenv("DISPLAY");                                        \
        if (!display_ || !*display_) {                                                        \
            if (::cw::test::runningUnderCi()) FAIL() << "no DISPLAY under CI (./run test starts Xvfb)";   \
            GTEST_SKIP() << "no DISPLAY: run under ./run test or xvfb-run";                   \
        }                                                                                     \
    } while (false)
