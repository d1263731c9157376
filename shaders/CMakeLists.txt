# cw::shaders: GLSL sources embedded at build time (with the renderer's issue).
