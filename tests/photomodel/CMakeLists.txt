cw_add_test_executable(cw_photomodel_tests
  SOURCES
    ProjectFileTest.cpp
    SolverTest.cpp
    MeshTest.cpp
    TexturingTest.cpp
    RealSceauxTest.cpp
    ProjectWriterTest.cpp
    ProjectionTest.cpp
  DEPS cw::photomodel cw::tracking nlohmann_json::nlohmann_json
)
