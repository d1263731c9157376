#include <cw/core/Error.h>

namespace cw {
namespace {

std::string joined(std::string_view where, std::string_view what) {
    std::string message;
    message.reserve(where.size() + 2 + what.size());
    if (!where.empty()) message.append(where).append(": ");
    message.append(what);
    return message;
}

}  // namespace

Error::Error(std::string_view where, std::string_view what)
    : std::runtime_error(joined(where, what)), m_where(where) {}

Error::Error(const std::string& message) : std::runtime_error(message) {}

}  // namespace cw
