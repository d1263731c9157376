// `citywall model mark PHOTO PROJECT.json [--window-size WxH]`: a window on one of the project's
// photos with the model's edges projected over it (issue 15 §4). The user drags a segment along
// an edge of the building and clicks the model edge it shows to link them, solves on demand (S)
// and sees each mark coloured by its residual. Enter writes the marks into PROJECT.json (its
// "edges" only, every other entry kept) and exits 0; Escape exits with kCancelled and writes
// nothing. The interaction is MarkSession's.

#include "Commands.h"
#include "MarkSession.h"
#include "PhotoWindow.h"

#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>
#include <cw/photomodel/ProjectWriter.h>
#include <cw/render/GlWindow.h>
#include <cw/render/PhotoView.h>
#include <cw/textures/PhotoPixels.h>

namespace cw::app {
namespace {

struct MarkOptions {
    std::string photo;
    std::string project;
    std::string windowSize = "1280x800";
};

std::string readText(const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) throw Error(path.string(), "cannot open the project file");
    std::stringstream text;
    text << stream.rdbuf();
    return text.str();
}

/// Which of the project's photos `photo` is (the same file, however the paths are spelt): marks on
/// another photo would be silently wrong.
int photoIndex(const photomodel::Project& project, const std::filesystem::path& photo) {
    const std::filesystem::path folder = project.source.parent_path();
    std::string names;
    for (std::size_t i = 0; i < project.photos.size(); ++i) {
        const std::filesystem::path& image = project.photos[i].image;
        std::error_code error;
        if (std::filesystem::equivalent(image.is_absolute() ? image : folder / image, photo, error)) return static_cast<int>(i);
        names += (i ? ", " : "") + image.string();
    }
    throw Error(photo.string(), "is no photo of " + project.source.string() + " (its photos: " + (names.empty() ? "none" : names) + ")");
}

/// PROJECT.json with the session's marks as its edges, judged by the project reader before a byte
/// is written, then written atomically.
void writeMarks(const MarkOptions& options, const std::string& original, const photomodel::Project& project) {
    const std::string text = photomodel::editedProjectJson(original, project);
    const std::filesystem::path folder = std::filesystem::path(options.project).parent_path();
    const photomodel::Project back = photomodel::parseProject(text, options.project, [&](const std::filesystem::path& camera) {
        return tracking::readCameraJson(camera.is_absolute() ? camera : folder / camera);
    });
    if (back.edges.size() != project.edges.size()) throw Error(options.project, "the edges written do not read back (nothing written)");
    writeFileAtomically(options.project, text);
}

int runMark(const MarkOptions& options) {
    const glm::ivec2 window_px = parseWindowSize(options.windowSize);
    const std::string original = readText(options.project);
    photomodel::Project project = photomodel::readProjectFile(options.project);
    const int photo = photoIndex(project, options.photo);
    const textures::PhotoPixels pixels = textures::loadPhoto(options.photo);
    const tracking::CameraIntrinsics& camera = project.photos[static_cast<std::size_t>(photo)].intrinsics;
    if (camera.width > 0 && (camera.width != pixels.width_px || camera.height != pixels.height_px))
        throw Error(options.photo, "is " + std::to_string(pixels.width_px) + "x" + std::to_string(pixels.height_px) + " px but its camera " +
                                       project.photos[static_cast<std::size_t>(photo)].camera.string() + " is for " +
                                       std::to_string(camera.width) + "x" + std::to_string(camera.height));
    const std::string photoId = project.photos[static_cast<std::size_t>(photo)].id;

    const std::unique_ptr<render::GlWindow> window =
        openPhotoWindow(window_px, "citywall model mark: " + std::filesystem::path(options.photo).filename().string());
    render::PhotoView view = render::PhotoView::create(render::Image{pixels.width_px, pixels.height_px, 4, pixels.rgba});
    MarkSession session(std::move(project), photo, {pixels.width_px, pixels.height_px}, window->framebufferSize());

    glm::ivec2 framebuffer_px = window->framebufferSize();
    bool announced = false;
    MarkOutcome outcome = MarkOutcome::Continue;
    while (outcome != MarkOutcome::Write && outcome != MarkOutcome::Cancel) {
        if (window->shouldClose()) {
            outcome = MarkOutcome::Cancel;
            break;
        }
        outcome = MarkOutcome::Continue;
        for (const render::InputEvent& event : window->takeInput().events) {
            outcome = session.handle(event);
            // Each solve's summary (or its one-line error) goes to stdout too, for scripts and tests.
            if (outcome == MarkOutcome::Solved) {
                std::printf("mark: %s\n", session.message().c_str());
                std::fflush(stdout);
            }
            if (outcome == MarkOutcome::Write || outcome == MarkOutcome::Cancel) break;
        }
        if (window->framebufferSize() != framebuffer_px) {
            framebuffer_px = window->framebufferSize();
            session.fit(framebuffer_px);
        }
        render::PhotoViewFrame frame;
        frame.scale = session.view().scale;
        frame.offset_px = session.view().offset_px;
        frame.showQuad = false;
        frame.overlays = session.overlay();
        frame.magnify = session.drawing();
        if (session.pending_px()) frame.magnifyAt_px = (*session.pending_px())[1];
        frame.status = session.status();
        view.draw(frame, framebuffer_px);
        window->swapBuffers();
        if (!announced) {
            // Once the first frame is up: where the photo is on screen, for scripts (and the tests).
            std::printf("mark: %dx%d photo '%s' in a %dx%d window, scale %.9g offset %.9g %.9g\n", pixels.width_px, pixels.height_px,
                        photoId.c_str(), framebuffer_px.x, framebuffer_px.y, frame.scale, frame.offset_px.x, frame.offset_px.y);
            std::fflush(stdout);
            announced = true;
        }
        if (outcome != MarkOutcome::Write && outcome != MarkOutcome::Cancel) window->waitEvents();
    }
    if (outcome == MarkOutcome::Cancel) {
        std::printf("mark: cancelled, nothing written\n");
        return kCancelled;
    }
    if (!session.edited()) {
        std::printf("mark: the marks are as they were, %s left as it was\n", options.project.c_str());
        return 0;
    }
    writeMarks(options, original, session.project());
    int here = 0;
    for (const photomodel::EdgeObservation& e : session.project().edges) here += e.photo == photo ? 1 : 0;
    std::printf("mark: wrote %zu edges (%d on photo '%s') into %s\n", session.project().edges.size(), here, photoId.c_str(),
                options.project.c_str());
    return 0;
}

}  // namespace

CommandRunner addModelMarkCommand(CLI::App& model) {
    CLI::App* mark = model.add_subcommand(
        "mark", "Link edges in a photo to the model's: draw a segment, click the model edge; solve and see the residuals");
    auto options = std::make_shared<MarkOptions>();
    mark->add_option("photo", options->photo, "One of the project's photos")->required()->check(CLI::ExistingFile);
    mark->add_option("project", options->project, "The project (PROJECT.json); Enter writes its edges")->required()->check(CLI::ExistingFile);
    mark->add_option("--window-size", options->windowSize, "The window's size, WIDTHxHEIGHT (default 1280x800)");
    return [options]() { return runMark(*options); };
}

}  // namespace cw::app
