#pragma once
// A photo as a mip pyramid, sampled in linear light: a texel that covers many of a close photo's
// pixels reads the level where it covers about one, instead of aliasing. Levels are 2 x 2 means in
// linear light (what a texel's area integrates), stored sRGB-encoded in 8 bits like the photo.

#include <vector>

#include <glm/glm.hpp>

#include <cw/textures/PhotoPixels.h>

namespace cw::photomodel::detail {

class PhotoPyramid {
public:
    /// Builds the levels above `photo` (which must outlive the pyramid) down to a side of 8 pixels.
    explicit PhotoPyramid(const textures::PhotoPixels& photo);

    /// Linear RGB at `p_px` (level 0 pixels, centres at integers), from the level where one pixel
    /// spans about `footprint_px` of level 0, bilinearly; edges clamp.
    glm::dvec3 linear(const glm::dvec2& p_px, double footprint_px) const;

private:
    struct Level {
        int width = 0, height = 0;
        const std::uint8_t* rgba = nullptr;
    };
    std::vector<Level> m_levels;
    std::vector<std::vector<std::uint8_t>> m_storage;  // levels 1..
};

}  // namespace cw::photomodel::detail
