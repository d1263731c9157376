cw_add_test_executable(cw_render_tests
  SOURCES
    SceneFileTest.cpp
  DEPS cw::render
)
