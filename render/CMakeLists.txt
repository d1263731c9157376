# cw::render: the baked scene file now; the GL 4.5 deferred renderer comes with its issue.
# Never includes CGAL, map formats or device protocols.
cw_add_module(render
  SOURCES
    src/SceneFile.cpp
  PRIVATE_DEPS ZLIB::ZLIB
)
