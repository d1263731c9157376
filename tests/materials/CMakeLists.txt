cw_add_test_executable(cw_materials_tests
  SOURCES
    FacadeDrawTest.cpp
    MaterialLibraryTest.cpp
    MaterialMapsTest.cpp
    MaterialOverridesTest.cpp
  DEPS cw::materials PkgConfig::OPENIMAGEIO
)
