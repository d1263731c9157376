#pragma once
/// \file
/// What `citywall texture pick --graph G --node ID` needs of a texture graph (TextureGraph.h): the
/// rectify node's settings, the image its corners refer to (the result of its input node, so an
/// undistorted photo where the input is an undistort node), and writing picked corners back.
///
///     const RectifyPick pick = readRectifyPick(graph, "a_r");
///     const PhotoPixels shown = nodeResult(graph, pick.inputId);  // computed once, then cached
///     writeRectifyCorners(graph, "a_r", corners_px);

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <cw/textures/FacadeQuad.h>
#include <cw/textures/PhotoPixels.h>
#include <cw/textures/TextureGraph.h>

namespace cw::textures {

struct RectifyPick {
    std::string inputId;                        ///< the node whose result corners_px refer to
    std::optional<Quad_px> corners_px;          ///< the node's corners, if it has any yet
    std::array<double, 2> size_m{0.0, 0.0};     ///< the facade region's size (the preview's aspect)
    std::vector<std::filesystem::path> photos;  ///< the files of the load nodes upstream (absolute)
};

/// The rectify node `nodeId` of `graphFile`; its corners_px may be missing (not yet picked).
/// \throws cw::Error "FILE: node 'ID' (OP): what" for a malformed graph, an unknown id or a node
/// that is no rectify node.
RectifyPick readRectifyPick(const std::filesystem::path& graphFile, const std::string& nodeId);

/// The result of node `nodeId` (an image node) at full resolution, computing only the nodes it
/// needs that are not cached, and caching them as runTextureGraph does. Writes no output.
/// \throws cw::Error as runTextureGraph.
PhotoPixels nodeResult(const std::filesystem::path& graphFile, const std::string& nodeId,
                       const TextureGraphOptions& options = {});

/// Sets the corners_px of rectify node `nodeId` (rounded to 1/100 px) and changes nothing else:
/// the other nodes and keys stay in their order. Written atomically.
/// \throws cw::Error naming the file and node when the node is no rectify node or the quad is not
/// clockwise convex.
void writeRectifyCorners(const std::filesystem::path& graphFile, const std::string& nodeId, const Quad_px& corners_px);

}  // namespace cw::textures
