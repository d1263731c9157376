#pragma once
// Drawing the materials of a given style: shared by drawBuildingMaterials and the overrides (a replaced
// style draws its materials with the building's own seed).

#include <cstdint>

#include <cw/materials/FacadeDraw.h>

namespace cw::materials::detail {

/// Materials drawn from `style` as drawBuildingMaterials would after drawing that style from `seed`.
BuildingMaterials drawWithStyle(const MaterialLibrary& library, std::uint32_t style, std::uint64_t seed);

}  // namespace cw::materials::detail
