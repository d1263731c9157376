// `citywall bench render`: our headless stereo frames of a Berlin-size city beside OpenSceneGraph's
// osgviewer drawing the same triangles (exported as OBJ) at the same size and stereo split.

#include "Commands.h"

#include <cw/core/Error.h>
#include "ObjExport.h"
#include "Pipeline.h"
#include "Viewer.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace cw::app {
namespace {

// The reference on this machine's llvmpipe: 62k extruded buildings (620k triangles) as OBJ.
constexpr double kReferenceOsgLoad_s = 143.0;
constexpr double kReferenceOsgFrame_ms = 100.0;
constexpr double kTargetLoadRatio = 100.0;
constexpr std::uint32_t kTargetDrawCallsPerEye = 200;

struct RenderBenchOptions {
    std::string input = "synthetic:berlin";
    std::filesystem::path workDirectory = std::filesystem::temp_directory_path() / "citywall-bench";
    std::string size = "1920x1080";
    std::vector<std::uint32_t> loas{1, 4};
    int frames = 30;
    // osgviewer's OBJ load takes minutes and varies by seconds between runs; the runs must differ by
    // enough frames that their time, not that variance, is what the subtraction measures.
    std::vector<int> osgFrames{2, 42};
    bool skipOsg = false;
    std::string effects = "all";
};

bool haveProgram(const char* name) {
    return std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0;
}

/// Wall time of one osgviewer run that stops after `frames` frames, seconds.
double timeOsgviewer(const std::filesystem::path& obj, int frames, int width, int height) {
    std::ostringstream command;
    command << "OSG_RUN_FRAME_COUNT=" << frames << " osgviewer --window 0 0 " << width << ' ' << height
            << " --stereo HORIZONTAL_SPLIT '" << obj.string() << "' >/dev/null 2>&1";
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.str().c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (status != 0) throw Error("osgviewer failed on " + obj.string() + " (exit status " + std::to_string(status) + ")");
    return seconds;
}

struct OsgFigures {
    double frame_ms = 0.0;
    double load_s = 0.0;
};

OsgFigures measureOsgviewer(const std::filesystem::path& obj, const std::vector<int>& frames, int width, int height) {
    const double shortRun_s = timeOsgviewer(obj, frames[0], width, height);
    const double longRun_s = timeOsgviewer(obj, frames[1], width, height);
    OsgFigures figures;
    figures.frame_ms = (longRun_s - shortRun_s) / (frames[1] - frames[0]) * 1000.0;
    figures.load_s = shortRun_s - frames[0] * figures.frame_ms / 1000.0;
    return figures;
}

int runRenderBench(const RenderBenchOptions& bench) {
    if (bench.osgFrames.size() != 2 || bench.osgFrames[0] < 1 || bench.osgFrames[1] <= bench.osgFrames[0])
        throw Error("--osg-frames wants two frame counts, the second larger, e.g. 2,42");
    std::filesystem::create_directories(bench.workDirectory);

    // The scene: preprocessed once and reused while inputs and options are unchanged.
    PreprocessOptions preprocess;
    preprocess.inputs = {bench.input};
    preprocess.output = bench.workDirectory / "bench.cwscene";
    preprocess.quiet = true;
    const PreprocessResult baked = runPreprocess(preprocess);
    std::fprintf(stderr, "bench render: scene %s (%s)\n", preprocess.output.c_str(), baked.reused ? "reused" : "baked now");

    ViewOptions view;
    view.scene = preprocess.output;
    view.headless = true;
    view.frames = bench.frames;
    view.quiet = true;
    view.view.stereo = render::StereoMode::SideBySide;
    view.effects = withContext("--effects", [&] { return render::parseEffects(bench.effects); });
    int width = 0;
    int height = 0;
    if (std::sscanf(bench.size.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 || height <= 0)
        throw Error("--size '" + bench.size + "': expected WIDTHxHEIGHT");
    view.size_px = {width, height};

    const bool osg = !bench.skipOsg && haveProgram("osgviewer");
    if (!bench.skipOsg && !osg) std::fprintf(stderr, "bench render: osgviewer not found (Debian package openscenegraph): ours only\n");
    const LoadedScene loaded = loadScene(preprocess.output);

    struct Row {
        std::uint32_t loa;
        std::size_t triangles;
        HeadlessResult ours;
        std::optional<OsgFigures> osg;
    };
    std::vector<Row> rows;
    for (const std::uint32_t loa : bench.loas) {
        view.view.fixedLoa = loa;
        Row row{loa, 0, runHeadless(view), std::nullopt};
        const std::filesystem::path obj = bench.workDirectory / ("loa" + std::to_string(loa) + ".obj");
        row.triangles = writeLoaObj(loaded.scene, loa, obj).triangles;
        std::fprintf(stderr, "bench render: LOA %u: ours %.1f ms per frame; %s written\n", loa, row.ours.statistics.median_ms(),
                     obj.c_str());
        if (osg) row.osg = measureOsgviewer(obj, bench.osgFrames, width, height);
        rows.push_back(std::move(row));
    }

    std::printf("citywall bench render: %s, %dx%d side-by-side stereo, effects %s, %d frames, on %s\n", bench.input.c_str(),
                width, height, render::toString(view.effects).c_str(), bench.frames,
                rows.empty() ? "?" : rows.front().ours.glRenderer.c_str());
    std::printf("%-4s %10s | %12s %10s %12s | %12s %9s | %10s %12s %9s\n", "LOA", "triangles", "ours ms/frm", "draws/eye",
                "tris drawn", "osg ms/frm", "osg/ours", "ours load", "osg load", "osg/ours");
    bool met = true;
    for (const Row& row : rows) {
        const FrameStatistics& s = row.ours.statistics;
        const double ourLoad_s = (row.ours.read_ms + row.ours.upload_ms) / 1000.0;
        met = met && s.medianDrawCalls() / 2 < kTargetDrawCallsPerEye;
        if (row.osg) met = met && s.median_ms() <= row.osg->frame_ms && row.osg->load_s / ourLoad_s > kTargetLoadRatio;
        std::printf("%-4u %10zu | %12.1f %10u %12u |", row.loa, row.triangles, s.median_ms(), s.medianDrawCalls() / 2,
                    s.medianTriangles());
        if (row.osg) {
            std::printf(" %12.1f %9.2f | %9.3fs %11.2fs %9.0f\n", row.osg->frame_ms, row.osg->frame_ms / s.median_ms(), ourLoad_s,
                        row.osg->load_s, row.osg->load_s / ourLoad_s);
        } else {
            std::printf(" %12s %9s | %9.3fs %12s %9s\n", "-", "-", ourLoad_s, "-", "-");
        }
    }
    std::printf("ours: median of render + glFinish per composed frame (both eyes, every pass); load = scene read + GPU upload.\n");
    std::printf("osgviewer: two runs of %d and %d frames, subtracted; its load is the rest of the short run.\n",
                bench.osgFrames[0], bench.osgFrames[1]);
    std::printf("reference (issue, this machine): osgviewer %.0f s load and about %.0f ms per frame for 620k triangles;\n"
                "targets: ours at least as fast per frame with the full deferred pipeline, load > %.0fx faster, < %u draw calls per eye.\n",
                kReferenceOsgLoad_s, kReferenceOsgFrame_ms, kTargetLoadRatio, kTargetDrawCallsPerEye);
    std::printf("targets %s%s\n", met ? "met" : "NOT met", osg ? "" : " (draw calls only: no osgviewer run)");
    return met ? 0 : 1;
}

}  // namespace

CommandRunner addRenderBenchCommand(CLI::App& bench) {
    auto options = std::make_shared<RenderBenchOptions>();
    CLI::App* render = bench.add_subcommand(
        "render", "Headless stereo frames of a city beside OpenSceneGraph's osgviewer on the same geometry");
    render->add_option("--input", options->input, "City to preprocess and render")->capture_default_str();
    render->add_option("--work-dir", options->workDirectory, "Where the scene and the OBJ exports are kept")->capture_default_str();
    render->add_option("--size", options->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
    render->add_option("--loa", options->loas, "Levels of abstraction to render")->delimiter(',')->capture_default_str();
    render->add_option("--frames", options->frames, "Our frames per LOA")->check(CLI::Range(1, 100000))->capture_default_str();
    render->add_option("--osg-frames", options->osgFrames, "Frame counts of the two osgviewer runs")->delimiter(',')->capture_default_str();
    render->add_flag("--no-osg", options->skipOsg, "Do not run osgviewer");
    render->add_option("--effects", options->effects, "Renderer effects (see citywall view --effects)")->capture_default_str();
    return [options, render]() { return render->parsed() ? runRenderBench(*options) : 2; };
}

}  // namespace cw::app
