// Running a texture graph: each node in order, from the cache where its hash is known, outputs
// collected and written together at the end (libraries last).

#include <cw/textures/TextureGraph.h>
#include <cw/textures/RectifyPick.h>

#include <chrono>
#include <cmath>
#include <new>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>
#include <cw/tracking/CameraModel.h>

#include "GraphFile.h"
#include "DeriveMaps.h"
#include "ImageOps.h"
#include "LibraryEntry.h"
#include "MergeViews.h"
#include "NodeCache.h"
#include "Tile.h"

namespace cw::textures {
namespace {

using detail::GraphNode;
using detail::Raster;
using detail::TextureGraph;

// Part of every key: results of an older version of an op are not taken for this one's.
constexpr std::string_view kOpsVersion = "citywall-texture-ops-2";

using detail::readBytes;

std::string_view viewOf(const std::vector<unsigned char>& bytes) {
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// Typed reads of a node's settings; each failure says which setting and what it must be.
double number(const nlohmann::json& settings, const char* key, double fallback) {
    if (!settings.contains(key)) return fallback;
    const nlohmann::json& value = settings[key];
    if (!value.is_number() || !std::isfinite(value.get<double>())) throw Error(std::string(key) + " must be a number");
    return value.get<double>();
}

double positive(const nlohmann::json& settings, const char* key) {
    const double value = number(settings, key, 0.0);
    if (!(value > 0.0)) throw Error(std::string(key) + " must be a positive number");
    return value;
}

std::vector<double> numbers(const nlohmann::json& settings, const char* key, std::size_t count) {
    const nlohmann::json& value = settings[key];
    std::vector<double> out;
    if (value.is_array() && value.size() == count)
        for (const nlohmann::json& item : value)
            if (item.is_number() && std::isfinite(item.get<double>())) out.push_back(item.get<double>());
    if (out.size() != count) throw Error(std::string(key) + " must be " + std::to_string(count) + " numbers");
    return out;
}

std::array<double, 2> positivePair(const nlohmann::json& settings, const char* key) {
    const std::vector<double> v = numbers(settings, key, 2);
    if (!(v[0] > 0.0 && v[1] > 0.0)) throw Error(std::string(key) + " must be two positive numbers");
    return {v[0], v[1]};
}

std::string text(const nlohmann::json& settings, const char* key) {
    const nlohmann::json& value = settings[key];
    if (!value.is_string() || value.get<std::string>().empty()) throw Error(std::string(key) + " must be a non-empty string");
    return value.get<std::string>();
}

std::array<cv::Point2d, 4> corners(const nlohmann::json& settings) {
    const Quad_px quad = detail::cornersSetting(settings);
    std::array<cv::Point2d, 4> out;
    for (std::size_t i = 0; i < 4; ++i) out[i] = {quad[i].x, quad[i].y};
    return out;
}

struct PendingFile {
    std::filesystem::path path;
    std::string bytes;
};

bool sameContent(const std::filesystem::path& file, std::string_view bytes) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(file, error) || std::filesystem::file_size(file, error) != bytes.size()) return false;
    const std::vector<unsigned char> existing = readBytes(file);
    return viewOf(existing) == bytes;
}

class GraphRun {
public:
    GraphRun(const TextureGraph& graph, const TextureGraphOptions& options)
        : m_graph(graph), m_graphDir(std::filesystem::absolute(graph.file).parent_path()),
          m_outDir(options.outDir.empty() ? m_graphDir : options.outDir),
          m_cache(options.cacheDir.empty() ? m_outDir / ".citywall-texture-cache" : options.cacheDir) {}

    TextureGraphRun run() {
        const std::size_t count = m_graph.nodes.size();
        m_results.resize(count);
        m_keys.resize(count);
        m_outputSizes.resize(count);
        m_upToDate.assign(count, false);
        // Keys first (they need only settings and file bytes), then which results are needed at
        // all: an output whose file still holds what it wrote for the same key needs nothing, and
        // a cached result needs no inputs. So a re-run with nothing changed decodes nothing.
        forEachNode([&](std::size_t i) {
            computeKey(i);
            if (isOutput(m_graph.nodes[i])) m_upToDate[i] = outputUpToDate(i);
        });
        std::vector<bool> needed(count, false);
        for (std::size_t i = count; i-- > 0;) {
            const GraphNode& node = m_graph.nodes[i];
            if (isOutput(node)) {
                // A material without size_m takes it from its image, even when its files are up to date.
                const bool sizeFromImage = node.op == "material" && !node.settings.contains("size_m");
                if (!m_upToDate[i]) for (const std::size_t input : node.inputs) needed[input] = true;
                else if (sizeFromImage) needed[node.inputs.front()] = true;
            } else if (needed[i] && !m_cache.sizeOf(m_keys[i])) {
                for (const std::size_t input : node.inputs) needed[input] = true;
            }
        }
        forEachNode([&](std::size_t i) { runNode(i, needed[i]); });
        writeOutputs();
        return std::move(m_report);
    }

    /// The result of node `target` alone: only its ancestors are keyed, and only those it needs
    /// beyond the cache are computed (and cached). Nothing is written.
    Raster resultOf(std::size_t target) {
        const std::size_t count = m_graph.nodes.size();
        m_results.resize(count);
        m_keys.resize(count);
        m_outputSizes.resize(count);
        m_upToDate.assign(count, false);
        std::vector<bool> ancestor(count, false), needed(count, false);
        ancestor[target] = needed[target] = true;
        for (std::size_t i = target + 1; i-- > 0;)
            if (ancestor[i])
                for (const std::size_t input : m_graph.nodes[i].inputs) ancestor[input] = true;
        forEachNode([&](std::size_t i) {
            if (ancestor[i]) computeKey(i);
        });
        for (std::size_t i = target + 1; i-- > 0;)
            if (needed[i] && !m_cache.sizeOf(m_keys[i]))
                for (const std::size_t input : m_graph.nodes[i].inputs) needed[input] = true;
        forEachNode([&](std::size_t i) {
            if (needed[i]) runNode(i, true);
        });
        return std::move(*m_results[target]);
    }

private:
    std::filesystem::path inGraphDir(const std::string& path) const {
        const std::filesystem::path p(path);
        return p.is_absolute() ? p : m_graphDir / p;
    }
    std::filesystem::path inOutDir(const std::string& path) const {
        const std::filesystem::path p(path);
        return p.is_absolute() ? p : m_outDir / p;
    }

    static bool isOutput(const GraphNode& node) { return node.op == "save" || node.op == "material"; }

    // Runs `body` for every node in order, putting the node's label before what it throws.
    template <typename Body>
    void forEachNode(Body&& body) {
        for (std::size_t i = 0; i < m_graph.nodes.size(); ++i) {
            const std::string label = detail::nodeLabel(m_graph, m_graph.nodes[i]);
            try {
                body(i);
            } catch (const Error& error) {
                throw Error(label, error.what());
            } catch (const cv::Exception& error) {
                throw Error(label, "OpenCV: " + error.msg);
            } catch (const std::bad_alloc&) {
                throw Error(label, "out of memory");
            }
        }
    }

    // The node's key: its op and settings, its inputs' keys and, by content, the files it reads
    // (a photo replaced under the same name is a new input).
    void computeKey(std::size_t index) {
        const GraphNode& node = m_graph.nodes[index];
        detail::Hash hash;
        hash.add(kOpsVersion).add(node.op).add(node.settings.dump());
        for (std::size_t i = 0; i < node.inputs.size(); ++i) hash.add(node.inputRoles[i]).add(m_keys[node.inputs[i]]);
        // Hashed and let go: a graph of many photos would otherwise hold them all. The few nodes
        // that compute read theirs again.
        const std::optional<std::filesystem::path> file = fileRead(node);
        if (file) hash.add(viewOf(readBytes(*file)));
        for (const std::filesystem::path& mask : maskFiles(node))
            hash.add(mask.empty() ? std::string_view("no mask") : viewOf(readBytes(mask)));
        m_keys[index] = hash.hex();
    }

    // The file a load or undistort node reads, whose bytes are part of its key.
    std::optional<std::filesystem::path> fileRead(const GraphNode& node) const {
        if (node.op == "load") return inGraphDir(text(node.settings, "file"));
        if (node.op == "undistort") return inGraphDir(text(node.settings, "camera"));
        return std::nullopt;
    }

    // The files an output node writes, each with the input it encodes (a material: its albedo,
    // and its normal and ORM maps where it names them).
    std::vector<std::pair<std::filesystem::path, std::size_t>> outputFiles(const GraphNode& node) const {
        if (node.op == "save") return {{inOutDir(text(node.settings, "file")), node.inputs.front()}};
        const detail::LibraryEntry entry = libraryEntry(node, nullptr);
        std::vector<std::pair<std::filesystem::path, std::size_t>> files;
        for (std::size_t i = 0; i < node.inputs.size(); ++i)
            files.emplace_back(entry.library / detail::mapFileOf(entry, node.inputRoles[i]), node.inputs[i]);
        return files;
    }

    // Whether the output's file holds what was written for its key; keeps the stamp for the report.
    bool outputUpToDate(std::size_t index) {
        const std::optional<detail::NodeCache::Stamp> stamp = m_cache.findStamp(m_keys[index]);
        if (!stamp) return false;
        m_outputSizes[index] = stamp->size;
        detail::Hash written;
        for (const auto& [file, input] : outputFiles(m_graph.nodes[index])) {
            std::error_code error;
            if (!std::filesystem::is_regular_file(file, error)) return false;
            written.add(viewOf(readBytes(file)));
        }
        return written.hex() == stamp->bytesHash;
    }

    void runNode(std::size_t index, bool needed) {
        const GraphNode& node = m_graph.nodes[index];
        const auto start = std::chrono::steady_clock::now();
        TextureNodeRun entry;
        entry.id = node.id;
        entry.op = node.op;
        entry.cached = true;  // until it is computed
        if (isOutput(node)) {
            if (node.op == "material") {
                const std::optional<Raster>& albedo = m_results[node.inputs.front()];
                const detail::LibraryEntry library = libraryEntry(node, albedo ? &*albedo : nullptr);
                m_libraryEntries[library.library].push_back(library);
            }
            if (m_upToDate[index]) {
                entry.width_px = m_outputSizes[index].width;
                entry.height_px = m_outputSizes[index].height;
            } else {
                detail::Hash written;
                for (const auto& [file, input] : outputFiles(node)) {
                    const std::vector<unsigned char> bytes = detail::encodeImage(*m_results[input], file);
                    std::string content(viewOf(bytes));
                    written.add(content);
                    entry.cached = queue(file, std::move(content)) && entry.cached;
                }
                const Raster& image = *m_results[node.inputs.front()];
                m_stamps.push_back({m_keys[index], {written.hex(), image.rgba.size()}});
                entry.width_px = image.rgba.cols;
                entry.height_px = image.rgba.rows;
            }
        } else if (!needed) {
            // Nothing downstream needs it this run: its cached result stays where it is.
            if (const std::optional<cv::Size> size = m_cache.sizeOf(m_keys[index])) {
                entry.width_px = size->width;
                entry.height_px = size->height;
            }
        } else if (std::optional<Raster> cached = m_cache.find(m_keys[index])) {
            m_results[index] = std::move(*cached);
        } else {
            const std::optional<std::filesystem::path> file = fileRead(node);
            m_results[index] = m_cache.store(m_keys[index], compute(node, file ? readBytes(*file) : std::vector<unsigned char>{}, entry));
            entry.cached = false;
        }
        if (m_results[index]) {
            entry.width_px = m_results[index]->rgba.cols;
            entry.height_px = m_results[index]->rgba.rows;
        }
        entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        m_report.nodes.push_back(entry);
    }

    // The node's result; what a merge measured goes into `entry`.
    Raster compute(const GraphNode& node, const std::vector<unsigned char>& fileBytes, TextureNodeRun& entry) const {
        const nlohmann::json& s = node.settings;
        if (node.op == "load") return detail::decodeImage(fileBytes, inGraphDir(text(s, "file")).string());
        if (node.op == "merge") {
            std::vector<const Raster*> views;
            for (const std::size_t input : node.inputs) views.push_back(&*m_results[input]);
            std::vector<cv::Mat> masks;
            for (const std::filesystem::path& file : maskFiles(node)) {
                if (file.empty()) {
                    masks.emplace_back();
                    continue;
                }
                const Raster mask = detail::decodeImage(readBytes(file), file.string());
                cv::Mat grey;
                cv::extractChannel(mask.rgba, grey, 0);
                masks.push_back(grey > 0.5);
            }
            detail::MergeReport report;
            Raster merged = detail::mergeViews(views, masks, &report);
            entry.registrationCorrelation = std::move(report.registrationCorrelation);
            entry.exposureGain = std::move(report.exposureGain);
            return merged;
        }
        const Raster& input = *m_results[node.inputs.front()];
        if (node.op == "undistort") {
            const std::filesystem::path cameraFile = inGraphDir(text(s, "camera"));
            const tracking::CameraIntrinsics camera = tracking::parseCameraJson(viewOf(fileBytes), cameraFile.string());
            return detail::undistort(input, detail::cameraForImage(camera, input.rgba.cols, input.rgba.rows));
        }
        if (node.op == "rectify") {
            const std::array<cv::Point2d, 4> quad = corners(s);
            for (const cv::Point2d& corner : quad)
                if (corner.x < -0.5 || corner.y < -0.5 || corner.x > input.rgba.cols - 0.5 || corner.y > input.rgba.rows - 0.5)
                    throw Error("corners_px (" + std::to_string(corner.x) + ", " + std::to_string(corner.y) +
                                ") lies outside the " + std::to_string(input.rgba.cols) + "x" +
                                std::to_string(input.rgba.rows) + " input");
            return detail::rectify(input, quad, positivePair(s, "size_m"), positive(s, "px_per_m"));
        }
        if (node.op == "colour") {
            detail::ColourSettings colour;
            colour.brightness = number(s, "brightness", 0.0);
            colour.contrast = number(s, "contrast", 1.0);
            colour.gamma = s.contains("gamma") ? positive(s, "gamma") : 1.0;
            if (colour.contrast < 0.0) throw Error("contrast must not be negative");
            if (s.contains("grey_patch_px")) {
                const std::vector<double> patch = numbers(s, "grey_patch_px", 4);
                for (std::size_t i = 0; i < 4; ++i) colour.greyPatch_px[i] = static_cast<int>(std::lround(patch[i]));
                if (colour.greyPatch_px[2] <= colour.greyPatch_px[0] || colour.greyPatch_px[3] <= colour.greyPatch_px[1])
                    throw Error("grey_patch_px must be x0, y0, x1, y1 with x1 > x0 and y1 > y0");
            }
            return detail::adjustColour(input, colour);
        }
        if (node.op == "crop") {
            if (s.contains("rect_m") == s.contains("rect_px")) throw Error("needs one of rect_m and rect_px");
            cv::Rect rect;
            if (s.contains("rect_m")) {
                if (input.px_per_m <= 0.0) throw Error("rect_m needs a rectified input (px_per_m); use rect_px");
                const std::vector<double> r = numbers(s, "rect_m", 4);
                const auto px = [&](double m) { return static_cast<int>(std::lround(m * input.px_per_m)); };
                rect = {px(r[0]), px(r[1]), px(r[0] + r[2]) - px(r[0]), px(r[1] + r[3]) - px(r[1])};
            } else {
                const std::vector<double> r = numbers(s, "rect_px", 4);
                rect = {static_cast<int>(r[0]), static_cast<int>(r[1]), static_cast<int>(r[2]), static_cast<int>(r[3])};
            }
            return detail::crop(input, rect);
        }
        if (node.op == "tile") {
            if (s.contains("overlap_m") && s.contains("overlap_px")) throw Error("takes one of overlap_m and overlap_px");
            int overlap_px = std::max(5, std::min(input.rgba.cols, input.rgba.rows) / 8);
            if (s.contains("overlap_m")) {
                if (input.px_per_m <= 0.0) throw Error("overlap_m needs a rectified input (px_per_m); use overlap_px");
                overlap_px = static_cast<int>(std::lround(positive(s, "overlap_m") * input.px_per_m));
            } else if (s.contains("overlap_px")) {
                overlap_px = static_cast<int>(std::lround(positive(s, "overlap_px")));
            }
            return detail::makeTileable(input, overlap_px);
        }
        if (node.op == "derive") {
            detail::DeriveSettings derive;
            if (s.contains("relief_m")) derive.relief_m = positive(s, "relief_m");
            if (s.contains("feature_m")) derive.feature_m = positive(s, "feature_m");
            if (s.contains("roughness")) {
                const std::vector<double> range = numbers(s, "roughness", 2);
                if (!(0.0 <= range[0] && range[0] <= range[1] && range[1] <= 1.0))
                    throw Error("roughness must be [smoothest, roughest] within 0..1");
                derive.roughness = {range[0], range[1]};
            }
            const double px_per_m = s.contains("px_per_m") ? positive(s, "px_per_m") : input.px_per_m;
            if (!(px_per_m > 0.0)) throw Error("needs px_per_m for an input that is not rectified");
            const std::string map = text(s, "map");
            if (map == "normal") return detail::deriveNormalMap(input, px_per_m, derive);
            if (map == "orm") return detail::deriveOrmMap(input, px_per_m, derive);
            throw Error("map must be \"normal\" or \"orm\", not '" + map + "'");
        }
        throw Error("no implementation");  // readTextureGraph admits only the ops above
    }

    // A merge node's hand-drawn occluder masks, one per input ("" for none; white: occluded).
    std::vector<std::filesystem::path> maskFiles(const GraphNode& node) const {
        std::vector<std::filesystem::path> files;
        if (!node.settings.contains("masks")) return files;
        const nlohmann::json& masks = node.settings["masks"];
        if (!masks.is_array() || masks.size() != node.inputs.size())
            throw Error("masks must list one file (or null) per input");
        for (const nlohmann::json& mask : masks) {
            if (mask.is_null()) files.emplace_back();
            else if (mask.is_string() && !mask.get<std::string>().empty()) files.push_back(inGraphDir(mask.get<std::string>()));
            else throw Error("masks must list one file (or null) per input");
        }
        return files;
    }

    // A material node's entry, checked; its size from `albedo` (when known) where it gives none.
    detail::LibraryEntry libraryEntry(const GraphNode& node, const Raster* albedo) const {
        const nlohmann::json& s = node.settings;
        detail::LibraryEntry entry;
        entry.library = inOutDir(text(s, "library"));
        entry.name = text(s, "name");
        if (entry.name.find_first_of("/\\") != std::string::npos || entry.name == "." || entry.name == "..")
            throw Error("name '" + entry.name + "' must be usable as a file name");
        const std::string category = text(s, "category");
        const auto parsed = materials::categoryFromName(category);
        if (!parsed) throw Error("unknown category '" + category + "' (expected wall, ground_window, upper_window, door, roof, glass)");
        entry.category = *parsed;
        if (s.contains("size_m")) {
            entry.size_m = positivePair(s, "size_m");
        } else if (albedo) {
            if (albedo->px_per_m <= 0.0) throw Error("needs size_m for an image that is not rectified");
            entry.size_m = {albedo->rgba.cols / albedo->px_per_m, albedo->rgba.rows / albedo->px_per_m};
        }
        for (std::size_t i = 1; i < node.inputRoles.size(); ++i) {
            if (node.inputRoles[i] == "normal") entry.hasNormal = true;
            if (node.inputRoles[i] == "orm") entry.hasOrm = true;
        }
        if (s.contains("tint")) {
            const std::vector<double> tint = numbers(s, "tint", 3);
            for (std::size_t c = 0; c < 3; ++c) {
                if (tint[c] < 0.0) throw Error("tint must be three non-negative numbers");
                entry.tint[c] = tint[c];
            }
        }
        return entry;
    }

    bool queue(const std::filesystem::path& file, std::string bytes) {
        for (const PendingFile& pending : m_files)
            if (std::filesystem::weakly_canonical(pending.path) == std::filesystem::weakly_canonical(file))
                throw Error(file.string() + " is written by another node too");
        const bool unchanged = sameContent(file, bytes);
        if (!unchanged) m_files.push_back({file, std::move(bytes)});
        return unchanged;
    }

    void writeOutputs() {
        // Libraries last: they name the images, which must be there first.
        for (const auto& [library, entries] : m_libraryEntries) {
            const std::filesystem::path file = library / "library.json";
            std::string json = withContext(file.string(), [&] { return detail::updatedLibraryJson(library, entries); });
            if (!sameContent(file, json)) m_files.push_back({file, std::move(json)});
        }
        if (m_files.empty()) return storeStamps();
        std::vector<FileContent> contents;
        for (const PendingFile& file : m_files) {
            std::error_code error;
            std::filesystem::create_directories(file.path.parent_path(), error);
            if (error) throw Error(file.path.parent_path().string(), "cannot create the folder: " + error.message());
            contents.push_back({file.path, file.bytes});
            m_report.written.push_back(file.path);
        }
        writeFilesAtomically(contents);
        storeStamps();
    }

    void storeStamps() const {
        for (const auto& [key, stamp] : m_stamps) m_cache.storeStamp(key, stamp);
    }

    const TextureGraph& m_graph;
    std::filesystem::path m_graphDir, m_outDir;
    detail::NodeCache m_cache;
    std::vector<std::optional<Raster>> m_results;
    std::vector<std::string> m_keys;
    std::vector<cv::Size> m_outputSizes;  // from the stamps of outputs that are up to date
    std::vector<bool> m_upToDate;
    std::vector<std::pair<std::string, detail::NodeCache::Stamp>> m_stamps;
    std::vector<PendingFile> m_files;
    std::map<std::filesystem::path, std::vector<detail::LibraryEntry>> m_libraryEntries;
    TextureGraphRun m_report;
};

}  // namespace

TextureGraphRun runTextureGraph(const std::filesystem::path& graphFile, const TextureGraphOptions& options) {
    const TextureGraph graph = detail::readTextureGraph(graphFile);
    return GraphRun(graph, options).run();
}

PhotoPixels nodeResult(const std::filesystem::path& graphFile, const std::string& nodeId, const TextureGraphOptions& options) {
    // Corners may be missing here: picking them is why a node's input is asked for.
    const TextureGraph graph = detail::readTextureGraph(graphFile, detail::Corners::MayBeMissing);
    for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
        const GraphNode& node = graph.nodes[i];
        if (node.id != nodeId) continue;
        if (node.op == "save" || node.op == "material")
            throw Error(detail::nodeLabel(graph, node), "is an output, not an image");
        return detail::photoPixelsOf(GraphRun(graph, options).resultOf(i));
    }
    throw Error(graphFile.string(), "no node '" + nodeId + "'");
}

}  // namespace cw::textures
