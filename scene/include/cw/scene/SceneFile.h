#pragma once
/// \file
/// The baked scene file (.cwscene): the contract between preprocessing and rendering.
///
/// Layout (little endian, every section 16-byte aligned):
///   SceneFileHeader | SectionEntry[sectionCount] | section payloads
/// The header's checksum is CRC-32 over the whole file (the checksum field read as zero). Sections are arrays of the
/// plain structs below, so a reader maps the file (one read) and points spans into it: no parsing
/// per vertex. A reader rejects other magic, another major version, a bad checksum, or any section
/// that runs past the end or has a size that is not a multiple of its element size, meshes of
/// unknown kinds or ground classes, and surfaces, facades and materials that point past their tables.
///
///     const SceneFile scene = SceneFile::open("city.cwscene");  // throws cw::Error naming the file
///     upload(scene.vertices(), scene.indices());

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace cw::scene {

inline constexpr std::array<char, 8> kSceneMagic{'C', 'W', 'S', 'C', 'E', 'N', 'E', '\0'};
/// 3: SceneMesh::groundClass and SceneKind::Terrain.
/// 4: LOA 0 (the city as it is), so loaMask is bit `level`; SceneVertex gains texture coordinates and
///    a surface; facades, materials and texture layers (version 3 files must be baked again).
/// 5: dynamic landmarks carry a label (name and reasons) in the string table.
inline constexpr std::uint32_t kSceneVersionMajor = 5;
inline constexpr std::uint32_t kSceneVersionMinor = 0;

/// What a mesh or feature is (values are stable: they are stored in files).
/// Terrain meshes are tiles of the terrain of one ground class each, shown in every LOA; they have
/// no SceneFeature (their featureId is kSceneNoFeature).
enum class SceneKind : std::uint32_t {
    Building = 0, Cell = 1, Block = 2, Landmark = 3, Road = 4, Water = 5, Terrain = 6 };
inline constexpr SceneKind kLastSceneKind = SceneKind::Terrain;

/// What the ground of a terrain mesh is (generalization::GroundClass; values are stored in files).
enum class SceneGroundClass : std::uint32_t { Open = 0, Street = 1, Building = 2, Water = 3 };
inline constexpr SceneGroundClass kLastSceneGroundClass = SceneGroundClass::Water;

/// The feature id of meshes that stand for no feature (terrain).
inline constexpr std::uint32_t kSceneNoFeature = 0xffffffffu;

/// LOAs are 0 (the city as it is: every source building, textured and roofed) to kMaxLoa (LOA 1..n are
/// seed 000's abstractions); SceneMesh::loaMask has bit loaBit(level) set for each level that shows it.
inline constexpr std::uint32_t kMaxLoa = 31;
constexpr std::uint32_t loaBit(std::uint32_t level) noexcept { return level <= kMaxLoa ? 1u << level : 0u; }

/// Vertex flags, stored in the two top bits of SceneVertex::normalAndFlags.
inline constexpr std::uint32_t kVertexLandmark = 1u << 0;         ///< isLandmark of seed 000 §4.4
inline constexpr std::uint32_t kVertexDynamicLandmark = 1u << 1;  ///< scaled per frame

/// What a triangle's pixels show, from SceneVertex::surface (packSurface()).
enum class SurfaceKind : std::uint32_t {
    Abstract = 0,   ///< seed 000's readable colours: the draw's material (blocks, cells, roads, terrain)
    Wall = 1,       ///< a facade wall: wall material, ground floor with door and windows, upper windows
    PartyWall = 2,  ///< a wall shared with a neighbour, or too narrow for a window: wall material only
    Roof = 3,       ///< the facade's roof material
    Textured = 4,   ///< one material, uv in its repeats (CAD models); the index is a SceneMaterial
};
inline constexpr SurfaceKind kLastSurfaceKind = SurfaceKind::Textured;
inline constexpr std::uint32_t kMaxSurfaceIndex = (1u << 24) - 1u;

/// A surface kind and the SceneFacade (Wall, PartyWall, Roof) or SceneMaterial (Textured) it uses.
constexpr std::uint32_t packSurface(SurfaceKind kind, std::uint32_t index) noexcept {
    return (static_cast<std::uint32_t>(kind) << 24) | (index & kMaxSurfaceIndex);
}
constexpr SurfaceKind surfaceKind(std::uint32_t surface) noexcept { return static_cast<SurfaceKind>(surface >> 24); }
constexpr std::uint32_t surfaceIndex(std::uint32_t surface) noexcept { return surface & kMaxSurfaceIndex; }

/// 36 bytes: scene files of large cities are hundreds of MB, and every byte is read, uploaded and
/// drawn. The normal is GL_INT_2_10_10_10_REV (signed normalized x, y, z in bits 0-29), which GL
/// reads directly as a normalized vertex attribute; the 2-bit w holds the flags.
///
/// Texture coordinates follow seed 001 §3: V along the direction of greatest ascent (up on walls, up
/// the slope on roofs, north on flat roofs), U = V x N (generalization/facades.h says why), both in
/// metres, so a material repeats at its
/// real size (SceneMaterial::size_m). On walls V is metres above the building's base, and windowU
/// counts window columns: U stretched per wall so that a whole number of window tiles fits it, and
/// running on around the building so that SceneFacade::doorColumn names one column of one wall.
/// The tangent frame is U, V and N: shaders rebuild it from the normal and the rule above.
struct SceneVertex {
    float position_m[3];          ///< city frame: x east, y north, z up
    std::uint32_t normalAndFlags;  ///< see packNormalAndFlags()
    std::uint32_t featureId;
    float uv_m[2];                 ///< Textured: in the material's repeats instead
    float windowU;                 ///< Wall: window columns; else 0
    std::uint32_t surface;         ///< packSurface(); 0 is Abstract
};
static_assert(sizeof(SceneVertex) == 36);

/// Packs a unit normal (components in [-1, 1]) and two flag bits.
constexpr std::uint32_t packNormalAndFlags(float x, float y, float z, std::uint32_t flags) {
    const auto snorm10 = [](float value) {
        const float clamped = value < -1.0f ? -1.0f : (value > 1.0f ? 1.0f : value);
        const float scaled = clamped * 511.0f;
        const auto rounded = static_cast<std::int32_t>(scaled < 0.0f ? scaled - 0.5f : scaled + 0.5f);
        return static_cast<std::uint32_t>(rounded) & 0x3ffu;
    };
    return snorm10(x) | (snorm10(y) << 10) | (snorm10(z) << 20) | ((flags & 0x3u) << 30);
}

/// The normal of packNormalAndFlags(), each component within 1/511 of the packed one.
inline std::array<float, 3> unpackNormal(std::uint32_t normalAndFlags) {
    const auto snorm10 = [](std::uint32_t bits) {
        const std::int32_t value = static_cast<std::int32_t>(bits << 22) >> 22;  // sign-extend 10 bits
        const float scaled = static_cast<float>(value) / 511.0f;
        return scaled < -1.0f ? -1.0f : scaled;
    };
    return {snorm10(normalAndFlags & 0x3ffu), snorm10((normalAndFlags >> 10) & 0x3ffu),
            snorm10((normalAndFlags >> 20) & 0x3ffu)};
}

constexpr std::uint32_t vertexFlags(std::uint32_t normalAndFlags) { return normalAndFlags >> 30; }

/// A draw range: one feature's triangles, and the LOAs that show it.
struct SceneMesh {
    std::uint32_t featureId;
    SceneKind kind;
    std::uint32_t loaMask;       ///< loaBit(level) for every level that shows it
    std::uint32_t firstIndex;    ///< into indices()
    std::uint32_t indexCount;
    std::int32_t cadModel;       ///< index into cadModels(), or -1
    float boundsMin_m[3];
    float boundsMax_m[3];
    SceneGroundClass groundClass;  ///< SceneKind::Terrain: its ground; Open for every other kind
};
static_assert(sizeof(SceneMesh) == 52);

/// Every feature of every LOA with its generalizes-to link (seed 000 Fig. 4).
struct SceneFeature {
    std::uint32_t id;
    std::uint32_t generalizesTo;   ///< 0xffffffff: none
    SceneKind kind;
    std::uint32_t loa;             ///< 0 for source buildings (LOA 0), else the generalized LOA
    float height_m;
    float centroid_m[2];
    std::uint32_t hierarchyLevel;  ///< landmarks: highest hierarchy level reached; else 0
};
static_assert(sizeof(SceneFeature) == 32);

struct SceneLoa {
    std::uint32_t level;
    std::uint32_t minRoadWeight;
    std::uint32_t streets;
    std::uint32_t cells;
    std::uint32_t blocks;
    std::uint32_t landmarks;
    std::uint32_t slivers;
    float coverage;
};
static_assert(sizeof(SceneLoa) == 32);

struct SceneDynamicLandmark {
    std::uint32_t featureId;
    float centre_m[3];      ///< base centre: footprint centroid at the base height
    float height_m;
    float radius_m;
    float dStart_m;
    float dEnd_m;
    std::uint32_t topLevel;
    std::uint32_t labelOffset;  ///< into the string table (encodeScene fills it): see SceneFile::label()
    std::uint32_t reserved[2];
};
static_assert(sizeof(SceneDynamicLandmark) == 48);

/// A landmark hierarchy entry: building feature id at one level.
struct SceneHierarchyNode {
    std::uint32_t level;
    std::uint32_t featureId;
};
static_assert(sizeof(SceneHierarchyNode) == 8);

struct SceneCadModel {
    std::uint32_t featureId;     ///< the footprint building
    std::uint32_t pathOffset;    ///< into the string table, NUL-terminated
    std::uint32_t reserved[2];
    float T_city_model[16];      ///< column-major 4x4
};
static_assert(sizeof(SceneCadModel) == 80);

/// No material for a category of a facade.
inline constexpr std::uint16_t kNoSceneMaterial = 0xffff;

/// What a facade's material categories are (materials::Category; values are stored in files).
enum class SceneMaterialCategory : std::uint32_t {
    Wall = 0, GroundWindow = 1, UpperWindow = 2, Door = 3, Roof = 4, Glass = 5 };
inline constexpr std::size_t kSceneMaterialCategories = 6;

/// One building's facade (seed 001 §3): one material per category for the whole building, and the
/// floor layout its walls are split into per pixel. std430-compatible: the shaders read the array as
/// a storage buffer (the material pairs as uvec3, little endian).
struct SceneFacade {
    std::uint16_t material[kSceneMaterialCategories];  ///< index into materials() per SceneMaterialCategory, or kNoSceneMaterial
    std::uint32_t doorColumn;  ///< the window column (SceneVertex::windowU) of the door, or 0xffffffff
    float groundFloor_m;       ///< height of the ground floor (doors, ground windows)
    float floorHeight_m;       ///< of each upper floor (upper windows)
    float wallTop_m;           ///< height of the eaves above the base: no window reaches above it
    float reserved;
};
static_assert(sizeof(SceneFacade) == 32);

/// A material of the library: which texture array layers hold its maps, and its real size. std430-compatible.
struct SceneMaterial {
    std::int32_t albedoLayer;   ///< sRGB with alpha (windows and doors: the mask composed over the wall)
    std::int32_t normalLayer;   ///< tangent-space normal map, OpenGL convention; -1: flat
    std::int32_t ormLayer;      ///< occlusion, roughness, metalness; -1: 1, 0.8, 0
    SceneMaterialCategory category;
    float size_m[2];            ///< one repeat: width along U, height along V
    /// The ORM layer's mean roughness and metalness (0.8, 0 without one): what a pixel covering many
    /// texels shows, so the renderer fetches the maps only where their detail is seen.
    float meanRoughnessMetalness[2];
    float tint[4];              ///< linear RGB multiplier; alpha: the ORM map's mean occlusion (1 without one)
    /// Where the albedo's alpha is above zero, in texture coordinates of one repeat (s0, t0, s1, t1;
    /// t = 0 is the image's top row): a window or door tile is fetched only there. 0, 0, 1, 1 for
    /// opaque materials.
    float openingBox[4];
};
static_assert(sizeof(SceneMaterial) == 64);

/// The texture arrays: square RGBA8 layers of layerSize pixels, rows top first as images are stored
/// (texture coordinate t = 0 is an image's top row), level 0 only (the renderer builds
/// the mipmaps on upload, which is faster than reading them).
struct SceneTextureInfo {
    std::uint32_t layerSize;
    std::uint32_t albedoLayers;
    std::uint32_t normalLayers;
    std::uint32_t ormLayers;
};
static_assert(sizeof(SceneTextureInfo) == 16);

/// An allocator whose resize() leaves new elements default-initialized: a city's vertex buffer is
/// hundreds of MB that is written right after it is sized, and zeroing it first is a second pass
/// over memory touched for the first time.
template <typename T>
struct UninitializedAllocator : std::allocator<T> {
    template <typename U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() = default;
    template <typename U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
    template <typename U>
    void construct(U* where) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(where)) U;
    }
    template <typename U, typename... Args>
    void construct(U* where, Args&&... args) {
        ::new (static_cast<void*>(where)) U(std::forward<Args>(args)...);
    }
};

/// A large scene buffer (see UninitializedAllocator).
template <typename T>
using SceneBuffer = std::vector<T, UninitializedAllocator<T>>;

/// Everything a scene holds, as owned vectors: what the preprocessor fills and encodeScene() writes.
struct SceneData {
    std::string crs;               ///< the city frame's CRS (PROJ string), city = crs - origin
    double origin[2] = {0.0, 0.0};
    std::string inputKey;          ///< identifies inputs and options, so an unchanged run can reuse the file
    SceneBuffer<SceneVertex> vertices;
    SceneBuffer<std::uint32_t> indices;
    std::vector<SceneMesh> meshes;
    std::vector<SceneFeature> features;
    std::vector<SceneLoa> loas;
    std::vector<SceneDynamicLandmark> dynamicLandmarks;
    /// Parallel to dynamicLandmarks: what the viewer names it ("Palais Princier (wikipedia, castle)"), or empty.
    std::vector<std::string> dynamicLandmarkLabels;
    std::vector<SceneHierarchyNode> hierarchy;
    std::vector<SceneCadModel> cadModels;
    std::vector<std::string> cadModelPaths;   ///< parallel to cadModels (encodeScene fills pathOffset)
    std::vector<SceneFacade> facades;
    std::vector<SceneMaterial> materials;
    SceneTextureInfo textures{0, 0, 0, 0};
    std::vector<std::uint8_t> albedoTexels;   ///< textures.albedoLayers layers of layerSize^2 RGBA8
    std::vector<std::uint8_t> normalTexels;
    std::vector<std::uint8_t> ormTexels;
};

/// Writes the scene file for data through `write`, piece by piece, with no copy of the payload:
/// a large city's scene is hundreds of MB, and copying it costs as much as writing it.
void encodeScene(const SceneData& data, const std::function<void(std::span<const std::byte>)>& write);
/// The bytes of a scene file for data, in one buffer.
std::vector<std::byte> encodeScene(const SceneData& data);

/// A scene file held in memory, validated; spans point into its buffer, so it is move-only.
class SceneFile {
public:
    ~SceneFile();
    SceneFile(SceneFile&&) noexcept;
    SceneFile& operator=(SceneFile&&) noexcept;

    /// Maps (read-only) and validates a file; throws cw::Error naming the file ("path: what") when it
    /// cannot be opened or mapped or is not a valid scene file. Mapping instead of reading hands out the page cache's own pages: a large
    /// city's file is not copied into fresh memory before it is uploaded, which costs as much as
    /// the upload. A file replaced after open() (preprocess renames a new one into place) leaves
    /// this mapping intact.
    static SceneFile open(const std::filesystem::path& path);
    /// Validates bytes already in memory (takes ownership); throws cw::Error naming `source` ("source:
    /// what") when they are not a valid scene file.
    static SceneFile fromBytes(std::vector<std::byte> bytes, std::string_view source);

    std::string_view crs() const;
    std::array<double, 2> origin() const;
    std::string_view inputKey() const;
    /// The header's CRC-32 of the whole file (validated by open()): what a cluster's ranks compare.
    std::uint32_t checksum() const;
    std::span<const SceneVertex> vertices() const;
    std::span<const std::uint32_t> indices() const;
    std::span<const SceneMesh> meshes() const;
    std::span<const SceneFeature> features() const;
    std::span<const SceneLoa> loas() const;
    std::span<const SceneDynamicLandmark> dynamicLandmarks() const;
    std::span<const SceneHierarchyNode> hierarchy() const;
    std::span<const SceneCadModel> cadModels() const;
    std::span<const SceneFacade> facades() const;
    std::span<const SceneMaterial> materials() const;
    /// All zero for a scene without textures.
    SceneTextureInfo textures() const;
    std::span<const std::uint8_t> albedoTexels() const;
    std::span<const std::uint8_t> normalTexels() const;
    std::span<const std::uint8_t> ormTexels() const;
    /// The path of a CAD model, from the string table.
    std::string_view cadModelPath(const SceneCadModel& model) const;
    /// A dynamic landmark's label (its name and why it is a landmark), from the string table; may be empty.
    std::string_view label(const SceneDynamicLandmark& landmark) const;

private:
    struct Sections;
    SceneFile() = default;
    static SceneFile fromStorage(std::span<const std::byte> bytes, std::shared_ptr<const void> storage,
                                 std::string_view source);
    std::shared_ptr<const void> m_storage;  // owns the bytes the spans point into: a vector or a mapping
    std::unique_ptr<const Sections> m_sections;
};

}  // namespace cw::scene
