# cw::materials: the material library (seed 001 §3): library.json or the built-in procedural library,
# drawing styles and materials per building, overrides, and baking the maps into texture array layers.
# Neither GL nor CGAL: preprocessing reads it, the texture tools write its libraries.
cw_add_module(materials
  SOURCES
    src/BuiltInLibrary.cpp
    src/Category.cpp
    src/FacadeDraw.cpp
    src/MaterialLibrary.cpp
    src/MaterialMaps.cpp
    src/MaterialOverrides.cpp
    src/Openings.cpp
    src/Patterns.cpp
    src/TextureBake.cpp
    src/TintedVariants.cpp
  PUBLIC_DEPS cw::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::OPENIMAGEIO Threads::Threads
)
