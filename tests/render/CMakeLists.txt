cw_add_test_executable(cw_render_tests
  SOURCES
    SceneFileTest.cpp
    DynamicLandmarksTest.cpp
    StereoViewsTest.cpp
  DEPS cw::render
)
