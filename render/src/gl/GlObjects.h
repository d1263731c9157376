#pragma once
/// \file
/// RAII owners of GL objects: move-only, deleted with their owner, created with the GL 4.5
/// direct-state-access entry points (no bind-to-create). They need the context that made them to
/// be current when they die; the renderer owns them all and dies before its window.

#include <epoxy/gl.h>

#include <utility>

namespace cw::render::gl {

enum class ObjectKind { Buffer, Texture, Framebuffer, VertexArray, Query, Sampler, Program, Shader };

template <ObjectKind Kind>
class Object {
public:
    Object() = default;
    explicit Object(GLuint id) noexcept : m_id(id) {}
    ~Object() { reset(); }
    Object(Object&& other) noexcept : m_id(std::exchange(other.m_id, 0)) {}
    Object& operator=(Object&& other) noexcept {
        if (this != &other) {
            reset();
            m_id = std::exchange(other.m_id, 0);
        }
        return *this;
    }
    Object(const Object&) = delete;
    Object& operator=(const Object&) = delete;

    GLuint id() const noexcept { return m_id; }
    explicit operator bool() const noexcept { return m_id != 0; }

    void reset() noexcept {
        if (m_id == 0) return;
        if constexpr (Kind == ObjectKind::Buffer) glDeleteBuffers(1, &m_id);
        else if constexpr (Kind == ObjectKind::Texture) glDeleteTextures(1, &m_id);
        else if constexpr (Kind == ObjectKind::Framebuffer) glDeleteFramebuffers(1, &m_id);
        else if constexpr (Kind == ObjectKind::VertexArray) glDeleteVertexArrays(1, &m_id);
        else if constexpr (Kind == ObjectKind::Query) glDeleteQueries(1, &m_id);
        else if constexpr (Kind == ObjectKind::Sampler) glDeleteSamplers(1, &m_id);
        else if constexpr (Kind == ObjectKind::Program) glDeleteProgram(m_id);
        else if constexpr (Kind == ObjectKind::Shader) glDeleteShader(m_id);
        m_id = 0;
    }

private:
    GLuint m_id = 0;
};

using Buffer = Object<ObjectKind::Buffer>;
using Texture = Object<ObjectKind::Texture>;
using Framebuffer = Object<ObjectKind::Framebuffer>;
using VertexArray = Object<ObjectKind::VertexArray>;
using Query = Object<ObjectKind::Query>;
using Sampler = Object<ObjectKind::Sampler>;
using Program = Object<ObjectKind::Program>;
using Shader = Object<ObjectKind::Shader>;

inline Buffer createBuffer() {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    return Buffer(id);
}

/// An immutable-storage buffer (glNamedBufferStorage) holding `bytes` (may be null), with `flags`
/// such as GL_DYNAMIC_STORAGE_BIT.
inline Buffer createBuffer(GLsizeiptr size, const void* bytes, GLbitfield flags) {
    Buffer buffer = createBuffer();
    glNamedBufferStorage(buffer.id(), size, bytes, flags);
    return buffer;
}

inline Texture createTexture(GLenum target) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    return Texture(id);
}

/// A 2D texture (or 2D array when layers > 0) with immutable storage, clamped, linear or nearest.
inline Texture createTexture2D(GLenum internalFormat, GLsizei width, GLsizei height, GLenum filter = GL_LINEAR,
                               GLsizei layers = 0) {
    Texture texture = createTexture(layers > 0 ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_2D);
    if (layers > 0) glTextureStorage3D(texture.id(), 1, internalFormat, width, height, layers);
    else glTextureStorage2D(texture.id(), 1, internalFormat, width, height);
    glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
    glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return texture;
}

inline Framebuffer createFramebuffer() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    return Framebuffer(id);
}

inline VertexArray createVertexArray() {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    return VertexArray(id);
}

inline Query createQuery(GLenum target) {
    GLuint id = 0;
    glCreateQueries(target, 1, &id);
    return Query(id);
}

inline Sampler createSampler() {
    GLuint id = 0;
    glCreateSamplers(1, &id);
    return Sampler(id);
}

}  // namespace cw::render::gl
