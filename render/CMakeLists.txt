# cw::render: the view and landmark mathematics (CPU only, tested without a
# GL context) and the GL 4.5 deferred stereo renderer. Never includes CGAL, map formats or device
# protocols.
cw_add_module(render
  SOURCES
    src/DynamicLandmarks.cpp
    src/StereoViews.cpp
    src/ComfortStereo.cpp
    src/SceneLayout.cpp
    src/FrustumCulling.cpp
    src/Navigation.cpp
    src/CameraPath.cpp
    src/WallConfig.cpp
    src/WallConfigWriter.cpp
    src/LoaSelection.cpp
    src/GlWindow.cpp
    src/SwapGroup.cpp
    src/ImageFile.cpp
    src/gl/GlProgram.cpp
    src/passes/SsaoPass.cpp
    src/passes/BloomPass.cpp
    src/passes/FxaaPass.cpp
    src/passes/LegendOverlay.cpp
    src/TextImage.cpp
    src/Effects.cpp
    src/ShadowCascades.cpp
    src/GpuScene.cpp
    src/GpuMaterials.cpp
    src/SceneTextures.cpp
    src/TerrainHeights.cpp
    src/GBuffer.cpp
    src/DepthProbe.cpp
    src/ShadowMaps.cpp
    src/LightingPass.cpp
    src/StereoComposer.cpp
    src/GpuTimer.cpp
    src/Renderer.cpp
    src/ImageWall.cpp
    src/PhotoView.cpp
  PUBLIC_DEPS cw::core cw::scene glm::glm
  PRECOMPILED_HEADERS
  PRIVATE_DEPS cw::shaders glfw PkgConfig::EPOXY OpenGL::GL PkgConfig::OPENIMAGEIO nlohmann_json::nlohmann_json PkgConfig::CAIRO
)
