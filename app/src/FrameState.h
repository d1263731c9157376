#pragma once
// One frame of the viewer as data: everything that reaches the picture and is decided once per
// frame (navigation's T_wall_city, the head, the eye separation and comfort stereo's rig, the LOA
// and its cross-fade, the dynamic landmarks' scales and displacements, the pointed landmark, the
// status line, the effects). Rank 0 measures comfort stereo's depth and decides the rig alone.
// A cluster's rank 0 decides it and broadcasts it; every rank, and the single-process viewer too,
// draws each screen from it alone (frameViewOf()), so that a wall on several nodes shows the same
// picture as one process by construction (issue 16).
//
// The wire format is explicit (little-endian, fixed field order, no padding), 391 bytes plus 28 a
// dynamic landmark (the seed's ten: 671 bytes), fixed for a run, since every rank holds the same
// scene. decodeFrameState() refuses anything else with one line.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cw/render/DynamicLandmarks.h>
#include <cw/render/Renderer.h>
#include <cw/render/StereoViews.h>
#include <cw/scene/SceneFile.h>

namespace cw::app {

/// What a frame shows of one dynamic landmark: its LandmarkInstance as the layout computed it, less
/// the feature id (the scene's table has it).
struct LandmarkState {
    float offset_m[2] = {0.0f, 0.0f};
    float scale = 1.0f;
    float radius_m = 0.0f;
    float clipCentre_m[2] = {0.0f, 0.0f};
    float distance_m = 0.0f;

    friend bool operator==(const LandmarkState&, const LandmarkState&) = default;
};

struct FrameState {
    static constexpr std::size_t kStatusBytes = 128;

    std::uint64_t frame = 0;
    double time_s = 0.0;
    glm::dmat4 T_wall_city{1.0};
    render::HeadPose head;
    double ipd_m = 0.0;
    double near_wall_m = 0.05;
    render::StereoMode stereo = render::StereoMode::Mono;
    std::uint32_t loaFrom = 1, loaTo = 1;
    float loaBlend = 0.0f;
    std::uint32_t effects = 0;        ///< effectBits() of the renderer's effects
    std::int32_t pointedLandmark = -1;  ///< index into the scene's dynamic landmarks, -1: none
    bool stop = false;                 ///< rank 0 ends the run after this frame
    std::string status;                ///< at most kStatusBytes - 1 bytes (longer is cut)
    std::vector<LandmarkState> landmarks;  ///< one per dynamic landmark of the scene, or none (LOA 0)
    /// Comfort stereo (render/ComfortStereo.h) in a stereo mode: zero parallax at comfortFocus_city_m
    /// and the eyes comfortEyeSeparation_city_m apart instead of ipd_m with zero parallax on the
    /// screen. Both are 0 while it is off (the physical eyes).
    bool comfort = false;
    double comfortEyeSeparation_city_m = 0.0;
    double comfortFocus_city_m = 0.0;
};

/// Equal on the wire: every field bit for bit (the status as far as it is sent).
bool operator==(const FrameState& a, const FrameState& b);

/// Effects as bits, in the order of their declaration.
std::uint32_t effectBits(const render::Effects& effects) noexcept;

/// The encoded size of a state with `landmarks` dynamic landmarks.
std::size_t frameStateBytes(std::size_t landmarks) noexcept;

/// The wire format; `state.landmarks.size()` landmarks.
std::vector<std::uint8_t> encodeFrameState(const FrameState& state);

/// \throws cw::Error "frame state: ..." (one line) for a buffer that is not a state with exactly
/// `landmarks` dynamic landmarks or none: a wrong size, a bad magic, an unknown stereo mode, a
/// non-finite number, a status without its terminator, a comfort rig without a positive focus.
FrameState decodeFrameState(std::span<const std::uint8_t> bytes, std::size_t landmarks);

/// FNV-1a over the encoded state: what the ranks compare every 60 frames.
std::uint64_t frameStateHash(const FrameState& state);

/// The renderer's landmark instances of `state`, filled in from the scene's table.
std::vector<render::LandmarkInstance> landmarkInstancesOf(const FrameState& state, std::span<const scene::SceneDynamicLandmark> table);

/// What the wall's screen number `screenIndex`, `screen`, shows of `state` (the pointed landmark is
/// named on screen 0 alone, where the pointer is). `state`, `instances` (landmarkInstancesOf(state,
/// ...)) and `labels` (the scene's labels of its dynamic landmarks) must outlive the view, which
/// points into them.
render::FrameView frameViewOf(const FrameState& state, const render::Screen& screen, std::size_t screenIndex,
                              std::span<const render::LandmarkInstance> instances, std::span<const std::string_view> labels);

}  // namespace cw::app
