# End-to-end: the citywall executable on synthetic cities and every real file of ../shared/data.
cw_add_test_executable(cw_app_tests
  SOURCES
    PreprocessCommandTest.cpp
    ViewCommandTest.cpp
    WallCommandTest.cpp
    TrackCommandTest.cpp
    CalibrateCameraCommandTest.cpp
    RepairCommandTest.cpp
    TextureCommandTest.cpp
    MaterialsCommandTest.cpp
    ModelCommandTest.cpp
  DEPS cw::render cw::tracking cw::materials cw::photomodel TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
)
add_dependencies(cw_app_tests citywall)
target_compile_definitions(cw_app_tests PRIVATE CW_CITYWALL_EXE="$<TARGET_FILE:citywall>")

# In process: the viewer's own pieces (cw_app) with a real tracker over loopback UDP and the GL renderer.
cw_add_test_executable(cw_wall_simulation_tests
  SOURCES TrackedWallSimulationGLTest.cpp
  DEPS cw_app
  LABELS gl
)
cw_add_test_executable(cw_hand_navigation_tests
  SOURCES HandNavigationTest.cpp ViewSessionTest.cpp FrameStateTest.cpp DesktopControlsTest.cpp PickSessionTest.cpp MarkSessionTest.cpp
  DEPS cw_app
)
# MarkSessionTest's synthetic landmarks.
target_include_directories(cw_hand_navigation_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/photomodel)

# `texture pick` driven by real X input events (XTest, XTestDriver.h) under Xvfb.
# XTest's events go to whichever window the display gives them, so two of these tests at once
# would type into each other's windows (a fresh clone's ctest -j2 did): one at a time.
cw_add_test_executable(cw_texture_pick_tests
  SOURCES TexturePickCommandGLTest.cpp
  DEPS cw::scene glm::glm nlohmann_json::nlohmann_json PkgConfig::XTST opencv_core opencv_imgproc opencv_imgcodecs
  LABELS gl
  RESOURCE_LOCK x_input_events
)
add_dependencies(cw_texture_pick_tests citywall)
target_compile_definitions(cw_texture_pick_tests PRIVATE CW_CITYWALL_EXE="$<TARGET_FILE:citywall>")
target_include_directories(cw_texture_pick_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# `model mark` driven the same way (XTestDriver.h), on a rendered photo of a synthetic box.
cw_add_test_executable(cw_model_mark_tests
  SOURCES ModelMarkCommandGLTest.cpp
  DEPS cw::photomodel cw::tracking cw::scene glm::glm nlohmann_json::nlohmann_json PkgConfig::XTST opencv_core opencv_imgproc opencv_imgcodecs
  LABELS gl
  RESOURCE_LOCK x_input_events
)
add_dependencies(cw_model_mark_tests citywall)
target_compile_definitions(cw_model_mark_tests PRIVATE CW_CITYWALL_EXE="$<TARGET_FILE:citywall>")
target_include_directories(cw_model_mark_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/photomodel)
target_include_directories(cw_model_mark_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# ClusterLink over real MPI: one binary, every rank running every test, under mpirun (as CI runs
# as root: --allow-run-as-root; three ranks on two cores: --oversubscribe). Its own main() owns MPI.
add_executable(cw_cluster_link_tests ClusterLinkTest.cpp)
target_link_libraries(cw_cluster_link_tests PRIVATE cw_app GTest::gtest MPI::MPI_C)
cw_set_warnings(cw_cluster_link_tests)
add_test(NAME ClusterLink COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root ${MPIEXEC_NUMPROC_FLAG} 3
         $<TARGET_FILE:cw_cluster_link_tests>)
# Under `./run sanitize`: full unwinding, so that OpenMPI's own allocations have stacks that reach
# its libraries (tests/sanitize/lsan.supp) instead of ending in the components it has unloaded.
set_tests_properties(ClusterLink PROPERTIES TIMEOUT 300 LABELS cluster
                     ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")

# `view --cluster` end to end: the real executable under mpirun, headless under Xvfb.
cw_add_test_executable(cw_cluster_view_tests
  SOURCES ClusterViewTest.cpp
  DEPS cw::scene nlohmann_json::nlohmann_json
  LABELS gl cluster
)
add_dependencies(cw_cluster_view_tests citywall)
target_compile_definitions(cw_cluster_view_tests PRIVATE CW_CITYWALL_EXE="$<TARGET_FILE:citywall>" CW_MPIEXEC="${MPIEXEC_EXECUTABLE}")

# Comfort stereo (issue 17): ViewSession and the renderer in process on baked cities, and the
# executable's flight with --stats.
cw_add_test_executable(cw_comfort_stereo_tests
  SOURCES ComfortStereoGLTest.cpp
  DEPS cw_app nlohmann_json::nlohmann_json
  LABELS gl
)
add_dependencies(cw_comfort_stereo_tests citywall)
target_compile_definitions(cw_comfort_stereo_tests PRIVATE CW_CITYWALL_EXE="$<TARGET_FILE:citywall>")
