# cw::shaders: the GLSL sources of the renderer (shaders/*.glsl), embedded into the binary at build
# time, and the #include expansion that keeps compile errors pointing at file:line.
file(GLOB cw_shader_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
set(cw_embedded_shaders ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedShaders.cpp)
add_custom_command(
  OUTPUT ${cw_embedded_shaders}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${cw_embedded_shaders} -DSHADER_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          "-DFILES=${cw_shader_files}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${cw_shader_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)
cw_add_module(shaders
  SOURCES
    src/ShaderLibrary.cpp
    ${cw_embedded_shaders}
  PUBLIC_DEPS cw::core
)
