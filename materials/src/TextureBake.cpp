#include <cw/materials/TextureBake.h>

#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <thread>

#include <cw/core/Error.h>
#include <cw/materials/MaterialMaps.h>

#include "detail/Patterns.h"

namespace cw::materials {
namespace {

std::uint32_t layerCount(const std::vector<std::uint8_t>& layers, std::uint32_t layerSize) noexcept {
    const std::size_t bytes = static_cast<std::size_t>(layerSize) * layerSize * 4;
    return bytes == 0 ? 0u : static_cast<std::uint32_t>(layers.size() / bytes);
}

/// Where a loaded map goes: an array (0 albedo, 1 normal, 2 orm) and a layer in it.
struct Destination {
    int array;
    std::uint32_t layer;
};

/// One unit of loading work: a file (one map), an image in memory or a built-in pattern (all of its
/// maps that are used, generated in one pass: the three come from the same samples).
struct Job {
    std::string map;                        // the file, or the pattern's albedo name
    const detail::Pattern* pattern = nullptr;
    const Image* image = nullptr;           // kept alive by the library's Material::albedoImage
    std::vector<std::pair<detail::MapKind, Destination>> destinations;
};

class Planner {
public:
    /// The layer of `map` in `array`, planning its load the first time it is seen; -1 for "".
    std::int32_t layerOf(const std::string& map, int array) {
        if (map.empty()) return -1;
        const auto key = std::make_pair(array, map);
        if (const auto found = m_layers.find(key); found != m_layers.end()) return static_cast<std::int32_t>(found->second);
        const Destination destination{array, m_layerCounts[array]++};
        m_layers.emplace(key, destination.layer);
        const auto builtIn = detail::parseBuiltInMap(map);
        const std::string jobKey = builtIn ? std::string(builtIn->pattern->name) : map;
        auto [job, inserted] = m_jobIndex.emplace(jobKey, m_jobs.size());
        if (inserted) m_jobs.push_back({map, builtIn ? builtIn->pattern : nullptr, nullptr, {}});
        m_jobs[job->second].destinations.emplace_back(builtIn ? builtIn->kind : detail::MapKind::Albedo, destination);
        return static_cast<std::int32_t>(destination.layer);
    }

    /// The albedo layer of an image in memory, shared by every material holding the same image.
    std::int32_t layerOf(const std::shared_ptr<const Image>& image, const std::string& name) {
        const auto [found, inserted] = m_imageLayers.emplace(image.get(), m_layerCounts[0]);
        if (inserted) {
            m_layerCounts[0]++;
            m_jobs.push_back({name, nullptr, image.get(), {{detail::MapKind::Albedo, Destination{0, found->second}}}});
        }
        return static_cast<std::int32_t>(found->second);
    }

    std::vector<Job>& jobs() noexcept { return m_jobs; }
    std::uint32_t layers(int array) const noexcept { return m_layerCounts[array]; }

private:
    std::map<std::pair<int, std::string>, std::uint32_t> m_layers;
    std::map<std::string, std::size_t> m_jobIndex;
    std::map<const Image*, std::uint32_t> m_imageLayers;
    std::vector<Job> m_jobs;
    std::uint32_t m_layerCounts[3] = {0, 0, 0};
};

void copyLayer(const Image& image, std::vector<std::uint8_t>& array, std::uint32_t layer) {
    const std::size_t bytes = image.rgba.size();
    std::memcpy(array.data() + static_cast<std::size_t>(layer) * bytes, image.rgba.data(), bytes);
}

/// Loads one job into its layers. Layers of different jobs never overlap, so both threads write into
/// the same arrays without a lock.
void runJob(const Job& job, BakedTextures& baked) {
    std::vector<std::uint8_t>* arrays[] = {&baked.albedo, &baked.normal, &baked.orm};
    if (job.pattern) {
        const std::size_t bytes = static_cast<std::size_t>(baked.layerSize) * baked.layerSize * 4;
        std::uint8_t* destinations[3] = {nullptr, nullptr, nullptr};   // by MapKind
        std::vector<std::pair<std::uint8_t*, int>> copies;               // a map also used in another array
        for (const auto& [kind, destination] : job.destinations) {
            std::uint8_t* layer = arrays[destination.array]->data() + destination.layer * bytes;
            std::uint8_t*& first = destinations[static_cast<int>(kind)];
            if (first) copies.emplace_back(layer, static_cast<int>(kind));
            else first = layer;
        }
        detail::generatePatternInto(*job.pattern, baked.layerSize, destinations[0], destinations[1], destinations[2]);
        for (const auto& [layer, kind] : copies) std::memcpy(layer, destinations[kind], bytes);
        return;
    }
    const Image image = job.image ? resizeImage(*job.image, baked.layerSize, job.map) : loadMap(job.map, baked.layerSize);
    for (const auto& [kind, destination] : job.destinations) copyLayer(image, *arrays[destination.array], destination.layer);
}

}  // namespace

std::uint32_t BakedTextures::albedoLayers() const noexcept { return layerCount(albedo, layerSize); }
std::uint32_t BakedTextures::normalLayers() const noexcept { return layerCount(normal, layerSize); }
std::uint32_t BakedTextures::ormLayers() const noexcept { return layerCount(orm, layerSize); }

BakedTextures bakeTextures(const MaterialLibrary& library, std::uint32_t layerSize) {
    if (layerSize < 16 || layerSize > 2048 || (layerSize & (layerSize - 1)) != 0)
        throw Error(library.source, "texture layer size " + std::to_string(layerSize) + " is not a power of two in 16..2048");
    BakedTextures baked;
    baked.layerSize = layerSize;
    Planner planner;
    for (const Material& material : library.materials) {
        BakedTextures::Layers layers;
        layers.albedo = material.albedoImage ? planner.layerOf(material.albedoImage, material.albedo)
                                             : planner.layerOf(material.albedo, 0);
        layers.normal = planner.layerOf(material.normal, 1);
        layers.orm = planner.layerOf(material.orm, 2);
        baked.materials.push_back(layers);
    }
    const std::size_t layerBytes = static_cast<std::size_t>(layerSize) * layerSize * 4;
    baked.albedo.resize(planner.layers(0) * layerBytes);
    baked.normal.resize(planner.layers(1) * layerBytes);
    baked.orm.resize(planner.layers(2) * layerBytes);

    // Two halves, interleaved so that a run of large files does not land on one thread: the calling
    // thread takes the even jobs, one std::jthread the odd ones. The first failure is rethrown.
    const std::vector<Job>& jobs = planner.jobs();
    std::exception_ptr failures[2];
    const auto half = [&](std::size_t first) {
        try {
            for (std::size_t i = first; i < jobs.size(); i += 2) runJob(jobs[i], baked);
        } catch (...) {
            failures[first] = std::current_exception();
        }
    };
    {
        std::jthread other(half, std::size_t{1});
        half(0);
    }
    for (const auto& failure : failures) {
        if (failure) std::rethrow_exception(failure);
    }
    return baked;
}

}  // namespace cw::materials
