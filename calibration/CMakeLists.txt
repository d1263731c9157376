# cw::calibration: camera intrinsics from boards (AprilGrid, our displayed tag boards,
# chessboards), the AprilTag patterns citywall shows on its own screens, and the bundle adjustment
# that recovers every screen's pose and pixel pitch from photos of them. Knows cameras, tags and
# least squares (OpenCV, libapriltag through cw::tracking, Ceres); never includes GL.
cw_add_module(calibration
  SOURCES
    src/Board.cpp
    src/GrayImageFile.cpp
    src/BoardDetection.cpp
    src/CameraCalibration.cpp
    src/WallPattern.cpp
    src/WallRegistration.cpp
  PUBLIC_DEPS cw::core cw::tracking glm::glm
  PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json PkgConfig::APRILTAG
    opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
)
target_include_directories(cw_calibration SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
