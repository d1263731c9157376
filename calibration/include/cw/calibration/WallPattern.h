#pragma once
/// \file
/// The AprilTag patterns `citywall calibrate pattern` shows on the screens of a wall, one per
/// screen, so that photos of them register the screens (WallRegistration.h):
///
///     const auto patterns = planWallPatterns(screens);  // ids consecutive over the screens
///     for (const ScreenPattern& pattern : patterns) show(pattern.screenName, renderPattern(pattern));
///
/// Each pattern is a `tags:` board (Board.h) in screen pixels, centred on the screen with a white
/// margin: tag edge about 1/8 of the screen's smaller side, a whole number of pixels per code cell
/// (at least kMinPatternCell_px), a gap of half a tag between tags. Tag ids run on from one screen
/// to the next in wall order, so a photo that shows several screens tells them apart.
///
/// Screen pixel frame: x right, y down as the image is shown, in pixel *edges*: (0, 0) is the
/// top-left corner of the top-left pixel and (width_px, height_px) the bottom-right corner of the
/// screen, so the screen's corners pc, pb, pa are (0, 0), (width_px, height_px), (0, height_px).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <cw/calibration/Board.h>

namespace cw::calibration {

/// A screen of the wall as calibration sees it (the app converts cw::render::WallScreen into it).
struct ScreenToCalibrate {
    std::string name;
    glm::dvec3 pa_m{0.0};  ///< lower-left corner as seen by the user, wall frame, metres
    glm::dvec3 pb_m{0.0};  ///< lower-right corner
    glm::dvec3 pc_m{0.0};  ///< upper-left corner
    int width_px = 0;      ///< the screen's viewport in window pixels
    int height_px = 0;
    /// The corners were surveyed: registration keeps them and takes frame and scale from them.
    bool measured = false;
};

/// The smallest code cell a pattern uses (a tag edge of 8 cells is then 64 px).
inline constexpr int kMinPatternCell_px = 8;

/// One screen's pattern.
struct ScreenPattern {
    std::string screenName;
    int width_px = 0;   ///< the pattern image: the screen's viewport
    int height_px = 0;
    /// The tag board in pixels (size = tag edge in px, ids firstId..); its frame is the screen's
    /// pixel frame shifted by origin_px.
    BoardSpec board;
    glm::ivec2 origin_px{0};  ///< the first tag's outer top-left corner in the screen pixel frame
    int cell_px = 0;          ///< pixels per tag36h11 code cell (the tag edge is 8 cells)
};

/// A known corner of a pattern: tag `id` corner `corner` (libapriltag's order, as Board.h) at
/// `p_px` in the screen pixel frame (pixel edges, see above).
struct PatternCorner {
    int id = 0;
    int corner = 0;
    glm::dvec2 p_px{0.0};
};

/// 8-bit grey pixels, rows top to bottom, no padding.
struct GrayImage {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint8_t> pixels;
};

/// The patterns of `screens` in the same order. Throws cw::Error naming the screen ("screen 'left':
/// ...") when it has no pixels or is too small for a 2 x 2 board of kMinPatternCell_px tags, or
/// when the wall needs more tags than tag36h11's 587 codes.
std::vector<ScreenPattern> planWallPatterns(std::span<const ScreenToCalibrate> screens);

/// Every tag corner of `pattern` in its screen's pixel frame.
std::vector<PatternCorner> patternCorners(const ScreenPattern& pattern);

/// The pattern as shown: white background, black code cells drawn pixel-exact (no filtering), so
/// that the corners are exactly patternCorners().
GrayImage renderPattern(const ScreenPattern& pattern);

}  // namespace cw::calibration
