#pragma once
// The rendered preview of a material library: one building per style, textured, through the real
// pipeline (a generated GeoJSON with one footprint per style, a --material-overrides file that
// fixes each footprint's style, `preprocess`, then `view --headless` along a camera path that
// stops in front of each building in turn).

#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include <cw/materials/MaterialLibrary.h>
#include <cw/render/ImageFile.h>

namespace cw::app {

struct StylePreviewOptions {
    glm::ivec2 frame_px{320, 400};   ///< one building's frame
    std::uint32_t textureSize_px = 512;
    bool quiet = true;
};

/// One building of a style as it was rendered.
struct StyleFrame {
    std::string style;
    /// The materials the building got, "category material" per drawn category (wall first).
    std::vector<std::string> materials;
    render::Image frame;  ///< RGB or RGBA, frame_px
};

/// Renders one building per style of `library`, in style order, headless (a hidden window under
/// $DISPLAY). Works in a temporary folder, removed afterwards. \throws cw::Error with one line
/// (the pipeline's, the renderer's, or a style that did not reach its building).
std::vector<StyleFrame> renderStylePreview(const materials::MaterialLibrary& library, const StylePreviewOptions& options);

}  // namespace cw::app
