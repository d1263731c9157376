cw_add_test_executable(cw_textures_tests
  SOURCES
    TextureGraphTest.cpp
    RectifyRoundTripTest.cpp
    MergeViewsTest.cpp
    TileDeriveTest.cpp
    RealFacadesTest.cpp
    FacadeQuadTest.cpp
    RectifyPickTest.cpp
  DEPS cw::textures cw::materials cw::tracking nlohmann_json::nlohmann_json
    opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
)
target_include_directories(cw_textures_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
