# Tests link the library's private dependencies only where a test builds its own fixtures with them.
cw_add_test_executable(cw_generalization_tests
  SOURCES
    # --- the geometry kernel ---
    GeometryKernelTest.cpp
    # --- import (helper: import) ---
    ImportTest.cpp
    OsmReaderTest.cpp
    CoastlineTest.cpp
    GdalReaderTest.cpp
    CityGmlReaderTest.cpp
    CadManifestReaderTest.cpp
    CadMeshesTest.cpp
    HeightsTest.cpp
    # --- synthetic city (helper: synthetic) ---
    SyntheticCityTest.cpp
    # --- generalization core (helper: core) ---
    RoadArrangementTest.cpp
    LandmarkTest.cpp
    HierarchyTest.cpp
    BlocksTest.cpp
    GeneralizeTest.cpp
    SalienceTest.cpp
    SalienceRealDataTest.cpp
    # --- meshes and exports (helper: output) ---
    BakeTest.cpp
    RoofsTest.cpp
    FacadesTest.cpp
    ExportTest.cpp
    FacadeTilesTest.cpp
    TexturedExportTest.cpp
    # --- repair ---
    RepairTest.cpp
    # --- terrain ---
    TerrainTest.cpp
  DEPS cw::generalization cw::materials GDAL::GDAL nlohmann_json::nlohmann_json
)
target_include_directories(cw_generalization_tests PRIVATE ${PROJECT_SOURCE_DIR}/generalization/src)
# ExportTest loads the GLB back with tinygltf and reads the PNG previews with cairo; TexturedExportTest
# also reads it with assimp (as `assimp info` does).
target_link_libraries(cw_generalization_tests PRIVATE TinyGLTF::TinyGLTF PkgConfig::CAIRO assimp::assimp)
