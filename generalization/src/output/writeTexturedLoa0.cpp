// LOA 0 as glTF with its look (TexturedLoa0Gltf.h).
//
// glTF samples one texture set per primitive, so what the renderer composes per pixel is split
// here: splitFacade() cuts each building into roof, wall and opening tiles, plain tiles use the
// library material tiled by its real size (UV = metres / size_m), and opening tiles a wall + window
// (or wall + door) composite made once per pair and tile size the city uses. Materials and images
// are shared by every building that uses them, so the file grows with the buildings' geometry,
// not with their count times their textures.
//
// glTF puts UV (0, 0) at the top left of an image with V down; our V runs up the wall, so V is
// negated and images stay upright.

#include "output/TexturedLoa0Gltf.h"

#include "output/FacadeComposites.h"
#include "output/FacadeTiles.h"
#include "output/GltfFrame.h"
#include "output/encodePng.h"
#include "parallel.h"

#include <cw/core/Error.h>
#include <cw/materials/FacadeDraw.h>
#include <cw/materials/MaterialLibrary.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <string>

namespace cw::generalization {
namespace {

using materials::Category;

constexpr double kDefaultColumnWidth_m = 2.5;   // facades.glsl's column without a window material
constexpr int kSampler = 0;
constexpr unsigned kEncodeThreads = 2;   // the library's habit (facades.cpp): preprocessing shares the machine

std::int32_t materialOf(const materials::BuildingMaterials& drawn, Category category) {
    return drawn.material[static_cast<std::size_t>(category)];
}

void appendAligned(std::vector<unsigned char>& buffer, const void* data, std::size_t bytes) {
    const auto* begin = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), begin, begin + bytes);
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);   // the next view starts 4-aligned (glTF 3.6.2.4)
}

// The glTF materials, textures and images, each made the first time a building uses it.
class Loa0Materials {
public:
    Loa0Materials(tinygltf::Model& model, MapCache& maps) : m_model(model), m_maps(maps) {
        tinygltf::Sampler sampler;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
        m_sampler = static_cast<int>(m_model.samplers.size());
        m_model.samplers.push_back(sampler);
    }

    /// A library material tiled over metres; `material` < 0: an untextured grey.
    int plain(std::int32_t material) {
        if (const auto found = m_plain.find(material); found != m_plain.end()) return found->second;
        tinygltf::Material gltf;
        if (material < 0) {
            gltf.name = "building";
            gltf.pbrMetallicRoughness.baseColorFactor = {0.62, 0.62, 0.62, 1.0};
            gltf.pbrMetallicRoughness.metallicFactor = 0.0;
            gltf.pbrMetallicRoughness.roughnessFactor = 0.9;
        } else {
            const materials::Material& source = m_maps.library().materials.at(static_cast<std::size_t>(material));
            gltf.name = source.name;
            gltf.pbrMetallicRoughness.baseColorTexture.index = mapTexture(source.albedo);
            gltf.pbrMetallicRoughness.baseColorFactor = {source.tint[0], source.tint[1], source.tint[2], 1.0};
            if (!source.normal.empty()) gltf.normalTexture.index = mapTexture(source.normal);
            setOrm(gltf, source.orm.empty() ? -1 : mapTexture(source.orm));
        }
        return m_plain[material] = add(std::move(gltf));
    }

    /// A wall + opening tile (composeTile()), composed and encoded later by finish().
    int composite(const CompositeTile& tile) {
        if (const auto found = m_composites.find(tile); found != m_composites.end()) return found->second;
        const auto& library = m_maps.library().materials;
        std::string name = library.at(tile.wall).name + "+" + library.at(tile.opening).name;
        if (const int uses = ++m_names[name]; uses > 1) name += " " + std::to_string(uses);
        for (const std::uint32_t material : {tile.wall, tile.opening}) {   // loaded here: finish() only reads them
            for (const std::string* map : {&library[material].albedo, &library[material].normal, &library[material].orm}) {
                m_maps.find(*map);
            }
        }
        const bool hasNormal = !library[tile.wall].normal.empty() || !library[tile.opening].normal.empty();
        tinygltf::Material gltf;
        gltf.name = name;
        const int first = static_cast<int>(m_model.textures.size());
        gltf.pbrMetallicRoughness.baseColorTexture.index = texture(name + " albedo");
        if (hasNormal) gltf.normalTexture.index = texture(name + " normal");
        setOrm(gltf, texture(name + " orm"));
        m_jobs.push_back({first, [this, tile, hasNormal] {
                              const CompositeMaps maps = composeTile(m_maps, tile);
                              std::vector<std::vector<std::uint8_t>> pngs{encodePng(maps.albedo, 3)};
                              if (hasNormal) pngs.push_back(encodePng(maps.normal, 3));
                              pngs.push_back(encodePng(maps.orm, 3));
                              return pngs;
                          }});
        return m_composites[tile] = add(std::move(gltf));
    }

    /// Composes and encodes every texture asked for, on two threads, and embeds them in the order
    /// they were asked for (so the file is the same on every run).
    void finish() {
        std::vector<std::vector<std::vector<std::uint8_t>>> pngs(m_jobs.size());
        parallelFor(m_jobs.size(), kEncodeThreads, [&](std::size_t job, unsigned) { pngs[job] = m_jobs[job].encode(); });
        std::vector<unsigned char>& buffer = m_model.buffers.at(0).data;
        for (std::size_t job = 0; job < m_jobs.size(); ++job) {
            for (std::size_t k = 0; k < pngs[job].size(); ++k) {
                const std::vector<std::uint8_t>& png = pngs[job][k];
                tinygltf::BufferView view;
                view.buffer = 0;
                view.byteOffset = buffer.size();
                view.byteLength = png.size();
                appendAligned(buffer, png.data(), png.size());
                const int texture = m_jobs[job].firstTexture + static_cast<int>(k);
                tinygltf::Image& image = m_model.images.at(static_cast<std::size_t>(m_model.textures.at(static_cast<std::size_t>(texture)).source));
                image.bufferView = static_cast<int>(m_model.bufferViews.size());
                m_model.bufferViews.push_back(view);
            }
        }
        m_jobs.clear();
    }

private:
    // The ORM map is glTF's metallicRoughness (G roughness, B metalness) and occlusion (R) at once.
    static void setOrm(tinygltf::Material& gltf, int texture) {
        if (texture < 0) {   // MaterialLibrary.h's defaults
            gltf.pbrMetallicRoughness.metallicFactor = 0.0;
            gltf.pbrMetallicRoughness.roughnessFactor = 0.8;
            return;
        }
        gltf.pbrMetallicRoughness.metallicRoughnessTexture.index = texture;
        gltf.pbrMetallicRoughness.metallicFactor = 1.0;
        gltf.pbrMetallicRoughness.roughnessFactor = 1.0;
        gltf.occlusionTexture.index = texture;
    }

    int add(tinygltf::Material material) {
        m_model.materials.push_back(std::move(material));
        return static_cast<int>(m_model.materials.size()) - 1;
    }

    int mapTexture(const std::string& map) {
        if (const auto found = m_mapTextures.find(map); found != m_mapTextures.end()) return found->second;
        const materials::Image* image = m_maps.find(map);   // loaded here: finish() only reads it
        const int index = texture(map);
        m_jobs.push_back({index, [image] { return std::vector<std::vector<std::uint8_t>>{encodePng(*image, 3)}; }});
        return m_mapTextures[map] = index;
    }

    // A texture sampling an image that finish() embeds in the binary chunk (a buffer view, no URI).
    int texture(const std::string& name) {
        tinygltf::Image image;
        image.name = name;
        image.mimeType = "image/png";
        tinygltf::Texture texture;
        texture.source = static_cast<int>(m_model.images.size());
        texture.sampler = m_sampler;
        m_model.images.push_back(std::move(image));
        m_model.textures.push_back(texture);
        return static_cast<int>(m_model.textures.size()) - 1;
    }

    // PNGs for the textures from firstTexture on.
    struct Job {
        int firstTexture = 0;
        std::function<std::vector<std::vector<std::uint8_t>>()> encode;
    };

    tinygltf::Model& m_model;
    MapCache& m_maps;
    int m_sampler = kSampler;
    std::map<std::int32_t, int> m_plain;
    std::map<CompositeTile, int> m_composites;
    std::map<std::string, int> m_mapTextures;
    std::map<std::string, int> m_names;
    std::vector<Job> m_jobs;
};

// Vertex data of every LOA 0 building, written to the buffer once all are known.
struct Loa0Vertices {
    std::vector<float> positions, normals, uvs;
    std::vector<std::uint32_t> indices;
    std::size_t vertexCount() const noexcept { return positions.size() / 3; }
};

// Where one tile's texture coordinates come from: metres / real size, or tiles as they are.
struct TilePlacement {
    int material = 0;
    float uScale = 1.0f, vScale = 1.0f;
};

// A door's width in its column to 1/16: finer matters nowhere, and doors of about one width share.
constexpr double kDoorSteps = 16.0;
float quantised(double fraction) {
    return static_cast<float>(std::max(1.0, std::round(fraction * kDoorSteps)) / kDoorSteps);
}

std::uint32_t repeats(double tile_m, double material_m) {
    return static_cast<std::uint32_t>(std::max(1.0, std::round(tile_m / material_m)));
}

// Which openings a building's materials give its facade: none without a wall to compose them over.
FacadeOpenings openingsOf(const materials::MaterialLibrary& library, const materials::BuildingMaterials& drawn) {
    if (materialOf(drawn, Category::Wall) < 0) return {};
    const std::int32_t door = materialOf(drawn, Category::Door);
    return {materialOf(drawn, Category::GroundWindow) >= 0, materialOf(drawn, Category::UpperWindow) >= 0, door >= 0,
            door >= 0 ? library.materials.at(static_cast<std::size_t>(door)).size_m[1] : 0.0f};
}

// The material and UV scale of each tile kind one building shows (the others stay default), so
// that a material or composite exists only where some building uses it.
std::array<TilePlacement, kFacadeTileCount> placements(Loa0Materials& gltf, const materials::MaterialLibrary& library,
                                                        const materials::BuildingMaterials& drawn,
                                                        const FacadeLayout& layout, const FacadeTiles& tiles) {
    const std::int32_t wall = materialOf(drawn, Category::Wall), roof = materialOf(drawn, Category::Roof);
    const std::int32_t ground = materialOf(drawn, Category::GroundWindow), upper = materialOf(drawn, Category::UpperWindow);
    const std::int32_t door = materialOf(drawn, Category::Door);
    const auto size = [&](std::int32_t material, int axis) {
        return static_cast<double>(library.materials.at(static_cast<std::size_t>(material)).size_m[static_cast<std::size_t>(axis)]);
    };
    const double column_m = upper >= 0 ? size(upper, 0) : ground >= 0 ? size(ground, 0) : kDefaultColumnWidth_m;
    const auto tiled = [&](std::int32_t material) {
        return material < 0 ? TilePlacement{gltf.plain(material)}
                            : TilePlacement{gltf.plain(material), static_cast<float>(1.0 / size(material, 0)),
                                            static_cast<float>(1.0 / size(material, 1))};
    };
    const auto composite = [&](std::int32_t opening, bool isDoor, double height_m) {
        CompositeTile tile{static_cast<std::uint32_t>(wall), static_cast<std::uint32_t>(opening), isDoor,
                           repeats(column_m, size(wall, 0)), repeats(height_m, size(wall, 1))};
        if (isDoor) {   // facades.glsl: the door's width against the upper window's
            tile.doorWidth = quantised(size(opening, 0) / (upper >= 0 ? size(upper, 0) : kDefaultColumnWidth_m));
        }
        return TilePlacement{gltf.composite(tile)};
    };
    std::array<TilePlacement, kFacadeTileCount> result;
    const auto shows = [&](FacadeTile tile) { return !tiles.pieces[static_cast<std::size_t>(tile)].indices.empty(); };
    if (shows(FacadeTile::Roof)) result[static_cast<std::size_t>(FacadeTile::Roof)] = tiled(roof >= 0 ? roof : wall);
    if (shows(FacadeTile::Wall)) result[static_cast<std::size_t>(FacadeTile::Wall)] = tiled(wall);
    if (shows(FacadeTile::GroundWindow)) {
        result[static_cast<std::size_t>(FacadeTile::GroundWindow)] = composite(ground, false, layout.groundFloor_m);
    }
    if (shows(FacadeTile::UpperWindow)) {
        result[static_cast<std::size_t>(FacadeTile::UpperWindow)] = composite(upper, false, layout.floorHeight_m);
    }
    if (shows(FacadeTile::Door)) result[static_cast<std::size_t>(FacadeTile::Door)] = composite(door, true, size(door, 1));
    return result;
}

// One building's mesh: its vertices appended to `vertices`, one primitive per material; the
// accessors' offsets are into the views addTexturedLoa0() makes afterwards.
tinygltf::Mesh buildingMesh(tinygltf::Model& model, Loa0Vertices& vertices, const FacadeTiles& tiles,
                            const std::array<TilePlacement, kFacadeTileCount>& placement) {
    const std::size_t firstVertex = vertices.vertexCount();
    std::map<int, std::vector<std::uint32_t>> indicesByMaterial;
    std::array<double, 3> low{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                              std::numeric_limits<double>::max()};
    std::array<double, 3> high{-low[0], -low[1], -low[2]};
    for (std::size_t kind = 0; kind < kFacadeTileCount; ++kind) {
        const TriangleMesh& piece = tiles.pieces[kind];
        if (piece.indices.empty()) continue;
        const auto base = static_cast<std::uint32_t>(vertices.vertexCount() - firstVertex);
        for (std::size_t v = 0; v < piece.positions_m.size(); ++v) {
            const std::array<float, 3> position = toGltf(piece.positions_m[v]), normal = toGltf(piece.normals[v]);
            vertices.positions.insert(vertices.positions.end(), position.begin(), position.end());
            vertices.normals.insert(vertices.normals.end(), normal.begin(), normal.end());
            vertices.uvs.push_back(piece.uvs_m[v].x * placement[kind].uScale);
            vertices.uvs.push_back(-piece.uvs_m[v].y * placement[kind].vScale);
            for (std::size_t c = 0; c < 3; ++c) {
                low[c] = std::min(low[c], static_cast<double>(position[c]));
                high[c] = std::max(high[c], static_cast<double>(position[c]));
            }
        }
        std::vector<std::uint32_t>& indices = indicesByMaterial[placement[kind].material];
        for (const std::uint32_t index : piece.indices) indices.push_back(base + index);
    }
    const std::size_t vertexCount = vertices.vertexCount() - firstVertex;
    tinygltf::Mesh mesh;
    if (vertexCount == 0) return mesh;

    const auto accessor = [&](int view, std::size_t byteOffset, int componentType, int type, std::size_t count) {
        tinygltf::Accessor result;
        result.bufferView = view;
        result.byteOffset = byteOffset;
        result.componentType = componentType;
        result.type = type;
        result.count = count;
        model.accessors.push_back(std::move(result));
        return static_cast<int>(model.accessors.size()) - 1;
    };
    // Views 0..3 stand for positions, normals, UVs and indices until addTexturedLoa0() renumbers them.
    const int position = accessor(0, firstVertex * 12, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertexCount);
    model.accessors[static_cast<std::size_t>(position)].minValues.assign(low.begin(), low.end());
    model.accessors[static_cast<std::size_t>(position)].maxValues.assign(high.begin(), high.end());
    const int normal = accessor(1, firstVertex * 12, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertexCount);
    const int uv = accessor(2, firstVertex * 8, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, vertexCount);
    for (auto& [material, indices] : indicesByMaterial) {
        tinygltf::Primitive primitive;
        primitive.attributes["POSITION"] = position;
        primitive.attributes["NORMAL"] = normal;
        primitive.attributes["TEXCOORD_0"] = uv;
        primitive.indices = accessor(3, vertices.indices.size() * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                     TINYGLTF_TYPE_SCALAR, indices.size());
        primitive.material = material;
        primitive.mode = TINYGLTF_MODE_TRIANGLES;
        vertices.indices.insert(vertices.indices.end(), indices.begin(), indices.end());
        mesh.primitives.push_back(std::move(primitive));
    }
    return mesh;
}

// The four vertex views after the images, and the LOA 0 accessors pointed at them.
void writeVertices(tinygltf::Model& model, const Loa0Vertices& vertices, std::size_t firstAccessor) {
    std::vector<unsigned char>& buffer = model.buffers.at(0).data;
    const auto firstView = static_cast<int>(model.bufferViews.size());
    const auto addView = [&](const void* data, std::size_t bytes, int target, std::size_t stride) {
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buffer.size();
        view.byteLength = bytes;
        view.target = target;
        view.byteStride = stride;
        appendAligned(buffer, data, bytes);
        model.bufferViews.push_back(view);
    };
    addView(vertices.positions.data(), vertices.positions.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER, 12);
    addView(vertices.normals.data(), vertices.normals.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER, 12);
    addView(vertices.uvs.data(), vertices.uvs.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER, 8);
    addView(vertices.indices.data(), vertices.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0);
    for (std::size_t a = firstAccessor; a < model.accessors.size(); ++a) model.accessors[a].bufferView += firstView;
}

tinygltf::Value extrasFor(std::size_t building, const std::string& style) {
    tinygltf::Value::Object extras;
    extras["id"] = building <= static_cast<std::size_t>(std::numeric_limits<int>::max())
                       ? tinygltf::Value(static_cast<int>(building))
                       : tinygltf::Value(static_cast<double>(building));
    extras["kind"] = tinygltf::Value(std::string("building"));
    if (!style.empty()) extras["style"] = tinygltf::Value(style);
    return tinygltf::Value(std::move(extras));
}

}  // namespace

std::vector<int> addTexturedLoa0(tinygltf::Model& model, const TexturedLoa0& loa0) {
    const std::uint32_t size_px = loa0.textureSize_px;
    if (size_px < 16 || size_px > 2048 || (size_px & (size_px - 1)) != 0) {
        throw Error("LOA 0", "texture size " + std::to_string(size_px) + " is not a power of two in 16..2048");
    }
    std::vector<int> nodes;
    if (loa0.cityAsItIs == nullptr) return nodes;
    const materials::MaterialLibrary fallbackLibrary;   // without looks: every building untextured grey
    const materials::MaterialLibrary& library = loa0.looks.library ? *loa0.looks.library : fallbackLibrary;
    MapCache maps(library, size_px);
    Loa0Materials gltf(model, maps);
    Loa0Vertices vertices;
    const std::size_t firstAccessor = model.accessors.size();
    for (const FeatureMesh& feature : loa0.cityAsItIs->meshes) {
        const std::size_t building = feature.id;
        const bool drawn = loa0.looks.library && loa0.looks.perBuilding && building < loa0.looks.perBuilding->size();
        const materials::BuildingMaterials looks = drawn ? (*loa0.looks.perBuilding)[building] : materials::BuildingMaterials{};
        const FacadeLayout layout =
            building < loa0.cityAsItIs->facades.size() ? loa0.cityAsItIs->facades[building] : FacadeLayout{};
        const FacadeTiles tiles = splitFacade(feature.mesh, layout, openingsOf(library, looks));
        tinygltf::Mesh mesh = buildingMesh(model, vertices, tiles, placements(gltf, library, looks, layout, tiles));
        if (mesh.primitives.empty()) continue;
        mesh.name = "building " + std::to_string(building);
        tinygltf::Node node;
        node.name = mesh.name;
        node.mesh = static_cast<int>(model.meshes.size());
        node.extras = extrasFor(building, drawn && looks.style < library.styles.size() ? library.styles[looks.style].name : "");
        model.meshes.push_back(std::move(mesh));
        nodes.push_back(static_cast<int>(model.nodes.size()));
        model.nodes.push_back(std::move(node));
    }
    gltf.finish();
    if (!nodes.empty()) writeVertices(model, vertices, firstAccessor);
    return nodes;
}

}  // namespace cw::generalization
