# cw::textures: photos of facades into textures and material library entries (seed 001 §3), as an
# acyclic processing graph of pure, cached image operations (undistort, rectify, merge, colour, crop, tile, derive).
# OpenCV for the image work, the camera model of cw::tracking (calibrate camera's camera.json),
# the library format of cw::materials. Neither GL nor CGAL.
cw_add_module(textures
  SOURCES
    src/GraphFile.cpp
    src/DeriveMaps.cpp
    src/ImageOps.cpp
    src/LibraryEntry.cpp
    src/MergeViews.cpp
    src/NodeCache.cpp
    src/FacadeQuad.cpp
    src/RectifyPick.cpp
    src/runTextureGraph.cpp
    src/Tile.cpp
  PUBLIC_DEPS cw::core glm::glm
  PRIVATE_DEPS cw::materials cw::tracking nlohmann_json::nlohmann_json
    opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_video
)
target_include_directories(cw_textures SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
