#pragma once
// Coordinate transformation between two CRSs through PROJ, in traditional GIS axis order
// (longitude/easting first) whatever the CRS definition says.

#include <memory>
#include <span>
#include <string>

#include <glm/vec2.hpp>

namespace cw::generalization {

/// One PROJ transformation, owned (its context and PJ are freed with it). Not thread-safe:
/// give each thread its own.
class CrsTransform {
public:
    /// \throws std::runtime_error naming both CRSs when PROJ cannot build the transformation.
    CrsTransform(const std::string& sourceCrs, const std::string& targetCrs);
    ~CrsTransform();
    CrsTransform(CrsTransform&&) noexcept;
    CrsTransform& operator=(CrsTransform&&) noexcept;

    /// Transforms points in place; a point PROJ cannot transform becomes NaN.
    void transform(std::span<glm::dvec2> points) const;
    glm::dvec2 transform(glm::dvec2 point) const;

    /// True when the two CRSs are the same, so transform() is the identity.
    bool isIdentity() const { return m_identity; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    bool m_identity = false;
};

/// "EPSG:326zz" / "EPSG:327zz": the WGS 84 UTM zone that contains the given longitude/latitude.
std::string utmCrsFor(double longitude_deg, double latitude_deg);

/// True when PROJ sees crs as geographic (degrees) rather than projected.
bool isGeographicCrs(const std::string& crs);

}  // namespace cw::generalization
