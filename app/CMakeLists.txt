# The citywall executable: parses the command line and wires the modules together.
add_executable(citywall
  src/main.cpp
  src/PreprocessCommand.cpp
  src/BenchCommand.cpp
  src/Pipeline.cpp
  src/SceneBaking.cpp
  src/Report.cpp
  src/ViewCommand.cpp
  src/Viewer.cpp
  src/ViewSession.cpp
  src/DesktopControls.cpp
  src/FrameStatistics.cpp
  src/ObjExport.cpp
  src/RenderBench.cpp
)
target_include_directories(citywall PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(citywall PRIVATE cw::generalization cw::render CLI11::CLI11 nlohmann_json::nlohmann_json
  glfw PkgConfig::EPOXY)
cw_set_warnings(citywall)
