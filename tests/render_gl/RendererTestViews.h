#pragma once
// What the renderer's GL tests share: a small output, a camera looking north from the desktop
// head, the desktop views and a renderer with test settings.

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <cw/render/ImageFile.h>
#include <cw/render/Renderer.h>
#include <cw/render/StereoViews.h>
#include <cw/scene/SceneFile.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace cw::test {

inline constexpr int kWidth_px = 160;
inline constexpr int kHeight_px = 120;

/// City to wall for an eye at eye_city looking north, level: city x -> wall x, city z -> wall y,
/// city y -> wall -z, with eye_city at the desktop head.
inline glm::dmat4 lookingNorth(const glm::dvec3& eye_city) {
    glm::dmat4 R_wall_city(1.0);
    R_wall_city[1] = {0.0, 0.0, -1.0, 0.0};
    R_wall_city[2] = {0.0, 1.0, 0.0, 0.0};
    return glm::translate(glm::dmat4(1.0), render::desktopHead().position_wall_m) * R_wall_city *
           glm::translate(glm::dmat4(1.0), -eye_city);
}

inline render::FrameView frameOf(render::StereoMode mode, const glm::dmat4& T_wall_city, int width_px = kWidth_px,
                                 int height_px = kHeight_px, const render::Screen* screen = nullptr) {
    render::FrameView view;
    view.eyes = render::stereoViews(screen ? *screen : render::desktopScreen(width_px, height_px), render::desktopHead(),
                                    render::kDefaultIpd_m, mode, 0.05, 1e4);
    view.T_wall_city = T_wall_city;
    return view;
}

inline std::unique_ptr<render::Renderer> makeRenderer(const scene::SceneFile& scene, render::StereoMode mode,
                                                      const render::Effects& fx, int width_px = kWidth_px,
                                                      int height_px = kHeight_px) {
    render::RendererSettings settings;
    settings.stereo = mode;
    settings.width_px = width_px;
    settings.height_px = height_px;
    settings.effects = fx;
    settings.shadowMapSize_px = 512;
    return render::Renderer::create(scene, settings);
}

/// With CW_RENDERER_TEST_DUMP set, writes `image` as <that directory>/<name>.png for a human to look at.
inline void dumpImage(const char* name, const render::Image& image) {
    const char* directory = std::getenv("CW_RENDERER_TEST_DUMP");
    if (!directory || !*directory) return;
    render::writeImage(std::filesystem::path(directory) / (std::string(name) + ".png"), image);
}

}  // namespace cw::test
