cw_add_test_executable(cw_scene_tests
  SOURCES
    SceneFileTest.cpp
  DEPS cw::scene
)
