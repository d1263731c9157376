// `citywall bench render`: our headless stereo frames of a Berlin-size city beside OpenSceneGraph's
// osgviewer drawing the same triangles (exported as OBJ, converted once to .osgb with osgconv) at
// the same size and stereo split, and on LOA 0 (the textured city as it is) the same frames with
// textures against without.

#include "Commands.h"

#include <cw/core/Error.h>
#include <cw/materials/TextureBake.h>
#include "ObjExport.h"
#include "Pipeline.h"
#include "Viewer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cctype>
#include <cstdlib>
#include <limits>
#include <tuple>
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
// Issue 18's reference, synthetic:small at 1920x1080 side by side: osgviewer against citywall with
// every effect and with none (ms per frame).
constexpr double kReferenceSmallOsgFrame_ms = 46.4;
constexpr double kReferenceSmallAllEffects_ms = 119.0;
constexpr double kReferenceSmallNoEffects_ms = 49.7;
// Issue 12: textured LOA 0 costs at most 1.3 times the same frames with abstract colours.
constexpr double kTargetTexturedRatio = 1.3;

struct RenderBenchOptions {
    std::string input = "synthetic:berlin";
    std::filesystem::path workDirectory = std::filesystem::temp_directory_path() / "citywall-bench";
    std::string size = "1920x1080";
    std::vector<std::uint32_t> loas{0, 1, 4};
    int frames = 30;
    /// Runs of each variant in the textured comparison, alternating; the best median counts (the
    /// machine is shared and noisy, and the ratio of two medians is what the target is about).
    int textureRuns = 2;
    std::optional<std::size_t> materialCount;          ///< --materials N: a library of at least N
    std::optional<std::filesystem::path> cameraPath;   ///< else the overview pose, fixed
    // osgviewer's frame time: two runs on the .osgb (which loads in a fraction of a second, so its
    // variance does not swamp the subtraction), as the issue measured it. Its load time: one run on
    // the OBJ.
    std::vector<int> osgFrames{10, 70};
    bool skipOsg = false;
    std::string effects = "all";
    bool timePasses = false;  ///< --passes: each LOA once more, every pass waited for and timed
};

bool haveProgram(const char* name) {
    return std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0;
}

/// Wall time of one osgviewer run that stops after `frames` frames, seconds.
double timeOsgviewer(const std::filesystem::path& model, int frames, int width, int height) {
    std::ostringstream command;
    command << "OSG_RUN_FRAME_COUNT=" << frames << " osgviewer --window 0 0 " << width << ' ' << height
            << " --stereo HORIZONTAL_SPLIT '" << model.string() << "' >/dev/null 2>&1";
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.str().c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (status != 0) throw Error("osgviewer failed on " + model.string() + " (exit status " + std::to_string(status) + ")");
    return seconds;
}

/// The triangles of LOA `level` of `scene` (read from `scenePath`), written as `obj` unless an OBJ
/// newer than the scene file is there already (it is written atomically): a new OBJ would make its
/// .osgb stale, and osgconv takes as long as osgviewer's OBJ load (minutes for a Berlin-size city).
std::size_t loaObj(const scene::SceneFile& scene, const std::filesystem::path& scenePath, std::uint32_t level,
                   const std::filesystem::path& obj) {
    if (std::filesystem::exists(obj) && std::filesystem::last_write_time(obj) >= std::filesystem::last_write_time(scenePath)) {
        std::size_t triangles = 0;
        for (const scene::SceneMesh& mesh : scene.meshes())
            if ((mesh.loaMask & scene::loaBit(level)) != 0) triangles += mesh.indexCount / 3;
        return triangles;
    }
    return writeLoaObj(scene, level, obj).triangles;
}

/// `obj` as OpenSceneGraph's native binary (osgconv, once: kept while newer than the OBJ). Written
/// under a temporary name and renamed, so an interrupted conversion is never taken for a finished one.
std::filesystem::path osgbOf(const std::filesystem::path& obj) {
    std::filesystem::path osgb = obj;
    osgb.replace_extension(".osgb");
    if (std::filesystem::exists(osgb) && std::filesystem::last_write_time(osgb) >= std::filesystem::last_write_time(obj))
        return osgb;
    std::filesystem::path partial = obj;
    partial.replace_extension(".partial.osgb");
    const std::string command = "osgconv '" + obj.string() + "' '" + partial.string() + "' >/dev/null 2>&1";
    if (std::system(command.c_str()) != 0 || !std::filesystem::exists(partial)) {
        std::filesystem::remove(partial);
        throw Error("osgconv failed to convert " + obj.string() + " to .osgb");
    }
    std::filesystem::rename(partial, osgb);
    return osgb;
}

struct OsgFigures {
    double frame_ms = 0.0;  ///< from the .osgb runs
    double load_s = 0.0;    ///< of the OBJ
};

OsgFigures measureOsgviewer(const std::filesystem::path& obj, const std::vector<int>& frames, int width, int height) {
    const std::filesystem::path osgb = osgbOf(obj);
    const double shortRun_s = timeOsgviewer(osgb, frames[0], width, height);
    const double longRun_s = timeOsgviewer(osgb, frames[1], width, height);
    OsgFigures figures;
    figures.frame_ms = (longRun_s - shortRun_s) / (frames[1] - frames[0]) * 1000.0;
    figures.load_s = timeOsgviewer(obj, 1, width, height) - figures.frame_ms / 1000.0;
    return figures;
}

/// One LOA of our frames beside osgviewer's.
struct Row {
    std::uint32_t loa;
    std::size_t triangles;
    HeadlessResult ours;
    std::optional<OsgFigures> osg;
};

/// Prints the rows (nothing without any); returns whether they met the targets.
bool printOsgRows(const std::vector<Row>& rows, const std::vector<int>& osgFrames) {
    bool met = true;
    if (!rows.empty()) {
        std::printf("%-4s %10s | %12s %10s %12s | %12s %9s | %10s %12s %9s\n", "LOA", "triangles", "ours ms/frm", "draws/eye",
                    "tris drawn", "osg ms/frm", "osg/ours", "ours load", "osg load", "osg/ours");
    }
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
    if (!rows.empty()) {
        std::printf("ours: median of render + glFinish per composed frame (both eyes, every pass); load = scene open + GPU upload.\n");
        std::printf("osgviewer: two runs of %d and %d frames on the .osgb, subtracted; its load: a run of one frame on the OBJ, less that frame.\n",
                    osgFrames[0], osgFrames[1]);
        std::printf("reference (issues, this machine): osgviewer %.0f s load and about %.0f ms per frame for 620k triangles;\n"
                    "  synthetic:small: osgviewer %.1f ms per frame, ours %.0f ms with every effect, %.1f ms with none;\n"
                    "targets: ours at least as fast per frame with the full deferred pipeline, load > %.0fx faster, < %u draw calls per eye.\n",
                    kReferenceOsgLoad_s, kReferenceOsgFrame_ms, kReferenceSmallOsgFrame_ms, kReferenceSmallAllEffects_ms,
                    kReferenceSmallNoEffects_ms, kTargetLoadRatio, kTargetDrawCallsPerEye);
    }
    return met;
}

/// The textured comparison on LOA 0: the best median of each variant over alternating runs.
struct TextureComparison {
    HeadlessResult textured;
    HeadlessResult untextured;
    double textured_ms = 0.0;
    double untextured_ms = 0.0;
    double ratio() const { return textured_ms / std::max(untextured_ms, 1e-9); }
};

TextureComparison compareTextures(ViewOptions view, int runs) {
    TextureComparison comparison;
    comparison.textured_ms = comparison.untextured_ms = std::numeric_limits<double>::infinity();
    for (int run = 0; run < runs; ++run) {
        for (const bool textures : {true, false}) {
            view.effects.textures = textures;
            HeadlessResult result = runHeadless(view);
            const double median_ms = result.statistics.median_ms();
            double& best_ms = textures ? comparison.textured_ms : comparison.untextured_ms;
            if (median_ms < best_ms) {
                best_ms = median_ms;
                (textures ? comparison.textured : comparison.untextured) = std::move(result);
            }
            std::fprintf(stderr, "bench render: LOA 0 %s, run %d: %.1f ms per frame\n", textures ? "textured" : "untextured",
                         run + 1, median_ms);
        }
    }
    return comparison;
}

/// Prints the comparison; returns whether the textured frames met the target.
bool printTextureComparison(const TextureComparison& c, std::size_t triangles) {
    const HeadlessResult& t = c.textured;
    std::printf("\nLOA 0, the city as it is: %zu triangles, %u materials, %u texture layers, %.1f MiB of textures\n",
                triangles, t.textures.materials, t.textures.layers, t.textures.mib);
    std::printf("%-11s %12s %10s %12s | %10s %10s\n", "", "ms/frame", "draws/eye", "tris drawn", "open", "upload");
    for (const auto& [name, result, ms] : {std::tuple{"textured", &c.textured, c.textured_ms},
                                           std::tuple{"untextured", &c.untextured, c.untextured_ms}}) {
        const FrameStatistics& s = result->statistics;
        std::printf("%-11s %12.1f %10u %12u | %8.0fms %8.0fms\n", name, ms, s.medianDrawCalls() / 2, s.medianTriangles(),
                    result->read_ms, result->upload_ms);
    }
    const bool met = c.ratio() <= kTargetTexturedRatio;
    std::printf("textured / untextured: %.2fx (target: at most %.1fx on llvmpipe) %s\n", c.ratio(), kTargetTexturedRatio,
                met ? "met" : "NOT met");
    std::printf("each the best median of its runs; untextured: every surface in its abstract colour (effect 'textures' off)\n");
    return met;
}

/// One row per timed run: the median of each pass over its frames.
void printPassTimes(const std::vector<std::pair<std::string, HeadlessResult>>& runs) {
    if (runs.empty()) return;
    std::printf("\nper pass, ms per frame, the least over the frames (both eyes; each pass waited for with glFinish):\n%-10s",
                "run");
    for (std::size_t p = 0; p < render::kPassCount; ++p) std::printf(" %9s", std::string(render::toString(render::Pass(p))).c_str());
    std::printf(" %9s\n", "sum");
    for (const auto& [name, result] : runs) {
        std::printf("%-10s", name.c_str());
        double sum_ms = 0.0;
        for (std::size_t p = 0; p < render::kPassCount; ++p) {
            const double ms = result.statistics.minPass_ms(render::Pass(p));
            sum_ms += ms;
            std::printf(" %9.1f", ms);
        }
        std::printf(" %9.1f\n", sum_ms);
    }
}

PreprocessOptions benchPreprocess(const RenderBenchOptions& bench) {
    PreprocessOptions preprocess;
    preprocess.inputs = {bench.input};
    std::string name = "bench";
    if (bench.materialCount) {
        preprocess.library = materials::withTintedVariants(materials::builtInMaterialLibrary(), *bench.materialCount);
        name += "-materials" + std::to_string(*bench.materialCount);
    }
    // One file per input and library, so that switching between them does not bake again each time.
    std::string input = bench.input;
    std::replace_if(input.begin(), input.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    preprocess.output = bench.workDirectory / (name + "-" + input + ".cwscene");
    preprocess.quiet = true;
    return preprocess;
}

int runRenderBench(const RenderBenchOptions& bench) {
    if (bench.osgFrames.size() != 2 || bench.osgFrames[0] < 1 || bench.osgFrames[1] <= bench.osgFrames[0])
        throw Error("--osg-frames wants two frame counts, the second larger, e.g. 10,70");
    std::filesystem::create_directories(bench.workDirectory);

    // The scene: preprocessed once and reused while inputs and options are unchanged.
    const PreprocessOptions preprocess = benchPreprocess(bench);
    const auto bakeStart = std::chrono::steady_clock::now();
    const PreprocessResult baked = runPreprocess(preprocess);
    std::fprintf(stderr, "bench render: scene %s (%s, %.1f s)\n", preprocess.output.c_str(),
                 baked.reused ? "reused" : "baked now",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - bakeStart).count());

    ViewOptions view;
    view.scene = preprocess.output;
    view.headless = true;
    view.frames = bench.frames;
    view.quiet = true;
    view.cameraPath = bench.cameraPath;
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

    std::vector<Row> rows;
    std::vector<std::pair<std::string, HeadlessResult>> passRuns;
    std::optional<TextureComparison> textures;
    std::size_t loa0Triangles = 0;
    for (const std::uint32_t loa : bench.loas) {
        view.view.fixedLoa = loa;
        if (bench.timePasses) {
            ViewOptions timed = view;
            timed.timePasses = true;
            passRuns.emplace_back("LOA " + std::to_string(loa), runHeadless(timed));
        }
        const std::filesystem::path obj =
            bench.workDirectory / (preprocess.output.stem().string() + "-loa" + std::to_string(loa) + ".obj");
        const std::size_t triangles = loaObj(loaded.scene, preprocess.output, loa, obj);
        if (loa == 0 && view.effects.textures) {
            // osgviewer would draw LOA 0 without its textures: the fair comparison is our own.
            textures = compareTextures(view, bench.textureRuns);
            loa0Triangles = triangles;
            continue;
        }
        Row row{loa, triangles, runHeadless(view), std::nullopt};
        std::fprintf(stderr, "bench render: LOA %u: ours %.1f ms per frame; %s written\n", loa, row.ours.statistics.median_ms(),
                     obj.c_str());
        if (osg) row.osg = measureOsgviewer(obj, bench.osgFrames, width, height);
        rows.push_back(std::move(row));
    }

    std::printf("citywall bench render: %s, %dx%d side-by-side stereo, effects %s, %d frames, %s, on %s\n", bench.input.c_str(),
                width, height, render::toString(view.effects).c_str(), bench.frames,
                bench.cameraPath ? bench.cameraPath->c_str() : "the overview pose",
                rows.empty() ? (textures ? textures->textured.glRenderer.c_str() : "?") : rows.front().ours.glRenderer.c_str());
    bool met = printOsgRows(rows, bench.osgFrames);
    if (textures) {
        met = printTextureComparison(*textures, loa0Triangles) && met;
        met = met && textures->textured.statistics.medianDrawCalls() / 2 < kTargetDrawCallsPerEye;
    }
    printPassTimes(passRuns);
    std::printf("targets %s%s\n", met ? "met" : "NOT met", osg || rows.empty() ? "" : " (draw calls only: no osgviewer run)");
    return met ? 0 : 1;
}

}  // namespace

CommandRunner addRenderBenchCommand(CLI::App& bench) {
    auto options = std::make_shared<RenderBenchOptions>();
    CLI::App* render = bench.add_subcommand(
        "render", "Headless stereo frames of a city beside OpenSceneGraph's osgviewer on the same geometry; LOA 0 "
                  "textured against untextured");
    render->add_option("--input", options->input, "City to preprocess and render (synthetic:small for a quick run)")
        ->capture_default_str();
    render->add_option("--work-dir", options->workDirectory, "Where the scene and the OBJ exports are kept")->capture_default_str();
    render->add_option("--size", options->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
    render->add_option("--loa", options->loas, "Levels of abstraction to render (0: the textured city as it is, compared "
                                                "with itself untextured instead of with osgviewer)")
        ->delimiter(',')
        ->capture_default_str();
    render->add_option("--frames", options->frames, "Our frames per LOA")->check(CLI::Range(1, 100000))->capture_default_str();
    render->add_option("--texture-runs", options->textureRuns, "Alternating runs of LOA 0 textured and untextured (best counts)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    render->add_option("--materials", options->materialCount,
                       "Bake with a library of at least N materials (the built-in one and tinted variants)")
        ->check(CLI::Range(std::size_t{1}, std::size_t{60000}));
    render->add_option("--camera-path", options->cameraPath, "Camera path (JSON, as view --camera-path) for every run; "
                                                             "default: the overview pose")
        ->check(CLI::ExistingFile);
    render->add_option("--osg-frames", options->osgFrames, "Frame counts of the two osgviewer runs on the .osgb")->delimiter(',')->capture_default_str();
    render->add_flag("--no-osg", options->skipOsg, "Do not run osgviewer");
    render->add_flag("--passes", options->timePasses, "Also time every pass of each LOA (a run of its own per LOA)");
    render->add_option("--effects", options->effects, "Renderer effects (see citywall view --effects)")->capture_default_str();
    return [options, render]() { return render->parsed() ? runRenderBench(*options) : 2; };
}

}  // namespace cw::app
