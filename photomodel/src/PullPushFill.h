#pragma once
// Fills the holes of an image from its known pixels (Gortler et al.'s pull-push, 1996): means of
// the known pixels over ever coarser 2 x 2 blocks ("pull"), then every pixel not fully known takes
// the coarser level's colour for what it lacks ("push"). Smooth, fast, and it never reaches
// outside the image, so a chart's holes and gutter take only the chart's own colours.

#include <vector>

#include <glm/glm.hpp>

namespace cw::photomodel::detail {

/// `colour` and `weight` are width x height, rows first; weight in [0, 1] says how known a pixel
/// is. Afterwards every pixel with weight < 1 is blended towards its surroundings; where nothing
/// at all is known, `colour` is left as it was.
void pullPushFill(std::vector<glm::vec3>& colour, const std::vector<float>& weight, int width, int height);

}  // namespace cw::photomodel::detail
