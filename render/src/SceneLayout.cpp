#include <cw/render/SceneLayout.h>

#include <cw/render/DynamicLandmarks.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <thread>

#include <sys/mman.h>

namespace cw::render {

namespace detail {

class SceneLayoutBuilder {
public:
    static SceneLayout build(const SceneTables& scene, const SceneLayoutOptions& options, bool checkIndexValues);
};

}  // namespace detail

namespace {

// Morton codes interleave 16 bits of x (even bits) and 16 bits of y (odd bits).
constexpr int kMortonBits = 32;

std::uint32_t spreadBits(std::uint32_t v) {
    v &= 0xffffu;
    v = (v | (v << 8)) & 0x00ff00ffu;
    v = (v | (v << 4)) & 0x0f0f0f0fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
}

std::uint32_t compactBits(std::uint32_t v) {
    v &= 0x55555555u;
    v = (v | (v >> 1)) & 0x33333333u;
    v = (v | (v >> 2)) & 0x0f0f0f0fu;
    v = (v | (v >> 4)) & 0x00ff00ffu;
    v = (v | (v >> 8)) & 0x0000ffffu;
    return v;
}

// The quadtree cell of all codes that agree with `code` on bits >= freeBits, in quantized units.
struct CellRegion {
    std::uint32_t x0, y0, x1, y1;  // half-open

    std::uint64_t halfPerimeter() const { return std::uint64_t{x1 - x0} + (y1 - y0); }
    CellRegion joined(const CellRegion& other) const {
        return {std::min(x0, other.x0), std::min(y0, other.y0), std::max(x1, other.x1), std::max(y1, other.y1)};
    }
};

CellRegion cellRegion(std::uint32_t code, int freeBits) {
    const std::uint32_t prefix = freeBits >= kMortonBits ? 0u : (code >> freeBits) << freeBits;
    const std::uint32_t x0 = compactBits(prefix);
    const std::uint32_t y0 = compactBits(prefix >> 1);
    const int xFree = (freeBits + 1) / 2;  // even positions below freeBits
    const int yFree = freeBits / 2;
    return {x0, y0, x0 + (1u << xFree), y0 + (1u << yFree)};
}

bool finiteBounds(const float* min_m, const float* max_m) {
    for (int axis = 0; axis < 3; ++axis) {
        if (!std::isfinite(min_m[axis]) || !std::isfinite(max_m[axis]) || !(min_m[axis] <= max_m[axis])) return false;
    }
    return true;
}

// Per valid mesh, what the layout needs of it.
struct MeshEntry {
    std::uint64_t partition;  // material << 33 | textured << 32 | loaMask: the sort key, then morton, then mesh
    std::uint32_t morton;
    std::uint32_t mesh;
};

Aabb bakedBounds(const scene::SceneMesh& mesh) {
    return {{mesh.boundsMin_m[0], mesh.boundsMin_m[1], mesh.boundsMin_m[2]},
            {mesh.boundsMax_m[0], mesh.boundsMax_m[1], mesh.boundsMax_m[2]}};
}

// Mesh bounds: the baked ones, or for the rare mesh whose baked bounds are broken, those of its
// vertices, kept aside (a box per mesh would be MBs of scratch memory touched for the first time).
class MeshBounds {
public:
    explicit MeshBounds(std::span<const scene::SceneMesh> meshes) : m_meshes(meshes) {}

    // Meshes must be added in increasing index order.
    void addRecomputed(std::uint32_t mesh, const Aabb& box_m) { m_recomputed.emplace_back(mesh, box_m); }

    Aabb operator()(std::uint32_t mesh) const {
        const scene::SceneMesh& baked = m_meshes[mesh];
        if (finiteBounds(baked.boundsMin_m, baked.boundsMax_m)) return bakedBounds(baked);
        const auto found = std::lower_bound(m_recomputed.begin(), m_recomputed.end(), mesh,
                                            [](const auto& entry, std::uint32_t m) { return entry.first < m; });
        return found != m_recomputed.end() && found->first == mesh ? found->second : Aabb{};
    }

private:
    std::span<const scene::SceneMesh> m_meshes;
    std::vector<std::pair<std::uint32_t, Aabb>> m_recomputed;
};

// What culling must allow for a dynamic landmark (see buildSceneLayout()).
struct LandmarkGrowth {
    struct Entry {
        std::uint32_t featureId;
        float maxScale;
        glm::vec3 centre_m;
    };
    std::vector<Entry> byFeature;  // sorted by featureId
    float maxScale = 1.0f;
    float margin_m = 0.0f;

    LandmarkGrowth(std::span<const scene::SceneDynamicLandmark> landmarks, double marginRadii) {
        double largestEnlargedRadius_m = 0.0;
        for (const scene::SceneDynamicLandmark& landmark : landmarks) {
            const double dStart_m = landmark.dStart_m;
            const double dEnd_m = landmark.dEnd_m;
            // The quadratic's maximum is at the middle of [dStart, dEnd]; landmarkScale() gives 1
            // for degenerate intervals, as the shader's scale is.
            const double scale = std::max(1.0, landmarkScale(0.5 * (dStart_m + dEnd_m), dStart_m, dEnd_m));
            const glm::vec3 centre_m(landmark.centre_m[0], landmark.centre_m[1], landmark.centre_m[2]);
            if (!std::isfinite(scale) || !std::isfinite(centre_m.x) || !std::isfinite(centre_m.y) ||
                !std::isfinite(centre_m.z)) {
                continue;
            }
            byFeature.push_back({landmark.featureId, static_cast<float>(scale), centre_m});
            maxScale = std::max(maxScale, static_cast<float>(scale));
            if (std::isfinite(landmark.radius_m) && landmark.radius_m > 0.0f) {
                largestEnlargedRadius_m = std::max(largestEnlargedRadius_m, scale * landmark.radius_m);
            }
        }
        std::sort(byFeature.begin(), byFeature.end(), [](const Entry& a, const Entry& b) {
            return a.featureId < b.featureId;
        });
        const double margin = std::isfinite(marginRadii) && marginRadii > 0.0 ? marginRadii : 0.0;
        margin_m = static_cast<float>(margin * largestEnlargedRadius_m);
    }

    Aabb grow(const Aabb& box_m, std::uint32_t featureId) const {
        const auto found = std::lower_bound(byFeature.begin(), byFeature.end(), featureId,
                                            [](const Entry& entry, std::uint32_t id) { return entry.featureId < id; });
        float scale = maxScale;
        glm::vec3 centre_m(0.5f * (box_m.min_m.x + box_m.max_m.x), 0.5f * (box_m.min_m.y + box_m.max_m.y),
                           box_m.min_m.z);
        if (found != byFeature.end() && found->featureId == featureId) {
            scale = found->maxScale;
            centre_m = found->centre_m;
        }
        // p -> centre + s (p - centre) is monotonic in s for every vertex, so the boxes at s = 1 and
        // at the largest s together bound every scale in between.
        Aabb grown = box_m;
        grown.extend({centre_m + scale * (box_m.min_m - centre_m), centre_m + scale * (box_m.max_m - centre_m)});
        grown.min_m.x -= margin_m;
        grown.min_m.y -= margin_m;
        grown.max_m.x += margin_m;
        grown.max_m.y += margin_m;
        return grown;
    }
};

// Cuts one partition (entries [begin, end) of one (material, textured, loaMask), Morton-sorted) into
// quadtree cells that fit the target, then joins consecutive cells while they fit and stay
// compact. Appends [first, last) entry ranges to `groups`.
class PartitionCutter {
public:
    PartitionCutter(std::span<const MeshEntry> entries, std::span<const std::uint64_t> trianglePrefix,
                    std::uint64_t target)
        : m_entries(entries), m_prefix(trianglePrefix), m_target(target) {}

    void cut(std::uint32_t begin, std::uint32_t end, std::vector<std::pair<std::uint32_t, std::uint32_t>>& groups) {
        m_cells.clear();
        split(begin, end, kMortonBits);
        std::size_t i = 0;
        while (i < m_cells.size()) {
            Cell joined = m_cells[i++];
            while (i < m_cells.size()) {
                const Cell& next = m_cells[i];
                const CellRegion region = joined.region.joined(next.region);
                if (triangles(joined.first, next.last) > m_target ||
                    region.halfPerimeter() > joined.region.halfPerimeter() + next.region.halfPerimeter()) {
                    break;
                }
                joined.last = next.last;
                joined.region = region;
                ++i;
            }
            groups.emplace_back(joined.first, joined.last);
        }
    }

private:
    struct Cell {
        std::uint32_t first, last;
        CellRegion region;
    };

    std::uint64_t triangles(std::uint32_t begin, std::uint32_t end) const { return m_prefix[end] - m_prefix[begin]; }

    // freeBits: the codes of [begin, end) agree on every bit from freeBits up.
    void split(std::uint32_t begin, std::uint32_t end, int freeBits) {
        if (end - begin == 1 || triangles(begin, end) <= m_target) {
            m_cells.push_back({begin, end, cellRegion(m_entries[begin].morton, freeBits)});
            return;
        }
        const std::uint32_t difference = m_entries[begin].morton ^ m_entries[end - 1].morton;
        if (difference == 0) {
            // One code (meshes at one spot): halve by triangles.
            const std::uint64_t half = m_prefix[begin] + triangles(begin, end) / 2;
            auto mid = static_cast<std::uint32_t>(
                std::upper_bound(m_prefix.begin() + begin + 1, m_prefix.begin() + end, half) - m_prefix.begin());
            mid = std::clamp(mid - 1, begin + 1, end - 1);
            split(begin, mid, 0);
            split(mid, end, 0);
            return;
        }
        const int bit = std::bit_width(difference) - 1;
        const auto first = m_entries.begin() + begin;
        const auto last = m_entries.begin() + end;
        const auto mid = static_cast<std::uint32_t>(
            std::partition_point(first, last, [bit](const MeshEntry& e) { return ((e.morton >> bit) & 1u) == 0; }) -
            m_entries.begin());
        split(begin, mid, bit);
        split(mid, end, bit);
    }

    std::span<const MeshEntry> m_entries;
    std::span<const std::uint64_t> m_prefix;
    std::uint64_t m_target;
    std::vector<Cell> m_cells;
};

// A binary BVH over some clusters: median split on the longest axis of the cull-box centres.
class BvhBuilder {
public:
    BvhBuilder(std::span<const Cluster> clusters, std::vector<BvhNode>& nodes, std::vector<std::uint32_t>& refs)
        : m_clusters(clusters), m_nodes(nodes), m_refs(refs) {}

    void build() {
        m_nodes.clear();
        if (m_refs.empty()) return;
        m_nodes.reserve(2 * m_refs.size() - 1);
        m_nodes.emplace_back();
        buildNode(0, 0, static_cast<std::uint32_t>(m_refs.size()));
    }

private:
    glm::vec3 centre(std::uint32_t cluster) const {
        const Aabb& box = m_clusters[cluster].cullBounds_m;
        return 0.5f * (box.min_m + box.max_m);
    }

    void buildNode(std::size_t node, std::uint32_t begin, std::uint32_t end) {
        Aabb bounds;
        Aabb centres;
        for (std::uint32_t i = begin; i < end; ++i) {
            bounds.extend(m_clusters[m_refs[i]].cullBounds_m);
            const glm::vec3 c = centre(m_refs[i]);
            centres.extend({c, c});
        }
        m_nodes[node].bounds_m = bounds;
        if (end - begin == 1) {
            m_nodes[node].first = begin;
            m_nodes[node].clusterCount = 1;
            return;
        }
        const glm::vec3 extent = centres.max_m - centres.min_m;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        const std::uint32_t mid = begin + (end - begin) / 2;
        // Ties broken by cluster index, so the tree does not depend on nth_element's internals.
        std::nth_element(m_refs.begin() + begin, m_refs.begin() + mid, m_refs.begin() + end,
                         [&](std::uint32_t a, std::uint32_t b) {
                             const float ca = centre(a)[axis];
                             const float cb = centre(b)[axis];
                             return ca < cb || (ca == cb && a < b);
                         });
        const auto left = static_cast<std::uint32_t>(m_nodes.size());
        m_nodes[node].first = left;
        m_nodes[node].clusterCount = 0;
        m_nodes.emplace_back();
        m_nodes.emplace_back();
        buildNode(left, begin, mid);
        buildNode(left + 1, mid, end);
    }

    std::span<const Cluster> m_clusters;
    std::vector<BvhNode>& m_nodes;
    std::vector<std::uint32_t>& m_refs;
};

// Copies mesh index ranges into the new buffer. The copy of a large city (~100 MB) is bound by
// first-touch page faults of the new buffer, which a second thread halves.
void copyIndices(std::span<const std::uint32_t> source, std::span<const scene::SceneMesh> meshes,
                 std::span<const std::uint32_t> order, std::span<const std::uint32_t> targetOffsets,
                 std::uint32_t* target) {
    const auto copyRange = [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const scene::SceneMesh& mesh = meshes[order[i]];
            std::memcpy(target + targetOffsets[i], source.data() + mesh.firstIndex, mesh.indexCount * sizeof(std::uint32_t));
        }
    };
    const std::size_t total = order.empty() ? 0 : targetOffsets[order.size() - 1] + meshes[order.back()].indexCount;
    if (total < (std::size_t{1} << 22)) {
        copyRange(0, order.size());
        return;
    }
    // Split at the mesh where half of the indices are written.
    const auto half = static_cast<std::size_t>(
        std::upper_bound(targetOffsets.begin(), targetOffsets.end(), static_cast<std::uint32_t>(total / 2)) -
        targetOffsets.begin());
    std::jthread secondHalf(copyRange, half, order.size());
    copyRange(0, half);
}

// The index buffer of a large city is 100 MB written once, right after allocation, so its cost is
// first-touch page faults: 2 MB pages make 512 times fewer (on a virtual machine, where each 4 KB
// fault costs about 10 us, the copy takes 20 ms instead of 400 ms).
constexpr std::size_t kHugePage = std::size_t{2} << 20;

std::uint32_t* allocateIndexBuffer(std::size_t count) {
    const std::size_t bytes = std::max<std::size_t>(count, 1) * sizeof(std::uint32_t);
    void* memory = nullptr;
    if (bytes >= kHugePage) {
        const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
        memory = std::aligned_alloc(kHugePage, rounded);
        if (memory) madvise(memory, rounded, MADV_HUGEPAGE);  // a hint: failure only costs speed
    } else {
        memory = std::malloc(bytes);
    }
    if (!memory) throw std::bad_alloc();
    return static_cast<std::uint32_t*>(memory);
}

}  // namespace

void detail::IndexBufferDeleter::operator()(std::uint32_t* indices) const noexcept { std::free(indices); }

const SceneLayout::Level* SceneLayout::level(std::uint32_t level) const noexcept {
    if (level > scene::kMaxLoa) return nullptr;
    const std::uint8_t slot = m_levelSlot[level];
    return slot == 0 ? nullptr : &m_levels[slot - 1u];
}

Aabb SceneLayout::bounds(std::uint32_t level) const noexcept {
    const Level* found = this->level(level);
    return found ? found->bounds_m : Aabb{};
}

std::uint64_t SceneLayout::triangles(std::uint32_t level) const noexcept {
    const Level* found = this->level(level);
    return found ? found->triangles : 0;
}

std::uint32_t SceneLayout::clusterCount(std::uint32_t level) const noexcept {
    const Level* found = this->level(level);
    return found ? static_cast<std::uint32_t>(found->clusters.size()) : 0;
}

std::span<const BvhNode> SceneLayout::bvhNodes(std::uint32_t level) const noexcept {
    const Level* found = this->level(level);
    return found ? std::span<const BvhNode>(found->nodes) : std::span<const BvhNode>();
}

std::span<const std::uint32_t> SceneLayout::bvhClusters(std::uint32_t level) const noexcept {
    const Level* found = this->level(level);
    return found ? std::span<const std::uint32_t>(found->clusters) : std::span<const std::uint32_t>();
}

SceneLayout detail::SceneLayoutBuilder::build(const SceneTables& scene, const SceneLayoutOptions& options,
                                              bool checkIndexValues) {
    SceneLayout layout;
    const std::span<const scene::SceneMesh> meshes = scene.meshes;
    const std::span<const std::uint32_t> indices = scene.indices;
    const std::span<const scene::SceneVertex> vertices = scene.vertices;
    const LandmarkGrowth growth(scene.dynamicLandmarks, options.dynamicLandmarkMarginRadii);

    // 1. Valid meshes, their materials and boxes.
    std::vector<MeshEntry> entries;
    entries.reserve(meshes.size());
    MeshBounds boundsOf(meshes);
    float minX = std::numeric_limits<float>::infinity(), minY = minX;
    float maxX = -minX, maxY = -minX;
    for (std::uint32_t i = 0; i < meshes.size(); ++i) {
        const scene::SceneMesh& mesh = meshes[i];
        if (mesh.indexCount == 0) continue;
        const bool inRange = std::uint64_t{mesh.firstIndex} + mesh.indexCount <= indices.size();
        const bool knownKind = static_cast<std::uint32_t>(mesh.kind) <= static_cast<std::uint32_t>(scene::kLastSceneKind) &&
                               static_cast<std::uint32_t>(mesh.groundClass) <= static_cast<std::uint32_t>(scene::kLastSceneGroundClass);
        if (!inRange || mesh.indexCount % 3 != 0 || !knownKind) {
            ++layout.m_skippedMeshes;
            continue;
        }
        const std::span<const std::uint32_t> range = indices.subspan(mesh.firstIndex, mesh.indexCount);
        if (checkIndexValues && *std::max_element(range.begin(), range.end()) >= vertices.size()) {
            ++layout.m_skippedMeshes;
            continue;
        }
        const Material material = materialOf(mesh.kind, scene::vertexFlags(vertices[range[0]].normalAndFlags), mesh.groundClass);
        const bool textured = std::any_of(range.begin(), range.end(), [&](std::uint32_t index) {
            return scene::surfaceKind(vertices[index].surface) != scene::SurfaceKind::Abstract;
        });
        Aabb box;
        bool unbounded = false;
        if (finiteBounds(mesh.boundsMin_m, mesh.boundsMax_m)) {
            box = bakedBounds(mesh);
        } else {
            for (const std::uint32_t index : range) {
                const glm::vec3 p(vertices[index].position_m[0], vertices[index].position_m[1],
                                  vertices[index].position_m[2]);
                box.extend({p, p});
            }
            if (!std::isfinite(box.min_m.x + box.min_m.y + box.min_m.z + box.max_m.x + box.max_m.y + box.max_m.z)) {
                // Non-finite vertices: culling cannot bound them, so they are never culled.
                const float huge = std::numeric_limits<float>::max();
                box = {glm::vec3(-huge), glm::vec3(huge)};
                unbounded = true;
            }
            boundsOf.addRecomputed(i, box);
        }
        if (!unbounded) {  // it would leave every other mesh the same Morton code
            minX = std::min(minX, box.min_m.x);
            minY = std::min(minY, box.min_m.y);
            maxX = std::max(maxX, box.max_m.x);
            maxY = std::max(maxY, box.max_m.y);
        }
        entries.push_back({(std::uint64_t{static_cast<std::uint32_t>(material)} << 33) | (std::uint64_t{textured} << 32) |
                               mesh.loaMask,
                           0u, i});
    }

    // 2. Morton order within each (material, textured, loaMask) partition.
    // One scale for both axes, so that quadtree cells are square in metres and clusters compact.
    const double extent_m = std::max(double(maxX) - minX, double(maxY) - minY);
    const double scaleX = extent_m > 0.0 ? 65535.0 / extent_m : 0.0;
    const double scaleY = scaleX;
    const auto quantize = [](double value) {
        return static_cast<std::uint32_t>(std::clamp(value, 0.0, 65535.0));
    };
    for (MeshEntry& entry : entries) {
        const Aabb box = boundsOf(entry.mesh);
        const double cx = 0.5 * (double(box.min_m.x) + box.max_m.x);
        const double cy = 0.5 * (double(box.min_m.y) + box.max_m.y);
        entry.morton = spreadBits(quantize((cx - minX) * scaleX)) | (spreadBits(quantize((cy - minY) * scaleY)) << 1);
    }
    std::sort(entries.begin(), entries.end(), [](const MeshEntry& a, const MeshEntry& b) {
        if (a.partition != b.partition) return a.partition < b.partition;
        if (a.morton != b.morton) return a.morton < b.morton;
        return a.mesh < b.mesh;
    });

    // 3. Clusters.
    std::vector<std::uint64_t> trianglePrefix(entries.size() + 1, 0);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        trianglePrefix[i + 1] = trianglePrefix[i] + meshes[entries[i].mesh].indexCount / 3;
    }
    PartitionCutter cutter(entries, trianglePrefix, std::max<std::uint32_t>(options.targetClusterTriangles, 1u));
    std::vector<std::pair<std::uint32_t, std::uint32_t>> groups;
    for (std::uint32_t begin = 0; begin < entries.size();) {
        std::uint32_t end = begin + 1;
        while (end < entries.size() && entries[end].partition == entries[begin].partition) ++end;
        cutter.cut(begin, end, groups);
        begin = end;
    }
    const std::uint64_t totalIndices = 3 * trianglePrefix.back();
    if (totalIndices > std::numeric_limits<std::uint32_t>::max()) {
        // Cannot happen for a valid scene (mesh ranges are disjoint parts of a 32-bit-indexed
        // buffer) but may for overlapping ranges: keep what a 32-bit firstIndex can address.
        const auto fits = std::upper_bound(groups.begin(), groups.end(), std::numeric_limits<std::uint32_t>::max(),
                                           [&](std::uint64_t limit, const auto& group) {
                                               return 3 * trianglePrefix[group.second] > limit;
                                           });
        for (auto group = fits; group != groups.end(); ++group) layout.m_skippedMeshes += group->second - group->first;
        groups.erase(fits, groups.end());
    }

    layout.m_meshOrder.resize(groups.empty() ? 0 : groups.back().second);
    std::vector<std::uint32_t> targetOffsets(layout.m_meshOrder.size());
    layout.m_clusters.reserve(groups.size());
    for (const auto& [first, last] : groups) {
        Cluster cluster;
        cluster.firstIndex = static_cast<std::uint32_t>(3 * trianglePrefix[first]);
        cluster.triangleCount = static_cast<std::uint32_t>(trianglePrefix[last] - trianglePrefix[first]);
        cluster.indexCount = 3 * cluster.triangleCount;
        cluster.loaMask = static_cast<std::uint32_t>(entries[first].partition);
        cluster.material = static_cast<Material>(entries[first].partition >> 33);
        cluster.textured = ((entries[first].partition >> 32) & 1u) != 0;
        cluster.firstMesh = first;
        cluster.meshCount = last - first;
        for (std::uint32_t i = first; i < last; ++i) {
            const std::uint32_t mesh = entries[i].mesh;
            const Aabb box = boundsOf(mesh);
            cluster.bounds_m.extend(box);
            cluster.cullBounds_m.extend(cluster.material == Material::DynamicLandmark
                                            ? growth.grow(box, meshes[mesh].featureId)
                                            : box);
            layout.m_meshOrder[i] = mesh;
            targetOffsets[i] = static_cast<std::uint32_t>(3 * trianglePrefix[i]);
        }
        layout.m_bounds_m.extend(cluster.bounds_m);
        layout.m_clusters.push_back(cluster);
    }

    // 4. The index buffer.
    layout.m_indexCount = layout.m_meshOrder.empty() ? 0 : 3 * trianglePrefix[layout.m_meshOrder.size()];
    layout.m_indices.reset(allocateIndexBuffer(layout.m_indexCount));
    copyIndices(indices, meshes, layout.m_meshOrder, targetOffsets, layout.m_indices.get());

    // 5. One BVH per level.
    std::array<bool, scene::kMaxLoa + 1> present{};
    for (const scene::SceneLoa& loa : scene.loas) {
        if (loa.level <= scene::kMaxLoa) present[loa.level] = true;
    }
    for (std::uint32_t level = 0; level <= scene::kMaxLoa; ++level) {
        if (!present[level]) continue;
        layout.m_levelSlot[level] = static_cast<std::uint8_t>(layout.m_levels.size() + 1);
        layout.m_levelList.push_back(level);
        SceneLayout::Level& data = layout.m_levels.emplace_back();
        const std::uint32_t bit = scene::loaBit(level);
        for (std::uint32_t c = 0; c < layout.m_clusters.size(); ++c) {
            const Cluster& cluster = layout.m_clusters[c];
            if ((cluster.loaMask & bit) == 0) continue;
            data.clusters.push_back(c);
            data.bounds_m.extend(cluster.bounds_m);
            data.triangles += cluster.triangleCount;
        }
        BvhBuilder(layout.m_clusters, data.nodes, data.clusters).build();
    }
    return layout;
}

SceneLayout buildSceneLayout(const SceneTables& scene, const SceneLayoutOptions& options) {
    return detail::SceneLayoutBuilder::build(scene, options, true);
}

SceneLayout buildSceneLayout(const scene::SceneFile& scene, const SceneLayoutOptions& options) {
    const SceneTables tables{scene.vertices(), scene.indices(), scene.meshes(), scene.loas(), scene.dynamicLandmarks()};
    return detail::SceneLayoutBuilder::build(tables, options, false);
}

}  // namespace cw::render
