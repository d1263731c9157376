// `citywall texture pick PHOTO [--graph GRAPH.json --node ID] [--window-size WxH]`: a window on
// the photo (the rectify node's input, so undistorted where that is an undistort node) where the
// user drags the facade's four corners, with a magnifier and the rectified result live, starting
// from the node's corners or the proposal of cw/textures/FacadeQuad.h. Enter writes the corners
// into the node (or prints them as JSON without --graph) and exits 0; Escape exits with
// kCancelled and writes nothing.

#include "Commands.h"
#include "PhotoWindow.h"
#include "PickSession.h"

#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>

#include <cw/core/Error.h>
#include <cw/render/GlWindow.h>
#include <cw/render/PhotoView.h>
#include <cw/textures/RectifyPick.h>

namespace cw::app {
namespace {

struct PickOptions {
    std::string photo;
    std::string graph;
    std::string node;
    std::string windowSize = "1280x800";
};

// What the window shows and where the corners start, from the graph node or the photo alone.
struct PickInput {
    textures::PhotoPixels photo;
    std::optional<textures::Quad_px> corners_px;
    double previewAspect = 0.0;  // 0: from the quad's sides
};

PickInput readInput(const PickOptions& options) {
    PickInput input;
    if (options.graph.empty()) {
        input.photo = textures::loadPhoto(options.photo);
        return input;
    }
    const textures::RectifyPick pick = textures::readRectifyPick(options.graph, options.node);
    // The photo named on the command line must be the one the node rectifies: corners picked on
    // another photo would silently be wrong.
    std::error_code error;
    bool upstream = false;
    for (const std::filesystem::path& file : pick.photos) upstream = upstream || std::filesystem::equivalent(file, options.photo, error);
    if (!upstream)
        throw Error(options.photo, "is not the photo node '" + options.node + "' of " + options.graph + " rectifies");
    input.photo = textures::nodeResult(options.graph, pick.inputId);
    input.corners_px = pick.corners_px;
    input.previewAspect = pick.size_m[0] / pick.size_m[1];
    return input;
}

// A rectangle inset by a fifth: where the corners start when the photo offers no quad.
textures::Quad_px insetQuad(const textures::PhotoPixels& photo) {
    const double x0 = 0.2 * photo.width_px, x1 = 0.8 * photo.width_px, y0 = 0.2 * photo.height_px, y1 = 0.8 * photo.height_px;
    return {glm::dvec2(x0, y0), glm::dvec2(x1, y0), glm::dvec2(x1, y1), glm::dvec2(x0, y1)};
}

double quadAspect(const textures::Quad_px& q) {
    const double width = 0.5 * (glm::length(q[1] - q[0]) + glm::length(q[2] - q[3]));
    const double height = 0.5 * (glm::length(q[3] - q[0]) + glm::length(q[2] - q[1]));
    return height > 0.0 ? width / height : 1.0;
}

std::string cornersJson(const textures::Quad_px& q) {
    std::string json = "{\"corners_px\": [";
    for (std::size_t i = 0; i < 4; ++i) {
        char pair[64];
        std::snprintf(pair, sizeof pair, "%s[%.2f, %.2f]", i ? ", " : "", q[i].x, q[i].y);
        json += pair;
    }
    return json + "]}";
}

render::Image imageOf(const textures::PhotoPixels& photo) {
    return render::Image{photo.width_px, photo.height_px, 4, photo.rgba};
}

int runPick(const PickOptions& options) {
    const glm::ivec2 window_px = parseWindowSize(options.windowSize);
    PickInput input = readInput(options);
    const textures::PhotoPixels& photo = input.photo;
    const auto propose = [&photo](std::optional<glm::dvec2> click_px) -> std::optional<textures::Quad_px> {
        const std::optional<textures::FacadeQuadProposal> proposal = textures::proposeFacadeQuad(photo, click_px);
        if (!proposal) return std::nullopt;
        return proposal->corners_px;
    };
    const textures::Quad_px start = input.corners_px ? *input.corners_px : propose(std::nullopt).value_or(insetQuad(photo));

    const std::unique_ptr<render::GlWindow> window =
        openPhotoWindow(window_px, "citywall texture pick: " + std::filesystem::path(options.photo).filename().string());
    render::PhotoView view = render::PhotoView::create(imageOf(photo));
    PickSession session({photo.width_px, photo.height_px}, start, window->framebufferSize(), propose);

    glm::ivec2 framebuffer_px = window->framebufferSize();
    bool announced = false;
    PickOutcome outcome = PickOutcome::Continue;
    while (outcome == PickOutcome::Continue) {
        if (window->shouldClose()) {
            outcome = PickOutcome::Cancel;
            break;
        }
        const render::InputState taken = window->takeInput();
        for (const render::InputEvent& event : taken.events)
            if (outcome == PickOutcome::Continue) outcome = session.handle(event);
        if (window->framebufferSize() != framebuffer_px) {
            framebuffer_px = window->framebufferSize();
            session.fit(framebuffer_px);
        }
        render::PhotoViewFrame frame;
        frame.scale = session.view().scale;
        frame.offset_px = session.view().offset_px;
        frame.corners_px = session.corners_px();
        frame.activeCorner = session.activeCorner();
        frame.magnify = session.dragging();
        frame.previewAspect = input.previewAspect > 0.0 ? input.previewAspect : quadAspect(session.corners_px());
        frame.status = "drag corners | click: propose around | P propose | arrows nudge | Backspace undo | Enter write | Esc cancel";
        if (!session.message().empty()) frame.status = session.message() + "  |  " + frame.status;
        view.draw(frame, framebuffer_px);
        window->swapBuffers();
        if (!announced) {
            // Once the first frame is up: where the photo is on screen, for scripts (and the tests).
            std::printf("pick: %dx%d photo in a %dx%d window, scale %.9g offset %.9g %.9g\n", photo.width_px, photo.height_px,
                        framebuffer_px.x, framebuffer_px.y, frame.scale, frame.offset_px.x, frame.offset_px.y);
            std::fflush(stdout);
            announced = true;
        }
        window->waitEvents();
    }
    if (outcome == PickOutcome::Cancel) {
        std::printf("pick: cancelled, nothing written\n");
        return kCancelled;
    }
    if (options.graph.empty()) {
        std::printf("%s\n", cornersJson(session.corners_px()).c_str());
    } else {
        textures::writeRectifyCorners(options.graph, options.node, session.corners_px());
        std::printf("pick: wrote %s into node '%s' of %s\n", cornersJson(session.corners_px()).c_str(), options.node.c_str(),
                    options.graph.c_str());
    }
    return 0;
}

}  // namespace

CommandRunner addTexturePickCommand(CLI::App& texture) {
    CLI::App* pick = texture.add_subcommand(
        "pick", "Drag a facade's four corners on a photo (proposed from its lines) into a rectify node, with a live preview");
    auto options = std::make_shared<PickOptions>();
    pick->add_option("photo", options->photo, "The photo (with --graph: the one the node rectifies)")->required()->check(CLI::ExistingFile);
    CLI::Option* graph = pick->add_option("--graph", options->graph, "The texture graph whose rectify node gets the corners");
    CLI::Option* node = pick->add_option("--node", options->node, "The rectify node's id");
    graph->needs(node);
    node->needs(graph);
    pick->add_option("--window-size", options->windowSize, "The window's size, WIDTHxHEIGHT (default 1280x800)");
    return [options]() { return runPick(*options); };
}

}  // namespace cw::app
