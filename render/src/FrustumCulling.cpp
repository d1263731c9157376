#include <cw/render/FrustumCulling.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace cw::render {
namespace {

// Relative to the longest plane normal of the matrix. The far plane of an infinite projection
// cancels to a normal of rounding size (about 1e-16 relative); a real plane this short would
// need a depth range of 1e6 : 1, and dropping a plane only culls less.
constexpr double kDegenerateNormal = 1e-6;

Containment testPlane(const glm::dvec4& plane, const glm::dvec3& lo, const glm::dvec3& hi) {
    const double px = plane.x >= 0.0 ? hi.x : lo.x;
    const double py = plane.y >= 0.0 ? hi.y : lo.y;
    const double pz = plane.z >= 0.0 ? hi.z : lo.z;
    if (plane.x * px + plane.y * py + plane.z * pz + plane.w < 0.0) return Containment::Outside;
    const double nx = plane.x >= 0.0 ? lo.x : hi.x;
    const double ny = plane.y >= 0.0 ? lo.y : hi.y;
    const double nz = plane.z >= 0.0 ? lo.z : hi.z;
    return plane.x * nx + plane.y * ny + plane.z * nz + plane.w >= 0.0 ? Containment::Inside : Containment::Intersects;
}

// One BVH walk against up to kMaxFrustaPerPass volumes at once. Each volume carries a mask of the
// planes a node still straddles: a child lies inside every plane its parent lies inside, so those
// are not tested again, and a node inside all planes of one volume is drawn without going further.
class Traversal {
public:
    Traversal(std::span<const FrustumPlanes> frusta, const SceneLayout& layout, std::uint32_t level,
              std::vector<DrawCommand>& out)
        : m_frusta(frusta), m_nodes(layout.bvhNodes(level)), m_refs(layout.bvhClusters(level)),
          m_clusters(layout.clusters()), m_out(out) {}

    void run() {
        std::array<std::uint8_t, kMaxFrustaPerPass> masks{};
        for (std::size_t f = 0; f < m_frusta.size(); ++f) {
            masks[f] = static_cast<std::uint8_t>((1u << m_frusta[f].count) - 1u);
        }
        visit(0, (1u << m_frusta.size()) - 1u, masks);
    }

    std::uint32_t nodesVisited() const { return m_nodesVisited; }

private:
    void emitLeaf(const BvhNode& leaf) {
        for (std::uint32_t k = leaf.first; k < leaf.first + leaf.clusterCount; ++k) {
            const Cluster& cluster = m_clusters[m_refs[k]];
            m_out.push_back({cluster.indexCount, 1u, cluster.firstIndex, 0, static_cast<std::uint32_t>(cluster.material)});
        }
    }

    void emitSubtree(std::uint32_t index) {
        const BvhNode& node = m_nodes[index];
        if (node.clusterCount != 0) {
            emitLeaf(node);
            return;
        }
        emitSubtree(node.first);
        emitSubtree(node.first + 1);
    }

    void visit(std::uint32_t index, std::uint32_t alive, std::array<std::uint8_t, kMaxFrustaPerPass> masks) {
        ++m_nodesVisited;
        const BvhNode& node = m_nodes[index];
        const glm::dvec3 lo(node.bounds_m.min_m);
        const glm::dvec3 hi(node.bounds_m.max_m);
        std::uint32_t stillAlive = 0;
        for (std::size_t f = 0; f < m_frusta.size(); ++f) {
            if (((alive >> f) & 1u) == 0) continue;
            std::uint32_t mask = masks[f];
            bool outside = false;
            for (std::uint32_t p = 0; p < m_frusta[f].count && !outside; ++p) {
                if (((mask >> p) & 1u) == 0) continue;
                const Containment c = testPlane(m_frusta[f].planes[p], lo, hi);
                if (c == Containment::Outside) outside = true;
                if (c == Containment::Inside) mask &= ~(1u << p);
            }
            if (outside) continue;
            if (mask == 0) {
                emitSubtree(index);
                return;
            }
            masks[f] = static_cast<std::uint8_t>(mask);
            stillAlive |= 1u << f;
        }
        if (stillAlive == 0) return;
        if (node.clusterCount != 0) {
            emitLeaf(node);
            return;
        }
        visit(node.first, stillAlive, masks);
        visit(node.first + 1, stillAlive, masks);
    }

    std::span<const FrustumPlanes> m_frusta;
    std::span<const BvhNode> m_nodes;
    std::span<const std::uint32_t> m_refs;
    std::span<const Cluster> m_clusters;
    std::vector<DrawCommand>& m_out;
    std::uint32_t m_nodesVisited = 0;
};

bool byFirstIndex(const DrawCommand& a, const DrawCommand& b) { return a.firstIndex < b.firstIndex; }

}  // namespace

FrustumPlanes frustumPlanes(const glm::dmat4& clip_city, ClipDepth depth) noexcept {
    // glm is column-major: clip_city[column][row].
    const auto row = [&](int i) {
        return glm::dvec4(clip_city[0][i], clip_city[1][i], clip_city[2][i], clip_city[3][i]);
    };
    const glm::dvec4 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    const std::array<glm::dvec4, 6> candidates{
        r3 + r0, r3 - r0,                                       // left, right: -w <= x <= w
        r3 + r1, r3 - r1,                                       // bottom, top
        depth == ClipDepth::NegativeOneToOne ? r3 + r2 : r2,  // z >= -w or z >= 0
        r3 - r2,                                                // z <= w
    };
    std::array<double, 6> lengths{};
    double longest = 0.0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const glm::dvec4& c = candidates[i];
        const bool finite = std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
        lengths[i] = finite ? glm::length(glm::dvec3(c)) : 0.0;
        longest = std::max(longest, lengths[i]);
    }
    FrustumPlanes frustum;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (!(lengths[i] > kDegenerateNormal * longest)) continue;
        frustum.planes[frustum.count++] = candidates[i] / lengths[i];
    }
    return frustum;
}

Containment classify(const FrustumPlanes& frustum, const Aabb& box) noexcept {
    if (box.empty()) return Containment::Outside;
    const glm::dvec3 lo(box.min_m);
    const glm::dvec3 hi(box.max_m);
    Containment result = Containment::Inside;
    for (std::uint32_t p = 0; p < frustum.count; ++p) {
        const Containment c = testPlane(frustum.planes[p], lo, hi);
        if (c == Containment::Outside) return c;
        if (c == Containment::Intersects) result = c;
    }
    return result;
}

CullStats cullLoa(const SceneLayout& layout, std::uint32_t level, std::span<const glm::dmat4> clip_city,
                  std::vector<DrawCommand>& out, ClipDepth depth) noexcept {
    out.clear();
    CullStats stats;
    const std::uint32_t clusters = layout.clusterCount(level);
    stats.clustersCulled = clusters;
    if (clusters == 0 || clip_city.empty()) return stats;

    const std::size_t passes = (clip_city.size() + kMaxFrustaPerPass - 1) / kMaxFrustaPerPass;
    const std::size_t needed = std::size_t{clusters} * (passes > 1 ? 2 : 1);
    if (out.capacity() < needed) out.reserve(needed);

    std::array<FrustumPlanes, kMaxFrustaPerPass> frusta;
    for (std::size_t pass = 0; pass < passes; ++pass) {
        const std::size_t first = pass * kMaxFrustaPerPass;
        const std::size_t count = std::min(kMaxFrustaPerPass, clip_city.size() - first);
        for (std::size_t f = 0; f < count; ++f) frusta[f] = frustumPlanes(clip_city[first + f], depth);
        Traversal traversal(std::span<const FrustumPlanes>(frusta.data(), count), layout, level, out);
        traversal.run();
        stats.nodesVisited += traversal.nodesVisited();
        if (passes > 1) {
            // Keep out within twice the cluster count: drop what earlier passes found already.
            std::sort(out.begin(), out.end(), byFirstIndex);
            out.erase(std::unique(out.begin(), out.end(),
                                  [](const DrawCommand& a, const DrawCommand& b) { return a.firstIndex == b.firstIndex; }),
                      out.end());
        }
    }
    if (passes == 1) std::sort(out.begin(), out.end(), byFirstIndex);
    stats.clustersVisible = static_cast<std::uint32_t>(out.size());
    stats.clustersCulled = clusters - stats.clustersVisible;

    // Clusters follow each other in the index buffer, so sorted neighbours of one material that
    // touch are one range.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        const DrawCommand& command = out[i];
        stats.triangles += command.count / 3;
        if (kept > 0) {
            DrawCommand& previous = out[kept - 1];
            if (previous.firstIndex + previous.count == command.firstIndex && previous.baseInstance == command.baseInstance) {
                previous.count += command.count;
                continue;
            }
        }
        out[kept++] = command;
    }
    out.resize(kept);
    stats.commands = static_cast<std::uint32_t>(kept);
    return stats;
}

}  // namespace cw::render
