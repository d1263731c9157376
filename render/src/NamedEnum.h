#pragma once
/// \file
/// Enums named on the command line and in files (stereo modes, navigation modes): one table per
/// enum, one parser and one printer for all of them.

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace cw::render::detail {

template <typename Enum>
struct EnumName {
    Enum value;
    std::string_view name;
};

/// The value named `text`, or std::nullopt and "unknown <what> 'text' (expected one of a b c)".
template <typename Enum>
std::optional<Enum> parseEnumName(std::span<const EnumName<Enum>> names, std::string_view text, std::string_view what,
                                  std::string& error) {
    for (const EnumName<Enum>& entry : names)
        if (entry.name == text) return entry.value;
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
    error.assign("unknown ");
    error.append(what);
    error.append(" '");
    error.append(text);
    error.append("' (expected one of");
    for (const EnumName<Enum>& entry : names) {
        error.push_back(' ');
        error.append(entry.name);
    }
    error.push_back(')');
    return std::nullopt;
}

template <typename Enum>
std::string_view enumName(std::span<const EnumName<Enum>> names, Enum value) noexcept {
    for (const EnumName<Enum>& entry : names)
        if (entry.value == value) return entry.name;
    return "unknown";
}

}  // namespace cw::render::detail
