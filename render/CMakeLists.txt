# cw::render: the baked scene file, the view and landmark mathematics (CPU only, tested without a
# GL context) and the GL 4.5 deferred stereo renderer. Never includes CGAL, map formats or device
# protocols.
cw_add_module(render
  SOURCES
    src/SceneFile.cpp
    src/DynamicLandmarks.cpp
    src/StereoViews.cpp
    src/GlWindow.cpp
    src/ImageFile.cpp
    src/gl/GlProgram.cpp
  PUBLIC_DEPS glm::glm
  PRIVATE_DEPS ZLIB::ZLIB cw::shaders glfw PkgConfig::EPOXY OpenGL::GL PkgConfig::OPENIMAGEIO
)
