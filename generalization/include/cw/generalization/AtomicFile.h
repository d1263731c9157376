#pragma once
/// \file
/// Writing a file so that readers see the old content or the whole new content, never a part.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string_view>

namespace cw::generalization {

/// Writes bytes to a temporary file beside path, flushes it and renames it over path.
/// \throws std::runtime_error naming path when any step fails; the temporary is removed.
void writeFileAtomically(const std::filesystem::path& path, std::span<const std::byte> bytes);
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

/// For writers that need a path to write to (cairo, tinygltf): produce() writes the temporary
/// file it is given; on success it is renamed over path, on an exception it is removed.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& produce);

}  // namespace cw::generalization
