cmake_minimum_required(VERSION 3.25)
project(citywall VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: the preprocessing benchmarks and the viewer are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # ccache caches a source compiled against a precompiled header only with this sloppiness: the
  # header's own __DATE__/__TIME__ and defines are then trusted to be what its hash says.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
    CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${CCACHE_PROGRAM})
endif()

option(CW_BUILD_TESTS "Build the test executables" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(CitywallModule)
include(CitywallDependencies)

# The module dependency graph, written down once (leaves first):
#   core           -> (std only: atomic files, cw::Error, CW_ASSERT, angles, the injectable clock)
#   materials      -> core (nlohmann-json, OpenImageIO): the material library, facade draws, texture layers
#   generalization -> core (CGAL, Clipper, osmium, GDAL/PROJ, citygml, assimp, stb), materials (private:
#                     the GLB export of LOA 0's look)
#   scene          -> core (zlib): the baked scene file, the contract between the two halves
#   shaders        -> (nothing: the GLSL sources, embedded)
#   render         -> scene, shaders
#   tracking, calibration: their own issues
#   textures       -> core, materials, tracking (OpenCV): photos into textures and library entries
#   photomodel     -> core, tracking (Ceres): landmarks from photos, Façade-style (issue 15)
#   app            -> generalization, render, textures, photomodel
add_subdirectory(core)
add_subdirectory(materials)
add_subdirectory(generalization)
add_subdirectory(scene)
add_subdirectory(shaders)
add_subdirectory(render)
add_subdirectory(tracking)
add_subdirectory(calibration)
add_subdirectory(textures)
add_subdirectory(photomodel)
add_subdirectory(app)

if(CW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
