#pragma once
// What a photo sees of the model: a depth map of the model's own triangles from the photo's camera,
// for texturing's visibility test (a texel is seen where nothing of the model is nearer along its
// ray). The map is in ideal pinhole pixels (the lens's distortion does not bend the model's straight
// edges there), coarser than the photo: a model's faces are large, and visibility is feathered anyway.

#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include <cw/photomodel/Mesh.h>
#include <cw/tracking/CameraModel.h>

namespace cw::photomodel::detail {

/// A solved photo's camera: its intrinsics (focal length as refined) and pose.
struct PhotoCamera {
    tracking::CameraIntrinsics intrinsics;
    glm::dmat3 R_camera_world{1.0};
    glm::dvec3 centre_m{0.0};

    glm::dvec3 toCamera(const glm::dvec3& p_world) const { return R_camera_world * (p_world - centre_m); }
};

class PhotoDepth {
public:
    /// Rasterises `meshes` (world frame) seen by `camera` into a map whose longer side has at most
    /// `maxSide_px` pixels.
    PhotoDepth(const PhotoCamera& camera, const std::vector<ModelMesh>& meshes, int maxSide_px = 1024);

    /// How visible the surface point at `p_camera` (camera frame) is, on a surface seen at
    /// `cosine` to its normal: 0 hidden (or outside the view), 1 seen with nothing of the model
    /// near it in the image, in between near an occluding edge (the share of a ring of neighbours
    /// that the point is not behind).
    double visibility(const glm::dvec3& p_camera, double cosine) const;

private:
    std::optional<glm::dvec2> mapPixel(const glm::dvec3& p_camera) const;
    bool inFront(const glm::dvec2& map_px, double depth_m, double tolerance_m) const;
    void rasterise(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

    double m_scale = 1.0;  // map pixels per ideal photo pixel
    double m_fx = 0.0, m_fy = 0.0, m_cx = 0.0, m_cy = 0.0;
    int m_width = 0, m_height = 0;
    std::vector<float> m_inverseDepth;  // 1 / z of the nearest model surface, 0 where none
};

}  // namespace cw::photomodel::detail
