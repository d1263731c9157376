# cw::photomodel: landmarks from photos, Façade-style (issue 15): a parametric block model and the
# photos' poses recovered from edges linked between model and photos. Ceres for the least squares,
# the camera model of cw::tracking. Neither GL nor CGAL.
cw_add_module(photomodel
  SOURCES
    src/ProjectFile.cpp
    src/Geometry.cpp
    src/ParameterTies.cpp
    src/Initialisation.cpp
    src/Solver.cpp
    src/Mesh.cpp
    src/Report.cpp
  PUBLIC_DEPS cw::core cw::tracking glm::glm
  PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json
)
