#pragma once
// `view --cluster`'s start: which screens this rank draws, and the ranks' agreement on what they
// show (ClusterLink.h) before the first frame.

#include <cstddef>
#include <memory>
#include <vector>

#include <cw/render/WallConfig.h>
#include <cw/scene/SceneFile.h>

#include "ClusterLink.h"

namespace cw::app {

struct ViewOptions;

/// The screens (indices into wall.screens) rank `rank` draws: those whose node it is; every
/// screen without a cluster (`cluster` null).
std::vector<std::size_t> ownScreens(const render::WallConfig& wall, const ClusterLink* cluster);

/// Joins the cluster when options.cluster: checks that the wall's nodes are the ranks mpirun
/// started (each draws a screen, no screen on a rank that does not exist), then agrees with the
/// other ranks on the scene, the wall and the options. Null without --cluster.
/// \throws ClusterError (one line) when they disagree.
std::unique_ptr<ClusterLink> joinCluster(const ViewOptions& options, const render::WallConfig& wall, const scene::SceneFile& scene);

}  // namespace cw::app
