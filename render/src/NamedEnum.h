#pragma once
/// \file
/// Enums named on the command line and in files (stereo modes, navigation modes): one table per
/// enum, one parser and one printer for all of them.

#include <span>
#include <string>
#include <string_view>

#include <cw/core/Error.h>

namespace cw::render::detail {

template <typename Enum>
struct EnumName {
    Enum value;
    std::string_view name;
};

/// The value named `text`; throws cw::Error "unknown <what> 'text' (expected one of a b c)" when no
/// entry has that name.
template <typename Enum>
Enum parseEnumName(std::span<const EnumName<Enum>> names, std::string_view text, std::string_view what) {
    for (const EnumName<Enum>& entry : names)
        if (entry.name == text) return entry.value;
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
    std::string message("unknown ");
    message.append(what);
    message.append(" '");
    message.append(text);
    message.append("' (expected one of");
    for (const EnumName<Enum>& entry : names) {
        message.push_back(' ');
        message.append(entry.name);
    }
    message.push_back(')');
    throw Error(message);
}

template <typename Enum>
std::string_view enumName(std::span<const EnumName<Enum>> names, Enum value) noexcept {
    for (const EnumName<Enum>& entry : names)
        if (entry.value == value) return entry.name;
    return "unknown";
}

}  // namespace cw::render::detail
