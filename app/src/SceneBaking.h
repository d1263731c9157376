#pragma once
// From the generalization's plain results to the render module's scene-file layout: the one place
// that knows both, so neither module depends on the other.

#include <cw/generalization/bake.h>
#include <cw/scene/SceneFile.h>

namespace cw::app {

scene::SceneData toSceneData(const generalization::CityModel& city,
                              const generalization::GeneralizedCity& generalized,
                              const std::vector<generalization::FeatureMesh>& meshes);

}  // namespace cw::app
