cw_add_test_executable(cw_materials_tests
  SOURCES
    BuiltInLibraryTest.cpp
    FacadeDrawTest.cpp
    MaterialLibraryTest.cpp
    MaterialMapsTest.cpp
    MaterialOverridesTest.cpp
    TextureBakeTest.cpp
  DEPS cw::materials PkgConfig::OPENIMAGEIO
)
