#include "ClusterSetup.h"

#include <string>

#include "Viewer.h"

namespace cw::app {
namespace {

std::uint64_t fnv1a(const std::string& text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : text) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    return hash;
}

/// What reaches every rank's picture outside the frame state: the renderer's effects, the window
/// and the frame count. The camera, its path, the LOA, navigation and trackers are rank 0's alone.
std::string optionsKey(const ViewOptions& options) {
    return "effects=" + render::toString(options.effects) + "|size=" + std::to_string(options.size_px.x) + "x" +
           std::to_string(options.size_px.y) + "|stereo=" + std::string(render::toString(options.view.stereo)) +
           "|headless=" + std::to_string(options.headless) + "|frames=" + std::to_string(options.frames) + "|fps=" + std::to_string(options.fps) +
           "|hash-every=" + std::to_string(options.clusterHashInterval);
}

}  // namespace

std::vector<std::size_t> ownScreens(const render::WallConfig& wall, const ClusterLink* cluster) {
    std::vector<std::size_t> screens;
    for (std::size_t i = 0; i < wall.screens.size(); ++i)
        if (!cluster || wall.screens[i].node == cluster->rank()) screens.push_back(i);
    return screens;
}

std::unique_ptr<ClusterLink> joinCluster(const ViewOptions& options, const render::WallConfig& wall, const scene::SceneFile& scene) {
    if (!options.cluster) return nullptr;
    auto cluster = std::make_unique<ClusterLink>(options.clusterDeadline, options.clusterHashInterval);
    for (const render::WallScreen& screen : wall.screens)
        if (screen.node >= cluster->size())
            throw ClusterError("cluster: screen '" + screen.screen.name + "' of wall '" + wall.name + "' is on node " + std::to_string(screen.node) +
                               ", but mpirun started " + std::to_string(cluster->size()) + " ranks");
    if (ownScreens(wall, cluster.get()).empty())
        throw ClusterError("cluster: rank " + std::to_string(cluster->rank()) + " draws no screen of wall '" + wall.name +
                           "' (give each rank a screen with \"node\")");
    ClusterFingerprint mine;
    mine.sceneChecksum = scene.checksum();
    mine.wallHash = fnv1a(render::formatWallConfig(wall));
    mine.optionsHash = fnv1a(optionsKey(options));
    mine.version = CW_VERSION;
    mine.scene = options.scene.string();
    cluster->agree(mine);
    return cluster;
}

}  // namespace cw::app
