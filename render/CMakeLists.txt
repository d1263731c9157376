# cw::render: the baked scene file, and the view and landmark mathematics of the stereo renderer
# (CPU only, tested without a GL context); the GL 4.5 deferred renderer comes with its issue.
# Never includes CGAL, map formats or device protocols.
cw_add_module(render
  SOURCES
    src/SceneFile.cpp
    src/DynamicLandmarks.cpp
    src/StereoViews.cpp
  PUBLIC_DEPS glm::glm
  PRIVATE_DEPS ZLIB::ZLIB
)
