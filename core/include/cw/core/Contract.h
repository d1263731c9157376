#pragma once
/// \file
/// Contract checks. A violated contract is a bug in the caller, not an input error (those throw
/// cw::Error): it prints the message with file and line and aborts, in every build type, because
/// a wrong index into a mapped scene file or a GPU buffer corrupts far more than an abort does.
///
///     CW_ASSERT(width_px > 0, "render::GBuffer::resize(): size must be non-zero");
///     CW_EXPECT(slot < kMaxTargets);   // the condition is the message
///
/// Both are cheap (one branch) and stay on in release builds. Checks too slow for release (a full
/// mesh validation) go under CW_DEBUG_ASSERT, which compiles to nothing with NDEBUG. The condition
/// must not have side effects: CW_DEBUG_ASSERT does not evaluate it in release builds.

namespace cw::detail {
[[noreturn]] void contractViolated(const char* condition, const char* message, const char* file, int line) noexcept;
}  // namespace cw::detail

#define CW_ASSERT(condition, message)                                                                \
    do {                                                                                             \
        if (!(condition)) [[unlikely]]                                                               \
            ::cw::detail::contractViolated(#condition, message, __FILE__, __LINE__);                 \
    } while (false)

#define CW_EXPECT(condition) CW_ASSERT(condition, nullptr)

#ifdef NDEBUG
#define CW_DEBUG_ASSERT(condition, message) \
    do {                                    \
    } while (false)
#else
#define CW_DEBUG_ASSERT(condition, message) CW_ASSERT(condition, message)
#endif
