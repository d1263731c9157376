#include "CrsTransform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <proj.h>

namespace cw::generalization {

struct CrsTransform::Impl {
    PJ_CONTEXT* context = nullptr;
    PJ* transformation = nullptr;
    ~Impl() {
        if (transformation) proj_destroy(transformation);
        if (context) proj_context_destroy(context);
    }
};

CrsTransform::CrsTransform(const std::string& sourceCrs, const std::string& targetCrs)
    : m_impl(std::make_unique<Impl>()), m_identity(sourceCrs == targetCrs) {
    if (m_identity) return;
    m_impl->context = proj_context_create();
    proj_log_level(m_impl->context, PJ_LOG_NONE);
    PJ* raw = proj_create_crs_to_crs(m_impl->context, sourceCrs.c_str(), targetCrs.c_str(), nullptr);
    if (!raw) {
        throw std::runtime_error("cannot transform coordinates from " + sourceCrs + " to " + targetCrs +
                                 ": " + proj_context_errno_string(m_impl->context, proj_context_errno(m_impl->context)));
    }
    // Longitude/easting first, whatever axis order the EPSG definition prescribes.
    m_impl->transformation = proj_normalize_for_visualization(m_impl->context, raw);
    proj_destroy(raw);
    if (!m_impl->transformation) {
        throw std::runtime_error("cannot normalize the transformation from " + sourceCrs + " to " + targetCrs);
    }
}

CrsTransform::~CrsTransform() = default;
CrsTransform::CrsTransform(CrsTransform&&) noexcept = default;
CrsTransform& CrsTransform::operator=(CrsTransform&&) noexcept = default;

void CrsTransform::transform(std::span<glm::dvec2> points) const {
    if (m_identity || points.empty()) return;
    proj_trans_generic(m_impl->transformation, PJ_FWD, &points[0].x, sizeof(glm::dvec2), points.size(),
                       &points[0].y, sizeof(glm::dvec2), points.size(), nullptr, 0, 0, nullptr, 0, 0);
    for (glm::dvec2& point : points) {
        if (!std::isfinite(point.x) || !std::isfinite(point.y) || point.x == HUGE_VAL) {
            point = glm::dvec2(std::numeric_limits<double>::quiet_NaN());
        }
    }
}

glm::dvec2 CrsTransform::transform(glm::dvec2 point) const {
    transform(std::span<glm::dvec2>(&point, 1));
    return point;
}

std::string utmCrsFor(double longitude_deg, double latitude_deg) {
    int zone = static_cast<int>(std::floor((longitude_deg + 180.0) / 6.0)) + 1;
    zone = std::clamp(zone, 1, 60);
    return "EPSG:" + std::to_string((latitude_deg >= 0.0 ? 32600 : 32700) + zone);
}

bool isGeographicCrs(const std::string& crs) {
    PJ_CONTEXT* context = proj_context_create();
    proj_log_level(context, PJ_LOG_NONE);
    PJ* object = proj_create(context, crs.c_str());
    bool geographic = false;
    if (object) {
        PJ_TYPE type = proj_get_type(object);
        geographic = type == PJ_TYPE_GEOGRAPHIC_2D_CRS || type == PJ_TYPE_GEOGRAPHIC_3D_CRS ||
                     type == PJ_TYPE_GEOGRAPHIC_CRS;
        proj_destroy(object);
    }
    proj_context_destroy(context);
    return geographic;
}

}  // namespace cw::generalization
