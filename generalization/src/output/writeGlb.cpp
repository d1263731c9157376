// glTF 2.0 binary export of the baked meshes (and, with a TexturedLoa0, LOA 0's textured buildings,
// which writeTexturedLoa0.cpp appends to the same buffer).
//
// The model has three buffer views over one buffer (positions, normals, indices) that every mesh's
// accessors index into: one view per accessor would put three JSON objects per feature into the
// header of a file with tens of thousands of features.
//
// tinygltf's implementation comes from Debian's libtinygltf.so (TinyGLTF::TinyGLTF), so this file
// does not define TINYGLTF_IMPLEMENTATION: a second copy would clash with any other user of it.

#include <cw/core/AtomicFile.h>
#include <cw/generalization/export.h>

#include "output/GltfFrame.h"
#include "output/encodePng.h"
#include "output/TexturedLoa0Gltf.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

#include <tiny_gltf.h>

namespace cw::generalization {
namespace {

constexpr int kMaterialBlock = 0;
constexpr int kMaterialLandmark = 1;
constexpr int kMaterialRoad = 2;
constexpr int kMaterialWater = 3;

tinygltf::Material material(const std::string& name, std::array<double, 3> rgb, double roughness) {
    tinygltf::Material result;
    result.name = name;
    result.pbrMetallicRoughness.baseColorFactor = {rgb[0], rgb[1], rgb[2], 1.0};
    result.pbrMetallicRoughness.metallicFactor = 0.0;
    result.pbrMetallicRoughness.roughnessFactor = roughness;
    result.doubleSided = false;
    return result;
}

int materialFor(FeatureKind kind) {
    switch (kind) {
    case FeatureKind::Landmark: return kMaterialLandmark;
    case FeatureKind::Road: return kMaterialRoad;
    case FeatureKind::Water: return kMaterialWater;
    default: return kMaterialBlock;
    }
}

const char* kindName(FeatureKind kind) {
    switch (kind) {
    case FeatureKind::Building: return "building";
    case FeatureKind::Cell: return "cell";
    case FeatureKind::Block: return "block";
    case FeatureKind::Landmark: return "landmark";
    case FeatureKind::Road: return "road";
    case FeatureKind::Water: return "water";
    }
    return "feature";
}

bool usable(const TriangleMesh& mesh) {
    return !mesh.indices.empty() && !mesh.positions_m.empty() && mesh.normals.size() == mesh.positions_m.size();
}

tinygltf::Value extrasFor(const FeatureMesh& feature) {
    tinygltf::Value::Object extras;
    // ids stay below 2^31 in practice; a double keeps larger ones exact all the same.
    extras["id"] = feature.id <= static_cast<FeatureId>(std::numeric_limits<int>::max())
                       ? tinygltf::Value(static_cast<int>(feature.id))
                       : tinygltf::Value(static_cast<double>(feature.id));
    extras["kind"] = tinygltf::Value(std::string(kindName(feature.kind)));
    if (feature.isLandmark) extras["landmark"] = tinygltf::Value(true);
    if (feature.isDynamicLandmark) extras["dynamic_landmark"] = tinygltf::Value(true);
    if (feature.cadModel >= 0) extras["cad_model"] = tinygltf::Value(static_cast<int>(feature.cadModel));
    return tinygltf::Value(std::move(extras));
}

tinygltf::Node loaRoot(int level) {
    tinygltf::Node root;
    root.name = "LOA" + std::to_string(level);
    tinygltf::Value::Object rootExtras;
    rootExtras["loa"] = tinygltf::Value(level);
    root.extras = tinygltf::Value(std::move(rootExtras));
    return root;
}

// The nodes of the meshes shown at `level`, children of a new root node in `scene`.
void addLoaNodes(tinygltf::Model& model, tinygltf::Scene& scene, int level, const std::vector<FeatureMesh>& meshes,
                 const std::vector<int>& meshIndex, const std::vector<int>& moreChildren = {}) {
    const std::uint32_t bit = loaBit(level);
    const auto rootIndex = static_cast<int>(model.nodes.size());
    model.nodes.push_back(loaRoot(level));
    scene.nodes.push_back(rootIndex);
    std::vector<int> children = moreChildren;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        if (meshIndex[i] < 0 || (meshes[i].loaMask & bit) == 0) continue;
        tinygltf::Node child;
        child.name = model.meshes[static_cast<std::size_t>(meshIndex[i])].name;
        child.mesh = meshIndex[i];
        child.extras = extrasFor(meshes[i]);
        children.push_back(static_cast<int>(model.nodes.size()));
        model.nodes.push_back(std::move(child));
    }
    model.nodes[static_cast<std::size_t>(rootIndex)].children = std::move(children);
}

tinygltf::Model emptyModel() {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "citywall";
    model.materials = {material("block", {0.62, 0.62, 0.62}, 0.9), material("landmark", {0.95, 0.55, 0.15}, 0.7),
                       material("road", {0.22, 0.22, 0.24}, 0.95), material("water", {0.25, 0.5, 0.85}, 0.3)};
    return model;
}

// A view of buffer 0 appended to the model; its index. `stride` 0: none (index and image views).
int addBufferView(tinygltf::Model& model, std::size_t offset, std::size_t length, int target, int stride) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    view.target = target;
    view.byteStride = static_cast<std::size_t>(stride);
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size()) - 1;
}

// The usable meshes into one buffer (and `model`'s meshes); returns each feature's mesh index, -1
// where it has none. The buffer is model.buffers[0] when there is one.
std::vector<int> packMeshes(tinygltf::Model& model, const std::vector<FeatureMesh>& meshes, bool keepEmptyBuffer) {
    // Layout: [all positions][all normals][all indices], sized up front and filled in place: the
    // buffer of a large city is ~100 MB, and growing it vertex by vertex dominated the export.
    std::size_t vertexCount = 0, indexCount = 0, meshCount = 0;
    for (const FeatureMesh& feature : meshes) {
        if (!usable(feature.mesh)) continue;
        vertexCount += feature.mesh.positions_m.size();
        indexCount += feature.mesh.indices.size();
        ++meshCount;
    }
    const std::size_t normalStart = vertexCount * 3 * sizeof(float);
    const std::size_t indexStart = 2 * normalStart;
    tinygltf::Buffer buffer;
    buffer.data.resize(indexStart + indexCount * sizeof(std::uint32_t));
    model.accessors.reserve(3 * meshCount);
    model.meshes.reserve(meshCount);
    constexpr int kPositionView = 0, kNormalView = 1, kIndexView = 2;

    std::size_t vertexOffset = 0, indexOffset = 0;  // in elements
    std::vector<int> meshIndex(meshes.size(), -1);
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const TriangleMesh& mesh = meshes[i].mesh;
        if (!usable(mesh)) continue;
        const std::uint32_t maxIndex = *std::max_element(mesh.indices.begin(), mesh.indices.end());
        if (maxIndex >= mesh.positions_m.size()) {
            throw std::runtime_error("mesh of feature " + std::to_string(meshes[i].id) + " indexes past its vertices");
        }
        std::array<double, 3> low{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                                  std::numeric_limits<double>::max()};
        std::array<double, 3> high{-low[0], -low[1], -low[2]};
        const std::size_t positionByte = vertexOffset * 3 * sizeof(float);
        unsigned char* positions = buffer.data.data() + positionByte;
        unsigned char* normals = buffer.data.data() + normalStart + positionByte;
        for (std::size_t v = 0; v < mesh.positions_m.size(); ++v) {
            const std::array<float, 3> position = toGltf(mesh.positions_m[v]);
            const std::array<float, 3> normal = toGltf(mesh.normals[v]);
            std::memcpy(positions + v * sizeof position, position.data(), sizeof position);
            std::memcpy(normals + v * sizeof normal, normal.data(), sizeof normal);
            for (std::size_t c = 0; c < 3; ++c) {
                low[c] = std::min(low[c], static_cast<double>(position[c]));
                high[c] = std::max(high[c], static_cast<double>(position[c]));
            }
        }
        const std::size_t indexByte = indexOffset * sizeof(std::uint32_t);
        std::memcpy(buffer.data.data() + indexStart + indexByte, mesh.indices.data(),
                    mesh.indices.size() * sizeof(std::uint32_t));
        const std::size_t positionOffset = positionByte, normalOffset = positionByte;
        vertexOffset += mesh.positions_m.size();
        indexOffset += mesh.indices.size();

        const auto accessorIndex = static_cast<int>(model.accessors.size());
        tinygltf::Accessor position;
        position.bufferView = kPositionView;
        position.byteOffset = positionOffset;
        position.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        position.type = TINYGLTF_TYPE_VEC3;
        position.count = mesh.positions_m.size();
        position.minValues.assign(low.begin(), low.end());
        position.maxValues.assign(high.begin(), high.end());
        tinygltf::Accessor normal = position;
        normal.bufferView = kNormalView;
        normal.byteOffset = normalOffset;
        normal.minValues.clear();
        normal.maxValues.clear();
        tinygltf::Accessor index;
        index.bufferView = kIndexView;
        index.byteOffset = indexByte;
        index.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        index.type = TINYGLTF_TYPE_SCALAR;
        index.count = mesh.indices.size();
        model.accessors.push_back(std::move(position));
        model.accessors.push_back(std::move(normal));
        model.accessors.push_back(std::move(index));

        tinygltf::Primitive primitive;
        primitive.attributes["POSITION"] = accessorIndex;
        primitive.attributes["NORMAL"] = accessorIndex + 1;
        primitive.indices = accessorIndex + 2;
        primitive.material = materialFor(meshes[i].kind);
        primitive.mode = TINYGLTF_MODE_TRIANGLES;
        tinygltf::Mesh gltfMesh;
        gltfMesh.name = std::string(kindName(meshes[i].kind)) + " " + std::to_string(meshes[i].id);
        gltfMesh.primitives.push_back(std::move(primitive));
        meshIndex[i] = static_cast<int>(model.meshes.size());
        model.meshes.push_back(std::move(gltfMesh));
    }

    // Views shared by several accessors must give their stride (glTF 2.0 3.6.2.4); index views must not.
    if (!model.meshes.empty()) {
        addBufferView(model, 0, normalStart, TINYGLTF_TARGET_ARRAY_BUFFER, 12);
        addBufferView(model, normalStart, indexStart - normalStart, TINYGLTF_TARGET_ARRAY_BUFFER, 12);
        addBufferView(model, indexStart, buffer.data.size() - indexStart, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0);
    }
    if (!model.meshes.empty() || keepEmptyBuffer) model.buffers.push_back(std::move(buffer));
    return meshIndex;
}

tinygltf::Model buildModel(const std::vector<FeatureMesh>& meshes, const GeneralizedCity& generalized,
                           const TexturedLoa0* loa0) {
    tinygltf::Model model = emptyModel();
    const std::vector<int> meshIndex = packMeshes(model, meshes, loa0 != nullptr);

    tinygltf::Scene scene;
    scene.name = "citywall";
    if (loa0) {
        // LOA 0 first: its buildings (textured, appended after the LOA meshes) and its roads and water.
        const std::vector<int> buildings = addTexturedLoa0(model, *loa0);
        addLoaNodes(model, scene, 0, meshes, meshIndex, buildings);
    }
    for (const Loa& loa : generalized.loas) addLoaNodes(model, scene, loa.level, meshes, meshIndex);
    if (!model.buffers.empty() && model.buffers[0].data.empty()) model.buffers.clear();   // glTF: byteLength >= 1
    model.scenes.push_back(std::move(scene));
    model.defaultScene = 0;
    return model;
}

// `model` to `file` as GLB, atomically; `build` errors are reported as failures to write `file`.
void writeModelFile(const std::filesystem::path& file, const std::function<tinygltf::Model()>& build) {
    if (!file.parent_path().empty()) {
        std::error_code error;
        std::filesystem::create_directories(file.parent_path(), error);
        if (error) {
            throw std::runtime_error("cannot write " + file.string() + ": cannot create the directory: " +
                                     error.message());
        }
    }
    tinygltf::Model model;
    try {
        model = build();
    } catch (const std::runtime_error& exception) {
        throw std::runtime_error("cannot write " + file.string() + ": " + exception.what());
    }

    writeFileAtomically(file, [&](const std::filesystem::path& temporary) {
        // tinygltf's own file writer never checks the stream, so write through one we check.
        std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
        if (!stream) throw std::runtime_error("cannot write " + file.string() + ": cannot open " + temporary.string());
        tinygltf::TinyGLTF gltf;
        const bool written = gltf.WriteGltfSceneToStream(&model, stream, false, true);
        stream.close();
        if (!written || !stream) throw std::runtime_error("cannot write " + file.string() + ": write failed");
    });
}

}  // namespace

void writeGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes,
              const GeneralizedCity& generalized, const TexturedLoa0* loa0) {
    writeModelFile(file, [&] { return buildModel(meshes, generalized, loa0); });
}

namespace {

// writeMeshesGlb's model: a root node `rootName` with a node per usable mesh. `meshIndex` gets each
// feature's mesh index (-1: none).
tinygltf::Model meshesModel(const std::vector<FeatureMesh>& meshes, const std::string& rootName, std::vector<int>& meshIndex) {
    tinygltf::Model model = emptyModel();
    meshIndex = packMeshes(model, meshes, false);
    tinygltf::Node root;
    root.name = rootName;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        if (meshIndex[i] < 0) continue;
        tinygltf::Node child;
        child.name = model.meshes[static_cast<std::size_t>(meshIndex[i])].name;
        child.mesh = meshIndex[i];
        child.extras = extrasFor(meshes[i]);
        root.children.push_back(static_cast<int>(model.nodes.size()) + 1);
        model.nodes.push_back(std::move(child));
    }
    // The root goes first: shift the children's indices past it.
    model.nodes.insert(model.nodes.begin(), std::move(root));
    tinygltf::Scene scene;
    scene.name = rootName;
    scene.nodes.push_back(0);
    model.scenes.push_back(std::move(scene));
    model.defaultScene = 0;
    return model;
}

void appendAligned(std::vector<unsigned char>& buffer, const void* data, std::size_t bytes) {
    const auto* begin = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), begin, begin + bytes);
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);  // the next view starts 4-aligned (glTF 3.6.2.4)
}

// The atlas as a PNG in the binary chunk, a material that samples it, and every mesh's uvs_m as
// its TEXCOORD_0 through that material.
void addAtlas(tinygltf::Model& model, const std::vector<FeatureMesh>& meshes, const std::vector<int>& meshIndex,
              const materials::Image& atlas) {
    if (model.buffers.empty()) return;
    std::vector<unsigned char>& buffer = model.buffers[0].data;
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);
    const std::size_t uvStart = buffer.size();
    std::vector<std::size_t> uvOffset(meshes.size(), 0);
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        if (meshIndex[i] < 0) continue;
        if (meshes[i].mesh.uvs_m.size() != meshes[i].mesh.positions_m.size())
            throw std::runtime_error("mesh of feature " + std::to_string(meshes[i].id) + " has no texture coordinate per vertex");
        uvOffset[i] = buffer.size() - uvStart;
        appendAligned(buffer, meshes[i].mesh.uvs_m.data(), meshes[i].mesh.uvs_m.size() * sizeof(glm::vec2));
    }
    const int uvView = addBufferView(model, uvStart, buffer.size() - uvStart, TINYGLTF_TARGET_ARRAY_BUFFER, 8);
    const std::vector<std::uint8_t> png = encodePng(atlas, 3);
    const std::size_t imageStart = buffer.size();
    appendAligned(buffer, png.data(), png.size());
    tinygltf::Image image;
    image.name = "atlas";
    image.mimeType = "image/png";
    image.bufferView = addBufferView(model, imageStart, png.size(), 0, 0);
    model.images.push_back(std::move(image));
    tinygltf::Sampler sampler;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    model.samplers.push_back(sampler);
    tinygltf::Texture texture;
    texture.source = static_cast<int>(model.images.size()) - 1;
    texture.sampler = static_cast<int>(model.samplers.size()) - 1;
    model.textures.push_back(texture);
    tinygltf::Material textured = material("atlas", {1.0, 1.0, 1.0}, 0.9);
    textured.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model.textures.size()) - 1;
    model.materials.push_back(std::move(textured));
    const int materialIndex = static_cast<int>(model.materials.size()) - 1;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        if (meshIndex[i] < 0) continue;
        tinygltf::Accessor uv;
        uv.bufferView = uvView;
        uv.byteOffset = uvOffset[i];
        uv.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        uv.type = TINYGLTF_TYPE_VEC2;
        uv.count = meshes[i].mesh.uvs_m.size();
        model.accessors.push_back(std::move(uv));
        tinygltf::Primitive& primitive = model.meshes[static_cast<std::size_t>(meshIndex[i])].primitives.front();
        primitive.attributes["TEXCOORD_0"] = static_cast<int>(model.accessors.size()) - 1;
        primitive.material = materialIndex;
    }
    model.buffers[0].data.shrink_to_fit();
}

}  // namespace

void writeMeshesGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes, const std::string& rootName) {
    writeModelFile(file, [&] {
        std::vector<int> meshIndex;
        return meshesModel(meshes, rootName, meshIndex);
    });
}

void writeTexturedMeshesGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes, const materials::Image& atlas,
                            const std::string& rootName) {
    writeModelFile(file, [&] {
        std::vector<int> meshIndex;
        tinygltf::Model model = meshesModel(meshes, rootName, meshIndex);
        addAtlas(model, meshes, meshIndex, atlas);
        return model;
    });
}

}  // namespace cw::generalization
