# Every public header compiles on its own (includes what it uses): one generated translation unit each.
set(cw_public_headers
  core/include/cw/core/AtomicFile.h
  core/include/cw/core/Angles.h
  core/include/cw/core/Clock.h
  core/include/cw/core/Contract.h
  core/include/cw/core/Error.h
  core/include/cw/core/Srgb.h
  materials/include/cw/materials/Category.h
  materials/include/cw/materials/FacadeDraw.h
  materials/include/cw/materials/Image.h
  materials/include/cw/materials/MaterialLibrary.h
  materials/include/cw/materials/MaterialMaps.h
  materials/include/cw/materials/MaterialOverrides.h
  materials/include/cw/materials/TextureBake.h
  generalization/include/cw/generalization/CityModel.h
  generalization/include/cw/generalization/bake.h
  generalization/include/cw/generalization/cadMeshes.h
  generalization/include/cw/generalization/export.h
  generalization/include/cw/generalization/generalize.h
  generalization/include/cw/generalization/import.h
  generalization/include/cw/generalization/polygon.h
  generalization/include/cw/generalization/repair.h
  generalization/include/cw/generalization/heights.h
  generalization/include/cw/generalization/roofs.h
  generalization/include/cw/generalization/terrain.h
  generalization/include/cw/generalization/synthetic.h
  shaders/include/cw/shaders/ShaderLibrary.h
  render/include/cw/render/DynamicLandmarks.h
  render/include/cw/render/GlWindow.h
  render/include/cw/render/ImageFile.h
  scene/include/cw/scene/SceneFile.h
  render/include/cw/render/StereoViews.h
  render/include/cw/render/DepthImage.h
  render/include/cw/render/ComfortStereo.h
  render/include/cw/render/TextImage.h
  render/include/cw/render/Renderer.h
  render/include/cw/render/SceneLayout.h
  render/include/cw/render/FrustumCulling.h
  render/include/cw/render/Navigation.h
  render/include/cw/render/CameraPath.h
  render/include/cw/render/LoaSelection.h
  render/include/cw/render/WallConfig.h
  render/include/cw/render/ImageWall.h
  calibration/include/cw/calibration/Board.h
  calibration/include/cw/calibration/BoardDetection.h
  calibration/include/cw/calibration/CameraCalibration.h
  calibration/include/cw/calibration/PinholeProjection.h
  calibration/include/cw/calibration/WallPattern.h
  calibration/include/cw/calibration/WallRegistration.h
  tracking/include/cw/tracking/AprilTagBody.h
  tracking/include/cw/tracking/AprilTagDetector.h
  tracking/include/cw/tracking/AprilTagTracker.h
  tracking/include/cw/tracking/CameraModel.h
  tracking/include/cw/tracking/DTrack.h
  tracking/include/cw/tracking/DTrackWriter.h
  tracking/include/cw/tracking/OneEuroFilter.h
  tracking/include/cw/tracking/OpenTrack.h
  tracking/include/cw/tracking/PacketError.h
  tracking/include/cw/tracking/Replay.h
  tracking/include/cw/tracking/Sample.h
  tracking/include/cw/tracking/SampleBoard.h
  tracking/include/cw/tracking/SpaceMouse.h
  tracking/include/cw/tracking/TargetFilter.h
  tracking/include/cw/tracking/Tracker.h
  tracking/include/cw/tracking/TrackerDevice.h
  tracking/include/cw/tracking/TrackerSpec.h
  tracking/include/cw/tracking/UdpTrackerDevice.h
  textures/include/cw/textures/TextureGraph.h
  photomodel/include/cw/photomodel/Geometry.h
  photomodel/include/cw/photomodel/Mesh.h
  photomodel/include/cw/photomodel/Project.h
  photomodel/include/cw/photomodel/ProjectWriter.h
  photomodel/include/cw/photomodel/Projection.h
  photomodel/include/cw/photomodel/Report.h
  photomodel/include/cw/photomodel/Solver.h
)
set(cw_header_sources)
foreach(header IN LISTS cw_public_headers)
  string(REGEX REPLACE "^.*/include/" "" include_name ${header})
  string(MAKE_C_IDENTIFIER ${include_name} identifier)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${identifier}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <${include_name}>\n")
  list(APPEND cw_header_sources ${source})
endforeach()
add_library(cw_headers_compile_alone OBJECT ${cw_header_sources})
target_link_libraries(cw_headers_compile_alone PRIVATE cw::materials cw::generalization cw::render cw::shaders cw::tracking cw::calibration cw::textures cw::photomodel)
cw_set_warnings(cw_headers_compile_alone)
