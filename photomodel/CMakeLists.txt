# cw::photomodel: landmarks from photos, Façade-style (issue 15): a parametric block model and the
# photos' poses recovered from edges linked between model and photos. Ceres for the least squares,
# the camera model of cw::tracking; texturing the solved model from its photos (Texturing.h) takes
# them as cw::textures decodes them. Neither GL nor CGAL.
cw_add_module(photomodel
  SOURCES
    src/ProjectFile.cpp
    src/Geometry.cpp
    src/ParameterTies.cpp
    src/Initialisation.cpp
    src/Solver.cpp
    src/Mesh.cpp
    src/Surfaces.cpp
    src/Report.cpp
    src/AtlasCharts.cpp
    src/ExposureGains.cpp
    src/PhotoDepth.cpp
    src/PhotoPyramid.cpp
    src/PullPushFill.cpp
    src/Texturing.cpp
    src/ProjectWriter.cpp
    src/Projection.cpp
  PUBLIC_DEPS cw::core cw::tracking cw::textures glm::glm
  PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json
)
