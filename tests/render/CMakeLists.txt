cw_add_test_executable(cw_render_tests
  SOURCES
    DynamicLandmarksTest.cpp
    StereoViewsTest.cpp
    ComfortStereoTest.cpp
    SceneLayoutTest.cpp
    NavigationTest.cpp
    CameraPathTest.cpp
    LoaSelectionTest.cpp
    ShadowCascadesTest.cpp
    EffectsTest.cpp
    WallConfigTest.cpp
    TextImageTest.cpp
  DEPS cw::render
)
# ShadowCascadesTest tests the renderer's private cascade math (render/src/ShadowCascades.h).
target_include_directories(cw_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
