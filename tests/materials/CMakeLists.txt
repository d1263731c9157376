cw_add_test_executable(cw_materials_tests
  SOURCES
    MaterialLibraryTest.cpp
    MaterialMapsTest.cpp
  DEPS cw::materials PkgConfig::OPENIMAGEIO
)
