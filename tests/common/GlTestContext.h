#pragma once
// A hidden GL 4.5 core window for GL tests (Xvfb + Mesa llvmpipe under ./run test): one per test
// binary, made on first use. Without a display the test is skipped, except under CI, where that fails.

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <cw/core/Error.h>
#include <cw/render/GlWindow.h>

#include "TestData.h"

namespace cw::test {

/// The shared hidden window, or nullptr with the reason in `error` (no display: CW_REQUIRE_GL
/// skips the test, so the cw::Error of GlWindow::create() is kept as a reason, not thrown).
inline cw::render::GlWindow* glTestWindow(std::string& error) {
    static std::string creationError;
    static std::unique_ptr<cw::render::GlWindow> window = []() -> std::unique_ptr<cw::render::GlWindow> {
        cw::render::WindowOptions options;
        options.width_px = 64;
        options.height_px = 64;
        options.visible = false;
        options.vsync = false;
        options.debugContext = true;
        try {
            return cw::render::GlWindow::create(options);
        } catch (const cw::Error& failure) {
            creationError = failure.what();
            return nullptr;
        }
    }();
    error = creationError;
    return window.get();
}

}  // namespace cw::test

/// Skips the test (fails under CI) when no GL 4.5 context can be made.
#define CW_REQUIRE_GL()                                                                      \
    do {                                                                                     \
        std::string glError_;                                                                \
        if (!::cw::test::glTestWindow(glError_)) {                                           \
            if (::cw::test::runningUnderCi()) FAIL() << "no GL 4.5 context under CI: " << glError_; \
            GTEST_SKIP() << "no GL 4.5 context: " << glError_;                               \
        }                                                                                    \
    } while (false)
