# The citywall executable: parses the command line and wires the modules together. Everything but
# main() is in static libraries, so that tests drive the same frame loop pieces in process
# (the mocked-tracker simulation renders through ViewSession and WallTracking as the viewer does).
#
# cw_app_batch: the commands a batch job on a cluster node without X runs (preprocess, repair and
# their benchmark). It links generalization and the scene file only, never the renderer, GLFW,
# GL, OpenImageIO or cairo; the target graph (cmake --graphviz) shows it.
add_library(cw_app_batch STATIC
  src/PreprocessCommand.cpp
  src/Pipeline.cpp
  src/CadDrawing.cpp
  src/SceneBaking.cpp
  src/SceneMaterials.cpp
  src/Report.cpp
  src/RepairCommand.cpp
  src/RepairedInputs.cpp
  src/RepairBench.cpp
)
target_include_directories(cw_app_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cw_app_batch PUBLIC cw::generalization cw::materials cw::scene CLI11::CLI11 nlohmann_json::nlohmann_json)
cw_set_warnings(cw_app_batch)
cw_precompile_headers(cw_app_batch <CLI/CLI.hpp> <nlohmann/json.hpp>)

# cw_app: the interactive and device commands (view, wall, track, calibrate, bench) on top.
add_library(cw_app STATIC
  src/BenchCommand.cpp
  src/ViewCommand.cpp
  src/Viewer.cpp
  src/ViewSession.cpp
  src/FrameState.cpp
  src/ClusterLink.cpp
  src/ClusterSetup.cpp
  src/DesktopControls.cpp
  src/FrameStatistics.cpp
  src/StereoDepthLog.cpp
  src/ObjExport.cpp
  src/RenderBench.cpp
  src/WallCommand.cpp
  src/TrackCommand.cpp
  src/WallTracking.cpp
  src/HandNavigation.cpp
  src/TrackingBench.cpp
  src/ClusterBench.cpp
  src/CalibrateCommand.cpp
  src/CalibrateCameraCommand.cpp
  src/CalibrateWallCommand.cpp
  src/TextureCommand.cpp
  src/PhotoWindow.cpp
  src/TexturePickCommand.cpp
  src/PickSession.cpp
  src/MaterialsCommand.cpp
  src/ModelCommand.cpp
  src/ModelMarkCommand.cpp
  src/MarkSession.cpp
  src/MaterialLibraryEdit.cpp
  src/CaptionedGrid.cpp
  src/ContactSheet.cpp
  src/StylePreview.cpp
)
target_include_directories(cw_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cw_app PUBLIC cw_app_batch cw::generalization cw::render cw::tracking cw::calibration cw::textures cw::photomodel CLI11::CLI11
  nlohmann_json::nlohmann_json glfw PkgConfig::EPOXY MPI::MPI_C)
target_compile_definitions(cw_app PRIVATE CW_VERSION="${PROJECT_VERSION}")
cw_set_warnings(cw_app)
cw_precompile_headers(cw_app <CLI/CLI.hpp> <nlohmann/json.hpp>)

add_executable(citywall src/main.cpp)
target_link_libraries(citywall PRIVATE cw_app)
cw_set_warnings(citywall)
