#pragma once
/// \file
/// Block parameters to world geometry, written once as templates on the scalar so that the Ceres
/// cost functions differentiate exactly what the mesher and the report compute (T = double or a
/// ceres::Jet). `params` is the flat vector of every block's parameters, block after block in the
/// order of parameterNames() (see parameterOffsets()).

#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <cw/core/Angles.h>
#include <cw/photomodel/Project.h>

namespace cw::photomodel {

/// Where each block's parameters start in the flat parameter vector; back() is its size.
std::vector<int> parameterOffsets(const Project& project);

/// The flat vector of the initial values the file gives.
std::vector<double> initialParameters(const Project& project);

/// Index of height_m among the block's parameters.
inline int heightIndex(PrimitiveType type) noexcept {
    return type == PrimitiveType::Cylinder || type == PrimitiveType::Cone ? 1 : 2;
}

/// A planar face of a polyhedral primitive: vertex numbers counter-clockwise seen from outside.
using Face = std::vector<int>;
/// The faces of box, wedge, hip and pyramid (empty for cylinder and cone).
std::span<const Face> primitiveFaces(PrimitiveType type) noexcept;
/// The edges [i, j] (i < j) of those faces, each once.
std::vector<std::array<int, 2>> primitiveEdges(PrimitiveType type);

/// T_world_block: p_world = R_z(yaw) p_block + origin.
template <typename T>
struct BlockFrame {
    T cosYaw, sinYaw;
    std::array<T, 3> origin_m;

    std::array<T, 3> toWorld(const std::array<T, 3>& p) const {
        return {cosYaw * p[0] - sinYaw * p[1] + origin_m[0], sinYaw * p[0] + cosYaw * p[1] + origin_m[1], p[2] + origin_m[2]};
    }
};

/// Every block's frame; a child's origin is its parent's top at offset_m.
template <typename T>
std::vector<BlockFrame<T>> blockFrames(const Project& project, const std::vector<int>& offsets, const T* params) {
    std::vector<BlockFrame<T>> frames;
    frames.reserve(project.blocks.size());
    std::vector<double> yaw_rad;
    for (std::size_t b = 0; b < project.blocks.size(); ++b) {
        const Block& block = project.blocks[b];
        if (block.parent < 0) {
            yaw_rad.push_back(radiansFromDegrees(block.yaw_deg));
            frames.push_back({T(std::cos(yaw_rad.back())), T(std::sin(yaw_rad.back())),
                              {T(block.position_m.x), T(block.position_m.y), T(block.position_m.z)}});
            continue;
        }
        const auto parent = static_cast<std::size_t>(block.parent);
        const Block& parentBlock = project.blocks[parent];
        const T& parentHeight = params[offsets[parent] + heightIndex(parentBlock.type)];
        const std::array<T, 3> origin = frames[parent].toWorld({T(block.offset_m.x), T(block.offset_m.y), parentHeight});
        yaw_rad.push_back(yaw_rad[parent] + radiansFromDegrees(block.yaw_deg));
        frames.push_back({T(std::cos(yaw_rad.back())), T(std::sin(yaw_rad.back())), origin});
    }
    return frames;
}

/// Vertex `v` of a polyhedral block in its own frame (see Project.h for the numbering).
template <typename T>
std::array<T, 3> localVertex(PrimitiveType type, const T* p, int v) {
    const T hw = p[0] * 0.5, hd = p[1] * 0.5, h = p[2], zero(0.0);
    if (v < 4) {
        const T x = (v == 0 || v == 3) ? -hw : hw;
        const T y = v < 2 ? -hd : hd;
        return {x, y, zero};
    }
    switch (type) {
    case PrimitiveType::Box: {
        std::array<T, 3> base = localVertex(type, p, v - 4);
        base[2] = h;
        return base;
    }
    case PrimitiveType::Wedge: return {v == 4 ? -hw : hw, zero, h};
    case PrimitiveType::Hip: return {v == 4 ? -hw + hd : hw - hd, zero, h};
    default: return {zero, zero, h};  // pyramid apex
    }
}

/// The world position of vertex `v` of block `b`.
template <typename T>
std::array<T, 3> worldVertex(const Project& project, const std::vector<int>& offsets,
                             const std::vector<BlockFrame<T>>& frames, const T* params, int b, int v) {
    const auto block = static_cast<std::size_t>(b);
    return frames[block].toWorld(localVertex(project.blocks[block].type, params + offsets[block], v));
}

/// A vertical round block (cylinder or cone) in the world: the rim at `bottom` with `radiusBottom`,
/// the rim (or apex) at `top`.
template <typename T>
struct RoundBlock {
    std::array<T, 3> bottom_m, top_m;
    T radiusBottom_m, radiusTop_m;
};

template <typename T>
RoundBlock<T> roundBlock(const Project& project, const std::vector<int>& offsets, const std::vector<BlockFrame<T>>& frames,
                         const T* params, int b) {
    const auto block = static_cast<std::size_t>(b);
    const T* p = params + offsets[block];
    const BlockFrame<T>& frame = frames[block];
    const bool cone = project.blocks[block].type == PrimitiveType::Cone;
    return {frame.origin_m, {frame.origin_m[0], frame.origin_m[1], frame.origin_m[2] + p[1]}, p[0], cone ? T(0.0) : p[0]};
}

}  // namespace cw::photomodel
