# The embedded shader files: #include expansion, log annotation, and every stage accepted by
# glslang (the Khronos reference front end), so a shader that only one driver tolerates fails here.
find_program(CW_GLSLANG_VALIDATOR glslangValidator)
cw_add_test_executable(cw_shaders_tests
  SOURCES
    ShaderLibraryTest.cpp
  DEPS cw::shaders
)
target_compile_definitions(cw_shaders_tests PRIVATE CW_GLSLANG_VALIDATOR="${CW_GLSLANG_VALIDATOR}")
