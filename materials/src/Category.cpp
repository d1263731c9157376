#include <cw/materials/Category.h>

#include <array>

namespace cw::materials {
namespace {

constexpr std::array<std::string_view, kCategoryCount> kNames{"wall", "ground_window", "upper_window",
                                                              "door", "roof", "glass"};

}  // namespace

std::string_view categoryName(Category category) noexcept {
    const auto index = static_cast<std::size_t>(category);
    return index < kNames.size() ? kNames[index] : std::string_view{};
}

std::optional<Category> categoryFromName(std::string_view name) noexcept {
    for (std::size_t i = 0; i < kNames.size(); ++i) {
        if (kNames[i] == name) return static_cast<Category>(i);
    }
    return std::nullopt;
}

}  // namespace cw::materials
