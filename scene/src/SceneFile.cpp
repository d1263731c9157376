#include <cw/scene/SceneFile.h>

#include <cw/core/Error.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <functional>
#include <type_traits>

#include <cerrno>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

namespace cw::scene {
namespace {

// Section ids are stored in files: append, never renumber.
enum class SectionId : std::uint32_t {
    Vertices = 1,
    Indices = 2,
    Meshes = 3,
    Features = 4,
    Loas = 5,
    DynamicLandmarks = 6,
    Hierarchy = 7,
    CadModels = 8,
    Strings = 9,   // NUL-terminated UTF-8: crs, inputKey, then CAD model paths
    Facades = 10,
    Materials = 11,
    TextureInfo = 12,  // one SceneTextureInfo, or none
    AlbedoTexels = 13,
    NormalTexels = 14,
    OrmTexels = 15,
};

struct SceneFileHeader {
    std::array<char, 8> magic;
    std::uint32_t versionMajor;
    std::uint32_t versionMinor;
    std::uint32_t sectionCount;
    std::uint32_t checksum;      // CRC-32 of the whole file, this field taken as zero
    std::uint64_t fileSize;
    double origin[2];
    std::uint32_t crsOffset;     // into the string section
    std::uint32_t inputKeyOffset;
    std::uint32_t reserved[2];
};
static_assert(sizeof(SceneFileHeader) == 64);
static_assert(offsetof(SceneFileHeader, checksum) == 20);

struct SectionEntry {
    SectionId id;
    std::uint32_t elementSize;
    std::uint64_t offset;        // from the start of the file, 16-byte aligned
    std::uint64_t size;          // bytes
};
static_assert(sizeof(SectionEntry) == 24);

constexpr std::size_t kAlignment = 16;

std::size_t alignUp(std::size_t value) { return (value + kAlignment - 1) / kAlignment * kAlignment; }

std::uint32_t crc32Of(const std::byte* data, std::size_t size) {
    uLong crc = crc32(0L, Z_NULL, 0);
    // zlib takes uInt lengths: feed large buffers in chunks.
    while (size > 0) {
        const std::size_t chunk = std::min<std::size_t>(size, 1u << 30);
        crc = crc32(crc, reinterpret_cast<const Bytef*>(data), static_cast<uInt>(chunk));
        data += chunk;
        size -= chunk;
    }
    return static_cast<std::uint32_t>(crc);
}

// CRC-32 of the file with the header's checksum field read as zero.
std::uint32_t fileChecksum(std::span<const std::byte> bytes) {
    constexpr std::size_t checksumOffset = 20;
    const std::byte zeros[4] = {};
    uLong crc = crc32Of(bytes.data(), checksumOffset);
    crc = crc32_combine(crc, crc32Of(zeros, sizeof(zeros)), sizeof(zeros));
    const std::size_t rest = checksumOffset + sizeof(zeros);
    crc = crc32_combine(crc, crc32Of(bytes.data() + rest, bytes.size() - rest), static_cast<z_off_t>(bytes.size() - rest));
    return static_cast<std::uint32_t>(crc);
}

// The header of a scene file, checked against the bytes (magic, major version, size, checksum).
SceneFileHeader checkedHeader(std::span<const std::byte> bytes, std::string_view source) {
    if (bytes.size() < sizeof(SceneFileHeader)) throw Error(source, "not a citywall scene file (too short)");
    SceneFileHeader header;
    std::memcpy(&header, bytes.data(), sizeof(header));
    if (header.magic != kSceneMagic) throw Error(source, "not a citywall scene file (bad magic)");
    if (header.versionMajor != kSceneVersionMajor) {
        throw Error(source, "scene file version " + std::to_string(header.versionMajor) +
                                " is not supported (expected " + std::to_string(kSceneVersionMajor) +
                                "); bake it again with citywall preprocess");
    }
    if (header.fileSize != bytes.size()) {
        throw Error(source, "truncated scene file (" + std::to_string(bytes.size()) + " of " +
                                std::to_string(header.fileSize) + " bytes)");
    }
    if (fileChecksum(bytes) != header.checksum) {
        throw Error(source, "scene file checksum mismatch (corrupted)");
    }
    return header;
}

class StringTable {
public:
    std::uint32_t add(std::string_view text) {
        const auto offset = static_cast<std::uint32_t>(m_bytes.size());
        m_bytes.insert(m_bytes.end(), text.begin(), text.end());
        m_bytes.push_back('\0');
        return offset;
    }
    std::span<const char> bytes() const { return m_bytes; }

private:
    std::vector<char> m_bytes;
};

struct PendingSection {
    SectionId id;
    std::uint32_t elementSize;
    std::span<const std::byte> bytes;
};

template <typename T>
PendingSection section(SectionId id, std::span<const T> elements) {
    static_assert(std::is_trivially_copyable_v<T>);
    return {id, static_cast<std::uint32_t>(sizeof(T)), std::as_bytes(elements)};
}

}  // namespace

struct SceneFile::Sections {
    std::uint32_t checksum = 0;
    std::string_view crs;
    std::string_view inputKey;
    std::array<double, 2> origin{};
    std::span<const SceneVertex> vertices;
    std::span<const std::uint32_t> indices;
    std::span<const SceneMesh> meshes;
    std::span<const SceneFeature> features;
    std::span<const SceneLoa> loas;
    std::span<const SceneDynamicLandmark> dynamicLandmarks;
    std::span<const SceneHierarchyNode> hierarchy;
    std::span<const SceneCadModel> cadModels;
    std::span<const char> strings;
    std::span<const SceneFacade> facades;
    std::span<const SceneMaterial> materials;
    std::span<const SceneTextureInfo> textureInfo;
    std::span<const std::uint8_t> albedoTexels;
    std::span<const std::uint8_t> normalTexels;
    std::span<const std::uint8_t> ormTexels;
};

namespace {

// The texture tables against each other and every vertex's surface against them, so the shaders'
// storage buffer and texture array lookups stay in range.
// (A template: SceneFile::Sections is private, and deduction need not name it.)
template <typename Sections>
void checkSurfaces(const Sections& sections, std::string_view source) {
    const SceneTextureInfo info = sections.textureInfo.empty() ? SceneTextureInfo{0, 0, 0, 0} : sections.textureInfo[0];
    const std::uint64_t layerBytes = std::uint64_t{info.layerSize} * info.layerSize * 4u;
    if (info.layerSize > 16384 || sections.albedoTexels.size() != layerBytes * info.albedoLayers ||
        sections.normalTexels.size() != layerBytes * info.normalLayers ||
        sections.ormTexels.size() != layerBytes * info.ormLayers) {
        throw Error(source, "texture layers do not match their texel sections");
    }
    for (std::size_t i = 0; i < sections.materials.size(); ++i) {
        const SceneMaterial& material = sections.materials[i];
        const auto inRange = [](std::int32_t layer, std::uint32_t layers) {
            return layer >= -1 && layer < static_cast<std::int64_t>(layers);
        };
        if (!inRange(material.albedoLayer, info.albedoLayers) || material.albedoLayer < 0 ||
            !inRange(material.normalLayer, info.normalLayers) || !inRange(material.ormLayer, info.ormLayers) ||
            static_cast<std::size_t>(material.category) >= kSceneMaterialCategories ||
            !(material.size_m[0] > 0.0f) || !(material.size_m[1] > 0.0f)) {
            throw Error(source, "material " + std::to_string(i) + " names a missing texture layer or has a bad size");
        }
    }
    for (std::size_t i = 0; i < sections.facades.size(); ++i) {
        for (const std::uint16_t material : sections.facades[i].material) {
            if (material != kNoSceneMaterial && material >= sections.materials.size()) {
                throw Error(source, "facade " + std::to_string(i) + " names a missing material");
            }
        }
    }
    for (const SceneVertex& vertex : sections.vertices) {
        const SurfaceKind kind = surfaceKind(vertex.surface);
        const std::uint32_t index = surfaceIndex(vertex.surface);
        const bool ok = kind == SurfaceKind::Abstract ||
                        (kind == SurfaceKind::Textured ? index < sections.materials.size()
                                                       : kind <= kLastSurfaceKind && index < sections.facades.size());
        if (!ok) throw Error(source, "a vertex names a missing facade or material");
    }
}

}  // namespace

void encodeScene(const SceneData& data, const std::function<void(std::span<const std::byte>)>& write) {
    StringTable strings;
    const std::uint32_t crsOffset = strings.add(data.crs);
    const std::uint32_t inputKeyOffset = strings.add(data.inputKey);
    std::vector<SceneCadModel> cadModels = data.cadModels;
    for (std::size_t i = 0; i < cadModels.size(); ++i) {
        cadModels[i].pathOffset = strings.add(i < data.cadModelPaths.size() ? data.cadModelPaths[i] : std::string());
    }
    std::vector<SceneDynamicLandmark> dynamicLandmarks = data.dynamicLandmarks;
    for (std::size_t i = 0; i < dynamicLandmarks.size(); ++i) {
        dynamicLandmarks[i].labelOffset =
            strings.add(i < data.dynamicLandmarkLabels.size() ? data.dynamicLandmarkLabels[i] : std::string());
    }

    const PendingSection sections[] = {
        section(SectionId::Vertices, std::span(data.vertices)),
        section(SectionId::Indices, std::span(data.indices)),
        section(SectionId::Meshes, std::span(data.meshes)),
        section(SectionId::Features, std::span(data.features)),
        section(SectionId::Loas, std::span(data.loas)),
        section(SectionId::DynamicLandmarks, std::span<const SceneDynamicLandmark>(dynamicLandmarks)),
        section(SectionId::Hierarchy, std::span(data.hierarchy)),
        section(SectionId::CadModels, std::span<const SceneCadModel>(cadModels)),
        section(SectionId::Strings, strings.bytes()),
        section(SectionId::Facades, std::span(data.facades)),
        section(SectionId::Materials, std::span(data.materials)),
        section(SectionId::TextureInfo, std::span(&data.textures, data.textures.layerSize > 0 ? 1 : 0)),
        section(SectionId::AlbedoTexels, std::span(data.albedoTexels)),
        section(SectionId::NormalTexels, std::span(data.normalTexels)),
        section(SectionId::OrmTexels, std::span(data.ormTexels)),
    };
    constexpr std::size_t sectionCount = std::size(sections);

    std::array<SectionEntry, sectionCount> entries{};
    const std::size_t tableEnd = sizeof(SceneFileHeader) + sectionCount * sizeof(SectionEntry);
    std::size_t offset = alignUp(tableEnd);
    for (std::size_t i = 0; i < sectionCount; ++i) {
        entries[i] = {sections[i].id, sections[i].elementSize, offset, sections[i].bytes.size()};
        offset = alignUp(offset + sections[i].bytes.size());
    }

    SceneFileHeader header{};
    header.magic = kSceneMagic;
    header.versionMajor = kSceneVersionMajor;
    header.versionMinor = kSceneVersionMinor;
    header.sectionCount = static_cast<std::uint32_t>(sectionCount);
    header.fileSize = offset;
    header.origin[0] = data.origin[0];
    header.origin[1] = data.origin[1];
    header.crsOffset = crsOffset;
    header.inputKeyOffset = inputKeyOffset;

    // The file in order, as spans into the data: the checksum pass and the write pass share it.
    static constexpr std::byte kZeros[kAlignment] = {};
    std::vector<std::span<const std::byte>> pieces;
    pieces.push_back(std::as_bytes(std::span(&header, 1)));
    pieces.push_back(std::as_bytes(std::span(entries)));
    std::size_t position = tableEnd;
    for (std::size_t i = 0; i < sectionCount; ++i) {
        pieces.push_back(std::span(kZeros, entries[i].offset - position));
        pieces.push_back(sections[i].bytes);
        position = entries[i].offset + sections[i].bytes.size();
    }
    pieces.push_back(std::span(kZeros, offset - position));

    uLong crc = crc32(0L, Z_NULL, 0);
    for (const auto& piece : pieces) crc = crc32_combine(crc, crc32Of(piece.data(), piece.size()), static_cast<z_off_t>(piece.size()));
    header.checksum = static_cast<std::uint32_t>(crc);
    for (const auto& piece : pieces) {
        if (!piece.empty()) write(piece);
    }
}

std::vector<std::byte> encodeScene(const SceneData& data) {
    std::vector<std::byte> bytes;
    encodeScene(data, [&](std::span<const std::byte> piece) { bytes.insert(bytes.end(), piece.begin(), piece.end()); });
    return bytes;
}

SceneFile SceneFile::open(const std::filesystem::path& path) {
    const int descriptor = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (descriptor < 0) {
        throw Error(path.string(), std::string("cannot open the scene file (") + std::strerror(errno) + ")");
    }
    struct stat status {};
    if (::fstat(descriptor, &status) != 0 || !S_ISREG(status.st_mode)) {
        ::close(descriptor);
        throw Error(path.string(), "not a regular file");
    }
    const auto size = static_cast<std::size_t>(status.st_size);
    if (size == 0) {
        ::close(descriptor);
        throw Error(path.string(), "not a citywall scene file (empty)");
    }
    void* mapping = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, descriptor, 0);
    const int mapError = errno;
    ::close(descriptor);  // the mapping keeps the file open
    if (mapping == MAP_FAILED) {
        throw Error(path.string(), std::string("cannot map the scene file (") + std::strerror(mapError) + ")");
    }
    std::shared_ptr<const void> storage(mapping, [size](const void* address) { ::munmap(const_cast<void*>(address), size); });
    return fromStorage(std::span(static_cast<const std::byte*>(mapping), size), std::move(storage), path.string());
}

SceneFile SceneFile::fromBytes(std::vector<std::byte> bytes, std::string_view source) {
    auto owned = std::make_shared<const std::vector<std::byte>>(std::move(bytes));
    const std::span<const std::byte> view(*owned);
    return fromStorage(view, std::move(owned), source);
}

SceneFile SceneFile::fromStorage(std::span<const std::byte> bytes, std::shared_ptr<const void> storage,
                                 std::string_view source) {
    const SceneFileHeader header = checkedHeader(bytes, source);
    const std::size_t tableEnd = sizeof(header) + std::size_t{header.sectionCount} * sizeof(SectionEntry);
    if (header.sectionCount > 1024 || tableEnd > bytes.size()) throw Error(source, "corrupted section table");

    auto sections = std::make_unique<Sections>();
    sections->origin = {header.origin[0], header.origin[1]};
    sections->checksum = header.checksum;
    for (std::uint32_t i = 0; i < header.sectionCount; ++i) {
        SectionEntry entry;
        std::memcpy(&entry, bytes.data() + sizeof(header) + i * sizeof(SectionEntry), sizeof(entry));
        if (entry.offset % kAlignment != 0 || entry.offset > bytes.size() || entry.size > bytes.size() - entry.offset) {
            throw Error(source, "section " + std::to_string(static_cast<std::uint32_t>(entry.id)) +
                                    " runs past the end of the file");
        }
        const std::byte* begin = bytes.data() + entry.offset;
        const auto bind = [&]<typename T>(std::span<const T>& target) -> bool {
            if (entry.elementSize != sizeof(T) || entry.size % sizeof(T) != 0) return false;
            target = std::span<const T>(reinterpret_cast<const T*>(begin), entry.size / sizeof(T));
            return true;
        };
        bool ok = true;
        switch (entry.id) {
            case SectionId::Vertices: ok = bind(sections->vertices); break;
            case SectionId::Indices: ok = bind(sections->indices); break;
            case SectionId::Meshes: ok = bind(sections->meshes); break;
            case SectionId::Features: ok = bind(sections->features); break;
            case SectionId::Loas: ok = bind(sections->loas); break;
            case SectionId::DynamicLandmarks: ok = bind(sections->dynamicLandmarks); break;
            case SectionId::Hierarchy: ok = bind(sections->hierarchy); break;
            case SectionId::CadModels: ok = bind(sections->cadModels); break;
            case SectionId::Strings: ok = bind(sections->strings); break;
            case SectionId::Facades: ok = bind(sections->facades); break;
            case SectionId::Materials: ok = bind(sections->materials); break;
            case SectionId::TextureInfo: ok = bind(sections->textureInfo) && sections->textureInfo.size() <= 1; break;
            case SectionId::AlbedoTexels: ok = bind(sections->albedoTexels); break;
            case SectionId::NormalTexels: ok = bind(sections->normalTexels); break;
            case SectionId::OrmTexels: ok = bind(sections->ormTexels); break;
            default: break;  // a newer minor version's section: ignored
        }
        if (!ok) {
            throw Error(source,
                        "section " + std::to_string(static_cast<std::uint32_t>(entry.id)) + " has a bad element size");
        }
    }

    const auto stringAt = [&](std::uint32_t offset, std::string_view& target) -> bool {
        if (offset >= sections->strings.size()) return false;
        const char* begin = sections->strings.data() + offset;
        const void* end = std::memchr(begin, '\0', sections->strings.size() - offset);
        if (!end) return false;
        target = std::string_view(begin, static_cast<const char*>(end) - begin);
        return true;
    };
    if (!stringAt(header.crsOffset, sections->crs) || !stringAt(header.inputKeyOffset, sections->inputKey)) {
        throw Error(source, "corrupted string table");
    }
    // Cross-references, so a reader can trust every range it is handed.
    for (const SceneMesh& mesh : sections->meshes) {
        if (std::uint64_t{mesh.firstIndex} + mesh.indexCount > sections->indices.size()) {
            throw Error(source, "mesh of feature " + std::to_string(mesh.featureId) + " indexes past the index buffer");
        }
        if (static_cast<std::uint32_t>(mesh.kind) > static_cast<std::uint32_t>(kLastSceneKind)) {
            throw Error(source, "mesh of feature " + std::to_string(mesh.featureId) + " has unknown kind " +
                                    std::to_string(static_cast<std::uint32_t>(mesh.kind)));
        }
        if (static_cast<std::uint32_t>(mesh.groundClass) > static_cast<std::uint32_t>(kLastSceneGroundClass)) {
            throw Error(source, "mesh of feature " + std::to_string(mesh.featureId) + " has unknown ground class " +
                                    std::to_string(static_cast<std::uint32_t>(mesh.groundClass)));
        }
        if (mesh.cadModel >= 0 && static_cast<std::size_t>(mesh.cadModel) >= sections->cadModels.size()) {
            throw Error(source, "mesh of feature " + std::to_string(mesh.featureId) + " names a missing CAD model");
        }
    }
    const std::size_t vertexCount = sections->vertices.size();
    if (std::any_of(sections->indices.begin(), sections->indices.end(),
                    [&](std::uint32_t index) { return index >= vertexCount; })) {
        throw Error(source, "an index points past the vertex buffer");
    }
    for (const SceneCadModel& model : sections->cadModels) {
        std::string_view ignored;
        if (!stringAt(model.pathOffset, ignored)) throw Error(source, "corrupted CAD model path");
    }
    for (const SceneDynamicLandmark& landmark : sections->dynamicLandmarks) {
        std::string_view ignored;
        if (!stringAt(landmark.labelOffset, ignored)) throw Error(source, "corrupted dynamic landmark label");
    }
    checkSurfaces(*sections, source);

    SceneFile file;
    file.m_storage = std::move(storage);
    file.m_sections = std::move(sections);
    return file;
}

SceneFile::~SceneFile() = default;
SceneFile::SceneFile(SceneFile&&) noexcept = default;
SceneFile& SceneFile::operator=(SceneFile&&) noexcept = default;

std::string_view SceneFile::crs() const { return m_sections->crs; }
std::array<double, 2> SceneFile::origin() const { return m_sections->origin; }
std::string_view SceneFile::inputKey() const { return m_sections->inputKey; }
std::uint32_t SceneFile::checksum() const { return m_sections->checksum; }
std::span<const SceneVertex> SceneFile::vertices() const { return m_sections->vertices; }
std::span<const std::uint32_t> SceneFile::indices() const { return m_sections->indices; }
std::span<const SceneMesh> SceneFile::meshes() const { return m_sections->meshes; }
std::span<const SceneFeature> SceneFile::features() const { return m_sections->features; }
std::span<const SceneLoa> SceneFile::loas() const { return m_sections->loas; }
std::span<const SceneDynamicLandmark> SceneFile::dynamicLandmarks() const { return m_sections->dynamicLandmarks; }
std::span<const SceneHierarchyNode> SceneFile::hierarchy() const { return m_sections->hierarchy; }
std::span<const SceneCadModel> SceneFile::cadModels() const { return m_sections->cadModels; }

std::span<const SceneFacade> SceneFile::facades() const { return m_sections->facades; }
std::span<const SceneMaterial> SceneFile::materials() const { return m_sections->materials; }
SceneTextureInfo SceneFile::textures() const {
    return m_sections->textureInfo.empty() ? SceneTextureInfo{0, 0, 0, 0} : m_sections->textureInfo[0];
}
std::span<const std::uint8_t> SceneFile::albedoTexels() const { return m_sections->albedoTexels; }
std::span<const std::uint8_t> SceneFile::normalTexels() const { return m_sections->normalTexels; }
std::span<const std::uint8_t> SceneFile::ormTexels() const { return m_sections->ormTexels; }

std::string_view SceneFile::cadModelPath(const SceneCadModel& model) const {
    return std::string_view(m_sections->strings.data() + model.pathOffset);
}

std::string_view SceneFile::label(const SceneDynamicLandmark& landmark) const {
    // Validated on open for the file's own landmarks; a landmark from elsewhere gets no label.
    if (landmark.labelOffset >= m_sections->strings.size()) return {};
    return std::string_view(m_sections->strings.data() + landmark.labelOffset);
}

}  // namespace cw::scene
