#include "GpuTimer.h"

namespace cw::render::detail {

GpuTimer::GpuTimer() {
    for (gl::Query& query : m_queries) query = gl::createQuery(GL_TIME_ELAPSED);
}

void GpuTimer::begin() noexcept {
    // All queries still in flight (a GPU several frames behind): skip timing this frame rather than wait.
    if (m_pending[m_next]) return;
    glBeginQuery(GL_TIME_ELAPSED, m_queries[m_next].id());
    m_running = true;
}

void GpuTimer::end() noexcept {
    if (m_running) {
        glEndQuery(GL_TIME_ELAPSED);
        m_pending[m_next] = true;
        m_next = (m_next + 1) % kQueries;
        m_running = false;
    }
    // Oldest first, so the last one read is the newest finished.
    for (std::size_t k = 0; k < kQueries; ++k) {
        const std::size_t i = (m_next + k) % kQueries;
        if (!m_pending[i]) continue;
        GLint available = GL_FALSE;
        glGetQueryObjectiv(m_queries[i].id(), GL_QUERY_RESULT_AVAILABLE, &available);
        if (available != GL_TRUE) break;
        GLuint64 elapsed_ns = 0;
        glGetQueryObjectui64v(m_queries[i].id(), GL_QUERY_RESULT, &elapsed_ns);
        m_latest_ms = static_cast<double>(elapsed_ns) * 1e-6;
        m_pending[i] = false;
    }
}

}  // namespace cw::render::detail
