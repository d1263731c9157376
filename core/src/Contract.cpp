#include <cw/core/Contract.h>

#include <cstdio>
#include <cstdlib>

namespace cw::detail {

void contractViolated(const char* condition, const char* message, const char* file, int line) noexcept {
    if (message) std::fprintf(stderr, "%s:%d: contract violated: %s (%s)\n", file, line, message, condition);
    else std::fprintf(stderr, "%s:%d: contract violated: %s\n", file, line, condition);
    std::fflush(stderr);
    std::abort();
}

}  // namespace cw::detail
