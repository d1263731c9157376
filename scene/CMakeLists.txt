# cw::scene: the baked scene file (.cwscene), the contract between preprocessing and rendering.
# Plain data, the standard library and zlib only: preprocessing, batch jobs on cluster nodes and
# every tool that only reads or writes scenes link this, never the renderer's GL, windowing or
# image libraries.
cw_add_module(scene
  SOURCES
    src/SceneFile.cpp
  PUBLIC_DEPS cw::core
  PRIVATE_DEPS ZLIB::ZLIB
)
