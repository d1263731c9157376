#include <cw/core/Error.h>

namespace cw {
namespace {

std::string joined(std::string_view where, std::string_view what) {
    std::string message;
    message.reserve(where.size() + 2 + what.size());
    if (!where.empty()) message.append(where).append(": ");
    message.append(what);
    return oneLine(message);
}

}  // namespace

std::string oneLine(std::string_view text) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte >= 0x20 && byte != 0x7f) {
            out += c;
        } else {
            out += "\\x";
            out += kHex[byte >> 4];
            out += kHex[byte & 0xf];
        }
    }
    return out;
}

Error::Error(std::string_view where, std::string_view what)
    : std::runtime_error(joined(where, what)), m_where(where) {}

Error::Error(const std::string& message) : std::runtime_error(oneLine(message)) {}

}  // namespace cw
