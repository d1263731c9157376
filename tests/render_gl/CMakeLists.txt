# GL tests: a hidden GL 4.5 core window (Xvfb + Mesa llvmpipe under ./run test). Each test skips
# without a display, except under CI.
cw_add_test_executable(cw_render_gl_tests
  SOURCES
    GlContextGLTest.cpp
    GlProgramGLTest.cpp
    PassesGLTest.cpp
    LandmarkDepictionGLTest.cpp
    RendererGLTest.cpp
    FarFieldGLTest.cpp
    ImageWallGLTest.cpp
    RendererSurfacesGLTest.cpp
  DEPS cw::render cw::shaders
  LABELS gl
)
# PassesGLTest reaches the renderer's private passes (render/src), as generalization's tests do.
target_include_directories(cw_render_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
target_link_libraries(cw_render_gl_tests PRIVATE PkgConfig::EPOXY)

# Its own executable: it replaces the global operator new to count allocations.
cw_add_test_executable(cw_render_allocation_gl_tests
  SOURCES RendererAllocationGLTest.cpp
  DEPS cw::render
  LABELS gl
)
