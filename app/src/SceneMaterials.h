#pragma once
// The realistic half of a scene (seed 001 §3): a style and materials drawn per building (seeded by
// its id, overrides first), the window width its facade is split by, and the library baked into
// the scene's texture layers and material and facade tables.

#include "SceneBaking.h"

#include <cw/generalization/CityModel.h>
#include <cw/generalization/facades.h>
#include <cw/materials/FacadeDraw.h>
#include <cw/materials/MaterialLibrary.h>
#include <cw/materials/MaterialOverrides.h>
#include <cw/materials/TextureBake.h>

#include <vector>

namespace cw::app {

/// Per building of city.buildings: its drawn (or overridden) materials.
std::vector<materials::BuildingMaterials> drawCityMaterials(const generalization::CityModel& city,
                                                            const materials::MaterialLibrary& library,
                                                            const materials::MaterialOverrides& overrides);

/// Per building: the real width of its upper window tile (else ground window, else 2.5 m).
std::vector<double> windowWidths(const materials::MaterialLibrary& library,
                                 const std::vector<materials::BuildingMaterials>& drawn);

/// The scene's facades (one per building), materials and texture layers.
SceneMaterials sceneMaterials(const materials::MaterialLibrary& library, materials::BakedTextures baked,
                              const std::vector<materials::BuildingMaterials>& drawn,
                              const std::vector<generalization::FacadeLayout>& layouts);

}  // namespace cw::app
