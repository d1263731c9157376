# GL tests: a hidden GL 4.5 core window (Xvfb + Mesa llvmpipe under ./run test). Each test skips
# without a display, except under CI.
cw_add_test_executable(cw_render_gl_tests
  SOURCES
    GlContextTest.cpp
  DEPS cw::render cw::shaders
)
